<?xml version='1.0' encoding='utf-8'?>
<routes suite="longest6" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="0" town="town01" weather="SoftRain" daylight="Sunset" length="721.3">
    <waypoint x="384.227" y="-1.750" z="0.0" />
    <waypoint x="328.447" y="13.564" z="0.0" />
    <waypoint x="317.280" y="97.759" z="0.0" />
    <waypoint x="221.019" y="111.599" z="0.0" />
    <waypoint x="215.194" y="212.306" z="0.0" />
    <waypoint x="218.372" y="317.166" z="0.0" />
    <waypoint x="205.656" y="398.250" z="0.0" />
    <waypoint x="112.059" y="386.347" z="0.0" />
    <waypoint x="113.392" y="327.411" z="0.0" />
  </route>
  <route id="1" town="town01" weather="HardRain" daylight="Noon" length="888.4">
    <waypoint x="169.462" y="1.750" z="0.0" />
    <waypoint x="234.422" y="1.750" z="0.0" />
    <waypoint x="328.446" y="13.533" z="0.0" />
    <waypoint x="329.845" y="113.462" z="0.0" />
    <waypoint x="346.223" y="203.259" z="0.0" />
    <waypoint x="441.452" y="216.532" z="0.0" />
    <waypoint x="425.433" y="296.326" z="0.0" />
    <waypoint x="315.520" y="298.386" z="0.0" />
    <waypoint x="206.634" y="300.930" z="0.0" />
    <waypoint x="96.769" y="297.349" z="0.0" />
  </route>
  <route id="2" town="town01" weather="MidRain" daylight="Dawn" length="1205.2">
    <waypoint x="403.998" y="1.750" z="0.0" />
    <waypoint x="438.690" y="14.040" z="0.0" />
    <waypoint x="457.113" y="102.262" z="0.0" />
    <waypoint x="551.750" y="86.226" z="0.0" />
    <waypoint x="426.376" y="-1.750" z="0.0" />
    <waypoint x="316.443" y="-1.750" z="0.0" />
    <waypoint x="218.809" y="14.475" z="0.0" />
    <waypoint x="237.766" y="99.803" z="0.0" />
    <waypoint x="345.684" y="101.623" z="0.0" />
    <waypoint x="444.456" y="86.145" z="0.0" />
    <waypoint x="454.207" y="1.750" z="0.0" />
    <waypoint x="548.250" y="42.604" z="0.0" />
  </route>
  <route id="3" town="town01" weather="Cloudy" daylight="Night" length="1518.6">
    <waypoint x="-1.750" y="326.380" z="0.0" />
    <waypoint x="112.066" y="386.060" z="0.0" />
    <waypoint x="126.491" y="301.267" z="0.0" />
    <waypoint x="234.403" y="304.506" z="0.0" />
    <waypoint x="327.545" y="313.251" z="0.0" />
    <waypoint x="343.940" y="401.750" z="0.0" />
    <waypoint x="453.918" y="401.750" z="0.0" />
    <waypoint x="551.750" y="286.147" z="0.0" />
    <waypoint x="551.750" y="186.167" z="0.0" />
    <waypoint x="536.393" y="98.325" z="0.0" />
    <waypoint x="444.475" y="86.745" z="0.0" />
    <waypoint x="453.645" y="1.750" z="0.0" />
    <waypoint x="548.250" y="114.081" z="0.0" />
    <waypoint x="548.250" y="134.077" z="0.0" />
  </route>
  <route id="4" town="town01" weather="Wet" daylight="Twilight" length="2147.6">
    <waypoint x="409.488" y="200.546" z="0.0" />
    <waypoint x="318.504" y="199.185" z="0.0" />
    <waypoint x="215.184" y="212.035" z="0.0" />
    <waypoint x="206.675" y="300.932" z="0.0" />
    <waypoint x="113.527" y="284.610" z="0.0" />
    <waypoint x="94.838" y="198.303" z="0.0" />
    <waypoint x="1.750" y="185.586" z="0.0" />
    <waypoint x="1.750" y="85.593" z="0.0" />
    <waypoint x="108.707" y="13.930" z="0.0" />
    <waypoint x="110.970" y="116.876" z="0.0" />
    <waypoint x="122.659" y="201.546" z="0.0" />
    <waypoint x="230.635" y="200.162" z="0.0" />
    <waypoint x="334.144" y="187.298" z="0.0" />
    <waypoint x="332.988" y="85.311" z="0.0" />
    <waypoint x="344.023" y="1.750" z="0.0" />
    <waypoint x="438.691" y="14.084" z="0.0" />
    <waypoint x="429.216" y="98.737" z="0.0" />
    <waypoint x="317.227" y="97.758" z="0.0" />
    <waypoint x="221.009" y="111.733" z="0.0" />
    <waypoint x="202.225" y="196.525" z="0.0" />
    <waypoint x="111.201" y="185.880" z="0.0" />
    <waypoint x="112.669" y="154.916" z="0.0" />
  </route>
  <route id="5" town="town01" weather="WetCloudy" daylight="Morning" length="2779.7">
    <waypoint x="345.180" y="297.677" z="0.0" />
    <waypoint x="327.546" y="313.406" z="0.0" />
    <waypoint x="316.290" y="398.250" z="0.0" />
    <waypoint x="206.294" y="398.250" z="0.0" />
    <waypoint x="96.298" y="398.250" z="0.0" />
    <waypoint x="14.376" y="301.616" z="0.0" />
    <waypoint x="110.228" y="312.489" z="0.0" />
    <waypoint x="124.359" y="401.750" z="0.0" />
    <waypoint x="234.356" y="401.750" z="0.0" />
    <waypoint x="344.352" y="401.750" z="0.0" />
    <waypoint x="441.741" y="385.888" z="0.0" />
    <waypoint x="454.258" y="299.865" z="0.0" />
    <waypoint x="548.250" y="314.380" z="0.0" />
    <waypoint x="426.152" y="398.250" z="0.0" />
    <waypoint x="331.636" y="385.944" z="0.0" />
    <waypoint x="315.540" y="298.386" z="0.0" />
    <waypoint x="218.372" y="317.325" z="0.0" />
    <waypoint x="206.426" y="398.250" z="0.0" />
    <waypoint x="112.066" y="386.036" z="0.0" />
    <waypoint x="98.439" y="297.334" z="0.0" />
    <waypoint x="1.750" y="286.130" z="0.0" />
    <waypoint x="1.750" y="186.133" z="0.0" />
    <waypoint x="14.277" y="102.123" z="0.0" />
    <waypoint x="114.674" y="88.983" z="0.0" />
    <waypoint x="96.469" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="115.500" z="0.0" />
  </route>
  <route id="6" town="town02" weather="Cloudy" daylight="Sunset" length="727.3">
    <waypoint x="401.360" y="79.750" z="0.0" />
    <waypoint x="385.853" y="83.250" z="0.0" />
    <waypoint x="338.250" y="102.354" z="0.0" />
    <waypoint x="338.250" y="108.349" z="0.0" />
    <waypoint x="334.750" y="124.855" z="0.0" />
    <waypoint x="322.927" y="164.750" z="0.0" />
    <waypoint x="260.250" y="152.729" z="0.0" />
    <waypoint x="272.469" y="90.250" z="0.0" />
    <waypoint x="278.464" y="90.250" z="0.0" />
    <waypoint x="294.970" y="86.750" z="0.0" />
    <waypoint x="341.750" y="67.822" z="0.0" />
    <waypoint x="341.750" y="61.827" z="0.0" />
    <waypoint x="345.250" y="45.321" z="0.0" />
    <waypoint x="357.896" y="5.250" z="0.0" />
    <waypoint x="442.821" y="5.250" z="0.0" />
    <waypoint x="504.750" y="102.658" z="0.0" />
    <waypoint x="504.750" y="148.618" z="0.0" />
  </route>
  <route id="7" town="town02" weather="WetCloudy" daylight="Dawn" length="937.3">
    <waypoint x="26.510" y="345.250" z="0.0" />
    <waypoint x="42.020" y="341.750" z="0.0" />
    <waypoint x="86.750" y="322.758" z="0.0" />
    <waypoint x="67.554" y="253.250" z="0.0" />
    <waypoint x="-1.750" y="272.650" z="0.0" />
    <waypoint x="-1.750" y="357.592" z="0.0" />
    <waypoint x="102.454" y="426.750" z="0.0" />
    <waypoint x="171.750" y="407.342" z="0.0" />
    <waypoint x="171.750" y="322.400" z="0.0" />
    <waypoint x="171.750" y="237.459" z="0.0" />
    <waypoint x="171.750" y="152.517" z="0.0" />
    <waypoint x="171.750" y="146.522" z="0.0" />
    <waypoint x="175.250" y="130.012" z="0.0" />
    <waypoint x="187.216" y="90.250" z="0.0" />
    <waypoint x="230.186" y="90.250" z="0.0" />
  </route>
  <route id="8" town="town02" weather="MidRain" daylight="Twilight" length="1123.4">
    <waypoint x="194.145" y="256.750" z="0.0" />
    <waypoint x="272.108" y="256.750" z="0.0" />
    <waypoint x="341.750" y="237.671" z="0.0" />
    <waypoint x="341.750" y="231.674" z="0.0" />
    <waypoint x="345.250" y="215.160" z="0.0" />
    <waypoint x="357.078" y="175.250" z="0.0" />
    <waypoint x="442.037" y="175.250" z="0.0" />
    <waypoint x="448.034" y="175.250" z="0.0" />
    <waypoint x="464.548" y="171.750" z="0.0" />
    <waypoint x="511.750" y="152.220" z="0.0" />
    <waypoint x="511.750" y="67.261" z="0.0" />
    <waypoint x="407.363" y="-1.750" z="0.0" />
    <waypoint x="322.404" y="-1.750" z="0.0" />
    <waypoint x="237.444" y="-1.750" z="0.0" />
    <waypoint x="168.250" y="17.778" z="0.0" />
    <waypoint x="168.250" y="102.737" z="0.0" />
    <waypoint x="168.250" y="187.697" z="0.0" />
    <waypoint x="168.250" y="240.672" z="0.0" />
  </route>
  <route id="9" town="town02" weather="SoftRain" daylight="Noon" length="1430.1">
    <waypoint x="227.345" y="430.250" z="0.0" />
    <waypoint x="256.750" y="407.941" z="0.0" />
    <waypoint x="256.750" y="322.989" z="0.0" />
    <waypoint x="256.750" y="316.992" z="0.0" />
    <waypoint x="260.250" y="300.481" z="0.0" />
    <waypoint x="272.753" y="260.250" z="0.0" />
    <waypoint x="278.750" y="260.250" z="0.0" />
    <waypoint x="294.262" y="256.750" z="0.0" />
    <waypoint x="341.750" y="237.511" z="0.0" />
    <waypoint x="322.296" y="168.250" z="0.0" />
    <waypoint x="253.250" y="187.919" z="0.0" />
    <waypoint x="253.250" y="272.871" z="0.0" />
    <waypoint x="272.086" y="341.750" z="0.0" />
    <waypoint x="357.039" y="341.750" z="0.0" />
    <waypoint x="363.035" y="341.750" z="0.0" />
    <waypoint x="379.547" y="345.250" z="0.0" />
    <waypoint x="419.750" y="357.781" z="0.0" />
    <waypoint x="419.750" y="363.777" z="0.0" />
    <waypoint x="423.250" y="379.290" z="0.0" />
    <waypoint x="442.517" y="426.750" z="0.0" />
    <waypoint x="511.750" y="322.600" z="0.0" />
    <waypoint x="492.385" y="253.250" z="0.0" />
    <waypoint x="407.433" y="253.250" z="0.0" />
    <waypoint x="322.480" y="253.250" z="0.0" />
    <waypoint x="316.483" y="253.250" z="0.0" />
    <waypoint x="300.971" y="249.750" z="0.0" />
    <waypoint x="260.250" y="237.738" z="0.0" />
    <waypoint x="272.484" y="175.250" z="0.0" />
    <waypoint x="294.471" y="175.250" z="0.0" />
  </route>
  <route id="10" town="town02" weather="Wet" daylight="Night" length="2020.7">
    <waypoint x="334.750" y="19.669" z="0.0" />
    <waypoint x="334.750" y="23.669" z="0.0" />
    <waypoint x="338.250" y="39.190" z="0.0" />
    <waypoint x="357.450" y="86.750" z="0.0" />
    <waypoint x="426.750" y="67.291" z="0.0" />
    <waypoint x="426.750" y="61.291" z="0.0" />
    <waypoint x="430.250" y="45.770" z="0.0" />
    <waypoint x="442.491" y="5.250" z="0.0" />
    <waypoint x="492.276" y="79.750" z="0.0" />
    <waypoint x="407.278" y="79.750" z="0.0" />
    <waypoint x="401.278" y="79.750" z="0.0" />
    <waypoint x="385.757" y="83.250" z="0.0" />
    <waypoint x="338.250" y="102.503" z="0.0" />
    <waypoint x="357.763" y="171.750" z="0.0" />
    <waypoint x="363.762" y="171.750" z="0.0" />
    <waypoint x="379.284" y="175.250" z="0.0" />
    <waypoint x="419.750" y="187.544" z="0.0" />
    <waypoint x="419.750" y="193.544" z="0.0" />
    <waypoint x="423.250" y="209.065" z="0.0" />
    <waypoint x="442.324" y="256.750" z="0.0" />
    <waypoint x="511.750" y="237.416" z="0.0" />
    <waypoint x="511.750" y="152.417" z="0.0" />
    <waypoint x="511.750" y="67.419" z="0.0" />
    <waypoint x="407.445" y="-1.750" z="0.0" />
    <waypoint x="322.447" y="-1.750" z="0.0" />
    <waypoint x="253.250" y="17.813" z="0.0" />
    <waypoint x="253.250" y="23.813" z="0.0" />
    <waypoint x="249.750" y="39.334" z="0.0" />
    <waypoint x="237.406" y="79.750" z="0.0" />
    <waypoint x="152.407" y="79.750" z="0.0" />
    <waypoint x="67.409" y="79.750" z="0.0" />
    <waypoint x="5.250" y="67.149" z="0.0" />
    <waypoint x="79.750" y="17.084" z="0.0" />
    <waypoint x="79.750" y="23.084" z="0.0" />
    <waypoint x="83.250" y="39.605" z="0.0" />
    <waypoint x="102.865" y="86.750" z="0.0" />
    <waypoint x="171.750" y="67.875" z="0.0" />
    <waypoint x="171.750" y="20.876" z="0.0" />
  </route>
  <route id="11" town="town02" weather="HardRain" daylight="Morning" length="2627.0">
    <waypoint x="79.750" y="194.084" z="0.0" />
    <waypoint x="83.250" y="209.601" z="0.0" />
    <waypoint x="102.845" y="256.750" z="0.0" />
    <waypoint x="171.750" y="237.916" z="0.0" />
    <waypoint x="152.678" y="168.250" z="0.0" />
    <waypoint x="67.701" y="168.250" z="0.0" />
    <waypoint x="61.702" y="168.250" z="0.0" />
    <waypoint x="45.186" y="164.750" z="0.0" />
    <waypoint x="5.250" y="152.938" z="0.0" />
    <waypoint x="17.304" y="90.250" z="0.0" />
    <waypoint x="79.750" y="102.545" z="0.0" />
    <waypoint x="79.750" y="108.544" z="0.0" />
    <waypoint x="83.250" y="124.061" z="0.0" />
    <waypoint x="102.305" y="171.750" z="0.0" />
    <waypoint x="171.750" y="152.456" z="0.0" />
    <waypoint x="171.750" y="67.479" z="0.0" />
    <waypoint x="152.241" y="-1.750" z="0.0" />
    <waypoint x="83.250" y="17.998" z="0.0" />
    <waypoint x="102.236" y="86.750" z="0.0" />
    <waypoint x="108.235" y="86.750" z="0.0" />
    <waypoint x="124.751" y="90.250" z="0.0" />
    <waypoint x="164.750" y="101.999" z="0.0" />
    <waypoint x="164.750" y="187.976" z="0.0" />
    <waypoint x="164.750" y="272.953" z="0.0" />
    <waypoint x="164.750" y="278.951" z="0.0" />
    <waypoint x="168.250" y="294.468" z="0.0" />
    <waypoint x="187.713" y="341.750" z="0.0" />
    <waypoint x="193.711" y="341.750" z="0.0" />
    <waypoint x="209.228" y="345.250" z="0.0" />
    <waypoint x="249.750" y="357.476" z="0.0" />
    <waypoint x="249.750" y="363.474" z="0.0" />
    <waypoint x="253.250" y="379.991" z="0.0" />
    <waypoint x="272.236" y="426.750" z="0.0" />
    <waypoint x="341.750" y="407.526" z="0.0" />
    <waypoint x="341.750" y="401.528" z="0.0" />
    <waypoint x="345.250" y="385.011" z="0.0" />
    <waypoint x="357.237" y="345.250" z="0.0" />
    <waypoint x="442.214" y="345.250" z="0.0" />
    <waypoint x="448.212" y="345.250" z="0.0" />
    <waypoint x="464.729" y="341.750" z="0.0" />
    <waypoint x="511.750" y="322.027" z="0.0" />
    <waypoint x="492.788" y="253.250" z="0.0" />
    <waypoint x="486.789" y="253.250" z="0.0" />
    <waypoint x="470.273" y="249.750" z="0.0" />
    <waypoint x="430.250" y="237.025" z="0.0" />
    <waypoint x="442.217" y="175.250" z="0.0" />
    <waypoint x="448.215" y="175.250" z="0.0" />
    <waypoint x="464.732" y="171.750" z="0.0" />
    <waypoint x="511.750" y="152.024" z="0.0" />
    <waypoint x="511.750" y="67.047" z="0.0" />
    <waypoint x="423.250" y="17.146" z="0.0" />
    <waypoint x="442.384" y="86.750" z="0.0" />
    <waypoint x="448.383" y="86.750" z="0.0" />
    <waypoint x="464.900" y="90.250" z="0.0" />
    <waypoint x="504.750" y="102.147" z="0.0" />
    <waypoint x="504.750" y="187.124" z="0.0" />
    <waypoint x="504.750" y="196.122" z="0.0" />
  </route>
  <route id="12" town="town03" weather="Wet" daylight="Sunset" length="755.1">
    <waypoint x="449.688" y="225.611" z="0.0" />
    <waypoint x="497.611" y="224.901" z="0.0" />
    <waypoint x="503.599" y="225.127" z="0.0" />
    <waypoint x="520.220" y="222.250" z="0.0" />
    <waypoint x="601.750" y="198.617" z="0.0" />
    <waypoint x="586.011" y="108.177" z="0.0" />
    <waypoint x="465.160" y="107.639" z="0.0" />
    <waypoint x="360.530" y="122.976" z="0.0" />
    <waypoint x="360.801" y="241.789" z="0.0" />
    <waypoint x="354.494" y="339.417" z="0.0" />
    <waypoint x="355.686" y="371.356" z="0.0" />
  </route>
  <route id="13" town="town03" weather="MidRain" daylight="Night" length="845.0">
    <waypoint x="1.750" y="134.223" z="0.0" />
    <waypoint x="1.750" y="96.225" z="0.0" />
    <waypoint x="134.242" y="1.750" z="0.0" />
    <waypoint x="257.237" y="1.750" z="0.0" />
    <waypoint x="374.232" y="1.750" z="0.0" />
    <waypoint x="598.250" y="123.694" z="0.0" />
    <waypoint x="598.250" y="131.694" z="0.0" />
  </route>
  <route id="14" town="town03" weather="SoftRain" daylight="Morning" length="1274.1">
    <waypoint x="363.292" y="83.761" z="0.0" />
    <waypoint x="346.185" y="-1.750" z="0.0" />
    <waypoint x="237.912" y="17.846" z="0.0" />
    <waypoint x="236.082" y="128.761" z="0.0" />
    <waypoint x="257.982" y="218.268" z="0.0" />
    <waypoint x="263.972" y="218.548" z="0.0" />
    <waypoint x="294.633" y="226.991" z="0.0" />
    <waypoint x="360.746" y="242.459" z="0.0" />
    <waypoint x="354.484" y="339.148" z="0.0" />
    <waypoint x="373.547" y="441.750" z="0.0" />
    <waypoint x="481.937" y="422.354" z="0.0" />
    <waypoint x="464.165" y="326.131" z="0.0" />
    <waypoint x="358.620" y="311.209" z="0.0" />
    <waypoint x="343.216" y="218.753" z="0.0" />
    <waypoint x="272.339" y="215.436" z="0.0" />
  </route>
  <route id="15" town="town03" weather="Cloudy" daylight="Noon" length="1707.6">
    <waypoint x="403.088" y="324.631" z="0.0" />
    <waypoint x="358.633" y="311.049" z="0.0" />
    <waypoint x="343.003" y="218.743" z="0.0" />
    <waypoint x="337.010" y="218.463" z="0.0" />
    <waypoint x="306.333" y="210.019" z="0.0" />
    <waypoint x="242.855" y="194.511" z="0.0" />
    <waypoint x="243.465" y="94.527" z="0.0" />
    <waypoint x="243.578" y="88.528" z="0.0" />
    <waypoint x="240.391" y="71.946" z="0.0" />
    <waypoint x="222.557" y="-1.750" z="0.0" />
    <waypoint x="118.705" y="14.373" z="0.0" />
    <waypoint x="109.242" y="111.409" z="0.0" />
    <waypoint x="1.750" y="96.213" z="0.0" />
    <waypoint x="134.234" y="1.750" z="0.0" />
    <waypoint x="234.416" y="17.606" z="0.0" />
    <waypoint x="232.579" y="129.575" z="0.0" />
    <waypoint x="232.572" y="236.560" z="0.0" />
    <waypoint x="232.655" y="242.559" z="0.0" />
    <waypoint x="236.382" y="259.028" z="0.0" />
    <waypoint x="256.694" y="328.166" z="0.0" />
    <waypoint x="354.489" y="339.277" z="0.0" />
    <waypoint x="373.732" y="441.750" z="0.0" />
    <waypoint x="390.730" y="441.750" z="0.0" />
  </route>
  <route id="16" town="town03" weather="WetCloudy" daylight="Twilight" length="1938.0">
    <waypoint x="302.373" y="108.708" z="0.0" />
    <waypoint x="243.464" y="94.573" z="0.0" />
    <waypoint x="257.519" y="1.750" z="0.0" />
    <waypoint x="358.500" y="13.621" z="0.0" />
    <waypoint x="375.835" y="111.137" z="0.0" />
    <waypoint x="476.273" y="126.354" z="0.0" />
    <waypoint x="472.488" y="236.210" z="0.0" />
    <waypoint x="475.743" y="346.105" z="0.0" />
    <waypoint x="475.679" y="352.102" z="0.0" />
    <waypoint x="479.015" y="367.653" z="0.0" />
    <waypoint x="497.957" y="441.750" z="0.0" />
    <waypoint x="586.488" y="328.056" z="0.0" />
    <waypoint x="485.780" y="310.774" z="0.0" />
    <waypoint x="485.557" y="304.781" z="0.0" />
    <waypoint x="481.443" y="288.409" z="0.0" />
    <waypoint x="456.193" y="214.743" z="0.0" />
    <waypoint x="360.723" y="242.734" z="0.0" />
    <waypoint x="370.021" y="327.320" z="0.0" />
    <waypoint x="498.930" y="330.303" z="0.0" />
    <waypoint x="601.750" y="316.282" z="0.0" />
    <waypoint x="578.955" y="217.456" z="0.0" />
    <waypoint x="572.962" y="217.231" z="0.0" />
    <waypoint x="542.218" y="209.068" z="0.0" />
    <waypoint x="483.359" y="193.166" z="0.0" />
  </route>
  <route id="17" town="town03" weather="HardRain" daylight="Dawn" length="2444.4">
    <waypoint x="241.237" y="377.747" z="0.0" />
    <waypoint x="240.569" y="308.763" z="0.0" />
    <waypoint x="240.486" y="302.765" z="0.0" />
    <waypoint x="243.772" y="287.200" z="0.0" />
    <waypoint x="257.677" y="225.261" z="0.0" />
    <waypoint x="360.743" y="242.488" z="0.0" />
    <waypoint x="369.797" y="327.314" z="0.0" />
    <waypoint x="498.738" y="330.301" z="0.0" />
    <waypoint x="598.250" y="343.883" z="0.0" />
    <waypoint x="462.684" y="438.250" z="0.0" />
    <waypoint x="361.216" y="425.675" z="0.0" />
    <waypoint x="358.573" y="311.775" z="0.0" />
    <waypoint x="343.737" y="218.778" z="0.0" />
    <waypoint x="216.865" y="213.905" z="0.0" />
    <waypoint x="117.363" y="237.498" z="0.0" />
    <waypoint x="121.291" y="342.384" z="0.0" />
    <waypoint x="134.265" y="441.750" z="0.0" />
    <waypoint x="257.242" y="441.750" z="0.0" />
    <waypoint x="374.220" y="441.750" z="0.0" />
    <waypoint x="497.197" y="441.750" z="0.0" />
    <waypoint x="586.196" y="328.052" z="0.0" />
    <waypoint x="463.235" y="326.108" z="0.0" />
    <waypoint x="354.545" y="340.772" z="0.0" />
  </route>
  <route id="18" town="town04" weather="Wet" daylight="Noon" length="794.6">
    <waypoint x="1.750" y="-300.798" z="0.0" />
    <waypoint x="20.677" y="-411.250" z="0.0" />
    <waypoint x="411.250" y="-110.192" z="0.0" />
  </route>
  <route id="19" town="town04" weather="SoftRain" daylight="Dawn" length="988.8">
    <waypoint x="-425.250" y="-329.360" z="0.0" />
    <waypoint x="-421.750" y="-313.841" z="0.0" />
    <waypoint x="-399.143" y="1.750" z="0.0" />
    <waypoint x="-96.202" y="1.750" z="0.0" />
    <waypoint x="-1.750" y="14.040" z="0.0" />
    <waypoint x="-1.750" y="124.019" z="0.0" />
    <waypoint x="-1.750" y="250.994" z="0.0" />
  </route>
  <route id="20" town="town04" weather="Cloudy" daylight="Morning" length="1126.9">
    <waypoint x="-101.366" y="418.250" z="0.0" />
    <waypoint x="-418.250" y="350.170" z="0.0" />
    <waypoint x="-411.250" y="319.129" z="0.0" />
    <waypoint x="-399.208" y="1.750" z="0.0" />
    <waypoint x="-111.750" y="14.032" z="0.0" />
    <waypoint x="-87.000" y="111.750" z="0.0" />
  </route>
  <route id="21" town="town04" weather="MidRain" daylight="Sunset" length="1693.6">
    <waypoint x="1.750" y="-332.411" z="0.0" />
    <waypoint x="-21.145" y="-421.750" z="0.0" />
    <waypoint x="-421.750" y="20.925" z="0.0" />
    <waypoint x="-23.284" y="421.750" z="0.0" />
  </route>
  <route id="22" town="town04" weather="HardRain" daylight="Twilight" length="2249.2">
    <waypoint x="-1.750" y="357.096" z="0.0" />
    <waypoint x="20.829" y="421.750" z="0.0" />
    <waypoint x="421.750" y="-20.527" z="0.0" />
    <waypoint x="-21.223" y="-421.750" z="0.0" />
    <waypoint x="-421.750" y="-259.978" z="0.0" />
  </route>
  <route id="23" town="town04" weather="WetCloudy" daylight="Night" length="2616.3">
    <waypoint x="47.098" y="111.750" z="0.0" />
    <waypoint x="111.750" y="-14.024" z="0.0" />
    <waypoint x="-13.942" y="-111.750" z="0.0" />
    <waypoint x="-96.379" y="1.750" z="0.0" />
    <waypoint x="13.591" y="1.750" z="0.0" />
    <waypoint x="123.562" y="1.750" z="0.0" />
    <waypoint x="421.750" y="-21.239" z="0.0" />
    <waypoint x="-1.750" y="-399.226" z="0.0" />
    <waypoint x="-1.750" y="-96.308" z="0.0" />
    <waypoint x="-1.750" y="13.663" z="0.0" />
    <waypoint x="-1.750" y="123.633" z="0.0" />
    <waypoint x="-1.750" y="262.596" z="0.0" />
  </route>
  <route id="24" town="town05" weather="MidRain" daylight="Noon" length="773.6">
    <waypoint x="346.750" y="289.210" z="0.0" />
    <waypoint x="346.750" y="189.259" z="0.0" />
    <waypoint x="323.547" y="103.250" z="0.0" />
    <waypoint x="317.550" y="103.250" z="0.0" />
    <waypoint x="302.037" y="99.750" z="0.0" />
    <waypoint x="235.250" y="87.813" z="0.0" />
    <waypoint x="247.403" y="5.250" z="0.0" />
    <waypoint x="366.345" y="5.250" z="0.0" />
    <waypoint x="477.291" y="5.250" z="0.0" />
    <waypoint x="632.215" y="5.250" z="0.0" />
  </route>
  <route id="25" town="town05" weather="WetCloudy" daylight="Sunset" length="1019.0">
    <waypoint x="350.250" y="239.785" z="0.0" />
    <waypoint x="323.647" y="208.250" z="0.0" />
    <waypoint x="228.250" y="231.010" z="0.0" />
    <waypoint x="228.250" y="332.912" z="0.0" />
    <waypoint x="228.250" y="437.812" z="0.0" />
    <waypoint x="247.975" y="526.750" z="0.0" />
    <waypoint x="346.750" y="504.372" z="0.0" />
    <waypoint x="323.707" y="418.250" z="0.0" />
    <waypoint x="317.713" y="418.250" z="0.0" />
    <waypoint x="302.207" y="414.750" z="0.0" />
    <waypoint x="235.250" y="402.019" z="0.0" />
    <waypoint x="247.156" y="320.250" z="0.0" />
    <waypoint x="366.042" y="320.250" z="0.0" />
    <waypoint x="399.010" y="320.250" z="0.0" />
  </route>
  <route id="26" town="town05" weather="HardRain" daylight="Night" length="1302.5">
    <waypoint x="209.306" y="519.750" z="0.0" />
    <waypoint x="97.344" y="519.750" z="0.0" />
    <waypoint x="17.827" y="425.250" z="0.0" />
    <waypoint x="132.788" y="425.250" z="0.0" />
    <waypoint x="138.786" y="425.250" z="0.0" />
    <waypoint x="154.302" y="421.750" z="0.0" />
    <waypoint x="231.750" y="402.468" z="0.0" />
    <waypoint x="231.750" y="297.504" z="0.0" />
    <waypoint x="208.778" y="208.250" z="0.0" />
    <waypoint x="202.780" y="208.250" z="0.0" />
    <waypoint x="171.748" y="201.250" z="0.0" />
    <waypoint x="120.250" y="189.498" z="0.0" />
    <waypoint x="132.733" y="110.250" z="0.0" />
    <waypoint x="224.750" y="122.960" z="0.0" />
    <waypoint x="224.750" y="128.958" z="0.0" />
    <waypoint x="228.250" y="144.473" z="0.0" />
    <waypoint x="251.207" y="211.750" z="0.0" />
    <waypoint x="346.750" y="189.069" z="0.0" />
    <waypoint x="346.750" y="124.091" z="0.0" />
  </route>
  <route id="27" town="town05" weather="Cloudy" daylight="Dawn" length="1491.4">
    <waypoint x="312.443" y="418.250" z="0.0" />
    <waypoint x="228.250" y="437.782" z="0.0" />
    <waypoint x="228.250" y="443.780" z="0.0" />
    <waypoint x="224.750" y="459.295" z="0.0" />
    <waypoint x="212.469" y="519.750" z="0.0" />
    <waypoint x="97.512" y="519.750" z="0.0" />
    <waypoint x="5.250" y="402.612" z="0.0" />
    <waypoint x="5.250" y="297.651" z="0.0" />
    <waypoint x="5.250" y="188.691" z="0.0" />
    <waypoint x="5.250" y="87.728" z="0.0" />
    <waypoint x="132.171" y="5.250" z="0.0" />
    <waypoint x="247.129" y="5.250" z="0.0" />
    <waypoint x="366.085" y="5.250" z="0.0" />
    <waypoint x="477.044" y="5.250" z="0.0" />
    <waypoint x="598.000" y="5.250" z="0.0" />
  </route>
  <route id="28" town="town05" weather="Wet" daylight="Morning" length="2188.4">
    <waypoint x="273.407" y="201.250" z="0.0" />
    <waypoint x="235.250" y="189.146" z="0.0" />
    <waypoint x="247.098" y="110.250" z="0.0" />
    <waypoint x="336.250" y="126.349" z="0.0" />
    <waypoint x="336.250" y="231.329" z="0.0" />
    <waypoint x="336.250" y="336.309" z="0.0" />
    <waypoint x="324.437" y="414.750" z="0.0" />
    <waypoint x="318.439" y="414.750" z="0.0" />
    <waypoint x="301.920" y="418.250" z="0.0" />
    <waypoint x="228.250" y="437.324" z="0.0" />
    <waypoint x="247.565" y="526.750" z="0.0" />
    <waypoint x="346.750" y="503.695" z="0.0" />
    <waypoint x="346.750" y="398.715" z="0.0" />
    <waypoint x="323.973" y="313.250" z="0.0" />
    <waypoint x="317.974" y="313.250" z="0.0" />
    <waypoint x="302.455" y="309.750" z="0.0" />
    <waypoint x="235.250" y="297.209" z="0.0" />
    <waypoint x="251.044" y="218.750" z="0.0" />
    <waypoint x="366.022" y="218.750" z="0.0" />
    <waypoint x="372.021" y="218.750" z="0.0" />
    <waypoint x="403.058" y="211.750" z="0.0" />
    <waypoint x="461.750" y="189.195" z="0.0" />
    <waypoint x="461.750" y="87.214" z="0.0" />
    <waypoint x="461.750" y="81.215" z="0.0" />
    <waypoint x="465.250" y="65.697" z="0.0" />
    <waypoint x="477.551" y="5.250" z="0.0" />
    <waypoint x="684.750" y="122.465" z="0.0" />
    <waypoint x="669.283" y="201.250" z="0.0" />
    <waypoint x="663.284" y="201.250" z="0.0" />
    <waypoint x="632.247" y="208.250" z="0.0" />
    <waypoint x="573.250" y="232.500" z="0.0" />
  </route>
  <route id="29" town="town05" weather="SoftRain" daylight="Twilight" length="2475.4">
    <waypoint x="353.750" y="450.592" z="0.0" />
    <waypoint x="353.750" y="398.602" z="0.0" />
    <waypoint x="365.653" y="320.250" z="0.0" />
    <waypoint x="454.750" y="332.896" z="0.0" />
    <waypoint x="442.859" y="414.750" z="0.0" />
    <waypoint x="323.881" y="414.750" z="0.0" />
    <waypoint x="317.882" y="414.750" z="0.0" />
    <waypoint x="302.363" y="418.250" z="0.0" />
    <waypoint x="228.250" y="437.882" z="0.0" />
    <waypoint x="247.124" y="526.750" z="0.0" />
    <waypoint x="366.103" y="526.750" z="0.0" />
    <waypoint x="477.083" y="526.750" z="0.0" />
    <waypoint x="576.750" y="507.677" z="0.0" />
    <waypoint x="576.750" y="501.678" z="0.0" />
    <waypoint x="580.250" y="485.159" z="0.0" />
    <waypoint x="592.089" y="425.250" z="0.0" />
    <waypoint x="598.088" y="425.250" z="0.0" />
    <waypoint x="614.606" y="421.750" z="0.0" />
    <waypoint x="691.750" y="402.149" z="0.0" />
    <waypoint x="672.907" y="313.250" z="0.0" />
    <waypoint x="573.250" y="332.334" z="0.0" />
    <waypoint x="573.250" y="437.315" z="0.0" />
    <waypoint x="592.557" y="526.750" z="0.0" />
    <waypoint x="672.244" y="418.250" z="0.0" />
    <waypoint x="666.245" y="418.250" z="0.0" />
    <waypoint x="650.727" y="414.750" z="0.0" />
    <waypoint x="580.250" y="402.480" z="0.0" />
    <waypoint x="592.764" y="320.250" z="0.0" />
    <waypoint x="684.750" y="332.007" z="0.0" />
    <waypoint x="684.750" y="437.988" z="0.0" />
    <waypoint x="557.074" y="519.750" z="0.0" />
    <waypoint x="516.082" y="519.750" z="0.0" />
  </route>
  <route id="30" town="town06" weather="WetCloudy" daylight="Noon" length="741.8">
    <waypoint x="985.593" y="314.750" z="0.0" />
    <waypoint x="938.601" y="314.750" z="0.0" />
    <waypoint x="618.660" y="314.750" z="0.0" />
    <waypoint x="612.662" y="314.750" z="0.0" />
    <waypoint x="597.143" y="311.250" z="0.0" />
    <waypoint x="325.250" y="298.925" z="0.0" />
    <waypoint x="325.250" y="225.939" z="0.0" />
  </route>
  <route id="31" town="town06" weather="Wet" daylight="Dawn" length="933.5">
    <waypoint x="961.750" y="232.661" z="0.0" />
    <waypoint x="938.938" y="158.250" z="0.0" />
    <waypoint x="932.941" y="158.250" z="0.0" />
    <waypoint x="901.912" y="151.250" z="0.0" />
    <waypoint x="641.750" y="139.082" z="0.0" />
    <waypoint x="660.801" y="8.750" z="0.0" />
    <waypoint x="954.750" y="20.941" z="0.0" />
    <waypoint x="954.750" y="112.902" z="0.0" />
  </route>
  <route id="32" town="town06" weather="MidRain" daylight="Morning" length="1261.1">
    <waypoint x="149.885" y="1.750" z="0.0" />
    <waypoint x="340.753" y="1.750" z="0.0" />
    <waypoint x="346.749" y="1.750" z="0.0" />
    <waypoint x="377.770" y="8.750" z="0.0" />
    <waypoint x="638.250" y="20.530" z="0.0" />
    <waypoint x="638.250" y="181.419" z="0.0" />
    <waypoint x="618.736" y="311.250" z="0.0" />
    <waypoint x="325.250" y="298.674" z="0.0" />
    <waypoint x="325.250" y="292.679" z="0.0" />
    <waypoint x="321.750" y="277.168" z="0.0" />
    <waypoint x="297.500" y="158.250" z="0.0" />
  </route>
  <route id="33" town="town06" weather="Cloudy" daylight="Twilight" length="1698.2">
    <waypoint x="425.694" y="165.250" z="0.0" />
    <waypoint x="441.208" y="161.750" z="0.0" />
    <waypoint x="641.750" y="139.125" z="0.0" />
    <waypoint x="619.432" y="-1.750" z="0.0" />
    <waypoint x="318.250" y="21.189" z="0.0" />
    <waypoint x="318.250" y="27.187" z="0.0" />
    <waypoint x="314.750" y="42.701" z="0.0" />
    <waypoint x="299.082" y="151.250" z="0.0" />
    <waypoint x="8.750" y="138.953" z="0.0" />
    <waypoint x="341.466" y="8.750" z="0.0" />
    <waypoint x="443.421" y="8.750" z="0.0" />
  </route>
  <route id="34" town="town06" weather="SoftRain" daylight="Night" length="1874.2">
    <waypoint x="795.073" y="5.250" z="0.0" />
    <waypoint x="981.000" y="5.250" z="0.0" />
    <waypoint x="1300.874" y="5.250" z="0.0" />
    <waypoint x="1594.750" y="180.814" z="0.0" />
    <waypoint x="1560.128" y="314.750" z="0.0" />
    <waypoint x="1544.613" y="311.250" z="0.0" />
    <waypoint x="1281.750" y="298.775" z="0.0" />
    <waypoint x="1259.074" y="158.250" z="0.0" />
    <waypoint x="1253.077" y="158.250" z="0.0" />
    <waypoint x="1222.046" y="151.250" z="0.0" />
    <waypoint x="965.250" y="138.881" z="0.0" />
    <waypoint x="965.250" y="131.883" z="0.0" />
  </route>
  <route id="35" town="town06" weather="HardRain" daylight="Sunset" length="2279.9">
    <waypoint x="124.033" y="154.750" z="0.0" />
    <waypoint x="108.512" y="151.250" z="0.0" />
    <waypoint x="8.750" y="139.253" z="0.0" />
    <waypoint x="341.357" y="8.750" z="0.0" />
    <waypoint x="638.250" y="21.296" z="0.0" />
    <waypoint x="618.762" y="151.250" z="0.0" />
    <waypoint x="612.762" y="151.250" z="0.0" />
    <waypoint x="581.720" y="158.250" z="0.0" />
    <waypoint x="318.250" y="181.036" z="0.0" />
    <waypoint x="340.795" y="321.750" z="0.0" />
    <waypoint x="660.788" y="321.750" z="0.0" />
    <waypoint x="980.782" y="321.750" z="0.0" />
    <waypoint x="1121.780" y="321.750" z="0.0" />
  </route>
</routes>
