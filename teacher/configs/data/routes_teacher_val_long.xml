<?xml version='1.0' encoding='utf-8'?>
<routes suite="teacher_val_long" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="0" town="town01" weather="Clear" daylight="Noon" length="1408.7">
    <waypoint x="520.965" y="398.250" z="0.0" />
    <waypoint x="441.741" y="385.720" z="0.0" />
    <waypoint x="425.983" y="296.317" z="0.0" />
    <waypoint x="315.020" y="298.403" z="0.0" />
    <waypoint x="206.082" y="300.908" z="0.0" />
    <waypoint x="98.165" y="297.336" z="0.0" />
    <waypoint x="-1.750" y="313.519" z="0.0" />
    <waypoint x="124.465" y="401.750" z="0.0" />
    <waypoint x="234.449" y="401.750" z="0.0" />
    <waypoint x="331.634" y="385.758" z="0.0" />
    <waypoint x="343.314" y="301.209" z="0.0" />
    <waypoint x="454.285" y="299.865" z="0.0" />
    <waypoint x="551.750" y="285.870" z="0.0" />
    <waypoint x="551.750" y="238.877" z="0.0" />
  </route>
  <route id="1" town="town01" weather="Clear" daylight="Noon" length="1397.5">
    <waypoint x="473.416" y="102.172" z="0.0" />
    <waypoint x="548.250" y="113.686" z="0.0" />
    <waypoint x="536.235" y="198.602" z="0.0" />
    <waypoint x="429.292" y="200.792" z="0.0" />
    <waypoint x="318.334" y="199.180" z="0.0" />
    <waypoint x="219.188" y="184.472" z="0.0" />
    <waypoint x="224.991" y="83.710" z="0.0" />
    <waypoint x="233.699" y="1.750" z="0.0" />
    <waypoint x="328.451" y="13.844" z="0.0" />
    <waypoint x="345.117" y="101.619" z="0.0" />
    <waypoint x="444.472" y="86.674" z="0.0" />
    <waypoint x="453.709" y="1.750" z="0.0" />
    <waypoint x="535.641" y="98.329" z="0.0" />
    <waypoint x="427.672" y="98.725" z="0.0" />
  </route>
  <route id="2" town="town01" weather="Clear" daylight="Noon" length="1983.9">
    <waypoint x="28.778" y="301.482" z="0.0" />
    <waypoint x="113.527" y="284.604" z="0.0" />
    <waypoint x="111.209" y="185.705" z="0.0" />
    <waypoint x="99.388" y="100.839" z="0.0" />
    <waypoint x="-1.750" y="114.440" z="0.0" />
    <waypoint x="14.148" y="201.758" z="0.0" />
    <waypoint x="107.535" y="214.419" z="0.0" />
    <waypoint x="125.961" y="301.246" z="0.0" />
    <waypoint x="233.840" y="304.524" z="0.0" />
    <waypoint x="342.734" y="301.219" z="0.0" />
    <waypoint x="453.666" y="299.853" z="0.0" />
    <waypoint x="551.750" y="285.528" z="0.0" />
    <waypoint x="551.750" y="185.578" z="0.0" />
    <waypoint x="551.750" y="85.628" z="0.0" />
    <waypoint x="425.754" y="-1.750" z="0.0" />
    <waypoint x="315.809" y="-1.750" z="0.0" />
    <waypoint x="205.864" y="-1.750" z="0.0" />
    <waypoint x="95.919" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="23.000" z="0.0" />
  </route>
  <route id="3" town="town03" weather="Clear" daylight="Noon" length="1507.0">
    <waypoint x="380.482" y="-1.750" z="0.0" />
    <waypoint x="345.503" y="-1.750" z="0.0" />
    <waypoint x="222.577" y="-1.750" z="0.0" />
    <waypoint x="118.703" y="14.299" z="0.0" />
    <waypoint x="137.879" y="115.081" z="0.0" />
    <waypoint x="255.790" y="113.045" z="0.0" />
    <waypoint x="360.537" y="123.327" z="0.0" />
    <waypoint x="343.951" y="211.780" z="0.0" />
    <waypoint x="216.133" y="206.909" z="0.0" />
    <waypoint x="120.953" y="195.533" z="0.0" />
    <waypoint x="109.830" y="111.426" z="0.0" />
    <waypoint x="1.750" y="95.857" z="0.0" />
    <waypoint x="134.486" y="1.750" z="0.0" />
    <waypoint x="257.412" y="1.750" z="0.0" />
    <waypoint x="261.409" y="1.750" z="0.0" />
  </route>
  <route id="4" town="town03" weather="Clear" daylight="Noon" length="1852.2">
    <waypoint x="358.705" y="24.734" z="0.0" />
    <waypoint x="360.544" y="123.682" z="0.0" />
    <waypoint x="385.435" y="222.089" z="0.0" />
    <waypoint x="479.794" y="194.347" z="0.0" />
    <waypoint x="464.826" y="107.639" z="0.0" />
    <waypoint x="347.869" y="107.891" z="0.0" />
    <waypoint x="219.934" y="110.173" z="0.0" />
    <waypoint x="109.987" y="111.431" z="0.0" />
    <waypoint x="-1.750" y="123.859" z="0.0" />
    <waypoint x="20.902" y="221.064" z="0.0" />
    <waypoint x="138.811" y="217.771" z="0.0" />
    <waypoint x="239.355" y="194.641" z="0.0" />
    <waypoint x="239.375" y="188.643" z="0.0" />
    <waypoint x="242.932" y="172.140" z="0.0" />
    <waypoint x="255.414" y="113.051" z="0.0" />
    <waypoint x="363.504" y="95.285" z="0.0" />
    <waypoint x="374.035" y="1.750" z="0.0" />
    <waypoint x="598.250" y="83.405" z="0.0" />
  </route>
  <route id="5" town="town03" weather="Clear" daylight="Noon" length="1479.5">
    <waypoint x="320.424" y="217.687" z="0.0" />
    <waypoint x="290.750" y="209.290" z="0.0" />
    <waypoint x="242.854" y="194.916" z="0.0" />
    <waypoint x="242.874" y="188.918" z="0.0" />
    <waypoint x="239.431" y="172.389" z="0.0" />
    <waypoint x="220.261" y="110.168" z="0.0" />
    <waypoint x="109.305" y="111.411" z="0.0" />
    <waypoint x="-1.750" y="123.553" z="0.0" />
    <waypoint x="20.605" y="221.074" z="0.0" />
    <waypoint x="139.524" y="217.768" z="0.0" />
    <waypoint x="145.523" y="217.740" z="0.0" />
    <waypoint x="176.589" y="224.594" z="0.0" />
    <waypoint x="232.574" y="236.743" z="0.0" />
    <waypoint x="232.657" y="242.741" z="0.0" />
    <waypoint x="236.371" y="258.208" z="0.0" />
    <waypoint x="256.862" y="328.164" z="0.0" />
    <waypoint x="358.642" y="310.939" z="0.0" />
    <waypoint x="385.960" y="229.071" z="0.0" />
    <waypoint x="472.498" y="236.469" z="0.0" />
    <waypoint x="475.750" y="345.384" z="0.0" />
    <waypoint x="462.445" y="438.250" z="0.0" />
    <waypoint x="361.171" y="424.446" z="0.0" />
  </route>
  <route id="6" town="town04" weather="Clear" daylight="Noon" length="1443.8">
    <waypoint x="90.830" y="-1.750" z="0.0" />
    <waypoint x="-14.163" y="-1.750" z="0.0" />
    <waypoint x="-108.250" y="-14.416" z="0.0" />
    <waypoint x="1.750" y="-123.636" z="0.0" />
    <waypoint x="20.559" y="-411.250" z="0.0" />
    <waypoint x="411.250" y="-53.007" z="0.0" />
  </route>
  <route id="7" town="town04" weather="Clear" daylight="Noon" length="1790.5">
    <waypoint x="-289.002" y="418.250" z="0.0" />
    <waypoint x="-418.250" y="-21.348" z="0.0" />
    <waypoint x="20.625" y="-418.250" z="0.0" />
    <waypoint x="418.250" y="-355.000" z="0.0" />
  </route>
  <route id="8" town="town04" weather="Clear" daylight="Noon" length="1559.9">
    <waypoint x="-114.834" y="-428.750" z="0.0" />
    <waypoint x="-428.750" y="20.769" z="0.0" />
    <waypoint x="-350.274" y="428.750" z="0.0" />
    <waypoint x="-319.234" y="421.750" z="0.0" />
    <waypoint x="1.750" y="397.500" z="0.0" />
  </route>
  <route id="9" town="town06" weather="Clear" daylight="Noon" length="1401.6">
    <waypoint x="-1.750" y="107.010" z="0.0" />
    <waypoint x="-1.750" y="180.993" z="0.0" />
    <waypoint x="321.750" y="299.231" z="0.0" />
    <waypoint x="321.750" y="139.268" z="0.0" />
    <waypoint x="298.543" y="-1.750" z="0.0" />
    <waypoint x="21.234" y="161.750" z="0.0" />
    <waypoint x="103.215" y="161.750" z="0.0" />
  </route>
  <route id="10" town="town06" weather="Clear" daylight="Noon" length="1077.9">
    <waypoint x="1608.750" y="118.714" z="0.0" />
    <waypoint x="1560.597" y="-8.750" z="0.0" />
    <waypoint x="1529.556" y="-1.750" z="0.0" />
    <waypoint x="1278.250" y="21.191" z="0.0" />
    <waypoint x="1300.944" y="161.750" z="0.0" />
    <waypoint x="1306.944" y="161.750" z="0.0" />
    <waypoint x="1337.984" y="168.750" z="0.0" />
    <waypoint x="1591.250" y="181.231" z="0.0" />
    <waypoint x="1546.158" y="311.250" z="0.0" />
  </route>
  <route id="11" town="town06" weather="Clear" daylight="Noon" length="1216.8">
    <waypoint x="470.498" y="151.250" z="0.0" />
    <waypoint x="440.459" y="158.250" z="0.0" />
    <waypoint x="318.250" y="181.283" z="0.0" />
    <waypoint x="341.023" y="321.750" z="0.0" />
    <waypoint x="641.750" y="299.259" z="0.0" />
    <waypoint x="641.750" y="139.281" z="0.0" />
    <waypoint x="618.541" y="-1.750" z="0.0" />
    <waypoint x="355.577" y="-1.750" z="0.0" />
  </route>
  <route id="12" town="town02" weather="Clear" daylight="Noon" length="1931.4">
    <waypoint x="462.188" y="345.250" z="0.0" />
    <waypoint x="504.750" y="357.439" z="0.0" />
    <waypoint x="407.616" y="419.750" z="0.0" />
    <waypoint x="345.250" y="407.369" z="0.0" />
    <waypoint x="357.878" y="345.250" z="0.0" />
    <waypoint x="363.877" y="345.250" z="0.0" />
    <waypoint x="379.395" y="341.750" z="0.0" />
    <waypoint x="426.750" y="322.356" z="0.0" />
    <waypoint x="426.750" y="237.372" z="0.0" />
    <waypoint x="407.127" y="168.250" z="0.0" />
    <waypoint x="401.128" y="168.250" z="0.0" />
    <waypoint x="385.610" y="164.750" z="0.0" />
    <waypoint x="345.250" y="152.358" z="0.0" />
    <waypoint x="345.250" y="67.375" z="0.0" />
    <waypoint x="345.250" y="61.376" z="0.0" />
    <waypoint x="341.750" y="45.857" z="0.0" />
    <waypoint x="322.608" y="-1.750" z="0.0" />
    <waypoint x="237.625" y="-1.750" z="0.0" />
    <waypoint x="152.641" y="-1.750" z="0.0" />
    <waypoint x="83.250" y="17.604" z="0.0" />
    <waypoint x="83.250" y="23.603" z="0.0" />
    <waypoint x="79.750" y="39.121" z="0.0" />
    <waypoint x="67.627" y="79.750" z="0.0" />
    <waypoint x="5.250" y="67.380" z="0.0" />
    <waypoint x="102.565" y="5.250" z="0.0" />
    <waypoint x="164.750" y="17.812" z="0.0" />
    <waypoint x="164.750" y="102.796" z="0.0" />
    <waypoint x="152.957" y="164.750" z="0.0" />
    <waypoint x="90.250" y="152.709" z="0.0" />
    <waypoint x="90.250" y="67.726" z="0.0" />
    <waypoint x="90.250" y="61.727" z="0.0" />
    <waypoint x="86.750" y="45.209" z="0.0" />
    <waypoint x="67.959" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="23.000" z="0.0" />
  </route>
  <route id="13" town="town02" weather="Clear" daylight="Noon" length="1422.9">
    <waypoint x="515.250" y="373.512" z="0.0" />
    <waypoint x="515.250" y="322.545" z="0.0" />
    <waypoint x="515.250" y="316.549" z="0.0" />
    <waypoint x="511.750" y="300.038" z="0.0" />
    <waypoint x="492.816" y="253.250" z="0.0" />
    <waypoint x="407.871" y="253.250" z="0.0" />
    <waypoint x="401.874" y="253.250" z="0.0" />
    <waypoint x="385.364" y="249.750" z="0.0" />
    <waypoint x="345.250" y="237.135" z="0.0" />
    <waypoint x="345.250" y="152.190" z="0.0" />
    <waypoint x="345.250" y="146.193" z="0.0" />
    <waypoint x="341.750" y="130.682" z="0.0" />
    <waypoint x="322.460" y="83.250" z="0.0" />
    <waypoint x="253.250" y="102.747" z="0.0" />
    <waypoint x="253.250" y="187.693" z="0.0" />
    <waypoint x="253.250" y="193.689" z="0.0" />
    <waypoint x="249.750" y="209.200" z="0.0" />
    <waypoint x="237.571" y="249.750" z="0.0" />
    <waypoint x="175.250" y="237.356" z="0.0" />
    <waypoint x="175.250" y="152.410" z="0.0" />
    <waypoint x="175.250" y="67.465" z="0.0" />
    <waypoint x="187.750" y="5.250" z="0.0" />
    <waypoint x="249.750" y="17.965" z="0.0" />
    <waypoint x="249.750" y="23.961" z="0.0" />
    <waypoint x="253.250" y="39.472" z="0.0" />
    <waypoint x="272.694" y="86.750" z="0.0" />
    <waypoint x="278.690" y="86.750" z="0.0" />
    <waypoint x="294.201" y="90.250" z="0.0" />
    <waypoint x="334.750" y="102.431" z="0.0" />
    <waypoint x="322.354" y="164.750" z="0.0" />
    <waypoint x="260.250" y="152.139" z="0.0" />
    <waypoint x="260.250" y="101.172" z="0.0" />
  </route>
  <route id="14" town="town02" weather="Clear" daylight="Noon" length="1206.0">
    <waypoint x="83.250" y="113.492" z="0.0" />
    <waypoint x="102.702" y="171.750" z="0.0" />
    <waypoint x="171.750" y="152.096" z="0.0" />
    <waypoint x="171.750" y="146.101" z="0.0" />
    <waypoint x="175.250" y="130.591" z="0.0" />
    <waypoint x="187.635" y="90.250" z="0.0" />
    <waypoint x="193.631" y="90.250" z="0.0" />
    <waypoint x="209.140" y="86.750" z="0.0" />
    <waypoint x="256.750" y="67.642" z="0.0" />
    <waypoint x="237.440" y="-1.750" z="0.0" />
    <waypoint x="168.250" y="17.762" z="0.0" />
    <waypoint x="168.250" y="23.757" z="0.0" />
    <waypoint x="164.750" y="39.267" z="0.0" />
    <waypoint x="152.507" y="79.750" z="0.0" />
    <waypoint x="90.250" y="67.297" z="0.0" />
    <waypoint x="90.250" y="61.301" z="0.0" />
    <waypoint x="86.750" y="45.791" z="0.0" />
    <waypoint x="67.574" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="102.284" z="0.0" />
    <waypoint x="17.485" y="171.750" z="0.0" />
    <waypoint x="86.750" y="152.313" z="0.0" />
    <waypoint x="86.750" y="146.317" z="0.0" />
    <waypoint x="90.250" y="130.807" z="0.0" />
    <waypoint x="102.418" y="90.250" z="0.0" />
    <waypoint x="108.414" y="90.250" z="0.0" />
    <waypoint x="124.923" y="86.750" z="0.0" />
    <waypoint x="171.750" y="67.858" z="0.0" />
    <waypoint x="171.750" y="36.881" z="0.0" />
  </route>
</routes>
