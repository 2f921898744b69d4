<?xml version='1.0' encoding='utf-8'?>
<routes suite="train_town01" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="0" town="town01" weather="Clear" daylight="Noon" length="483.6">
    <waypoint x="109.076" y="25.168" z="0.0" />
    <waypoint x="110.961" y="117.067" z="0.0" />
    <waypoint x="122.794" y="201.543" z="0.0" />
    <waypoint x="215.198" y="212.429" z="0.0" />
    <waypoint x="218.372" y="317.307" z="0.0" />
    <waypoint x="204.500" y="398.250" z="0.0" />
  </route>
  <route id="1" town="town01" weather="Clear" daylight="Noon" length="245.9">
    <waypoint x="257.877" y="100.171" z="0.0" />
    <waypoint x="332.989" y="85.430" z="0.0" />
    <waypoint x="315.807" y="-1.750" z="0.0" />
    <waypoint x="253.834" y="-1.750" z="0.0" />
  </route>
  <route id="2" town="town01" weather="Clear" daylight="Noon" length="288.1">
    <waypoint x="219.713" y="37.828" z="0.0" />
    <waypoint x="221.023" y="111.547" z="0.0" />
    <waypoint x="230.469" y="200.157" z="0.0" />
    <waypoint x="334.128" y="185.821" z="0.0" />
  </route>
  <route id="3" town="town01" weather="Clear" daylight="Noon" length="563.4">
    <waypoint x="294.396" y="398.250" z="0.0" />
    <waypoint x="221.770" y="386.212" z="0.0" />
    <waypoint x="206.715" y="300.933" z="0.0" />
    <waypoint x="113.532" y="284.752" z="0.0" />
    <waypoint x="123.290" y="201.534" z="0.0" />
    <waypoint x="230.160" y="200.148" z="0.0" />
    <waypoint x="317.032" y="202.644" z="0.0" />
  </route>
  <route id="4" town="town01" weather="Clear" daylight="Noon" length="490.3">
    <waypoint x="218.813" y="141.700" z="0.0" />
    <waypoint x="229.928" y="200.141" z="0.0" />
    <waypoint x="334.142" y="187.141" z="0.0" />
    <waypoint x="345.323" y="101.620" z="0.0" />
    <waypoint x="444.469" y="86.575" z="0.0" />
    <waypoint x="426.167" y="-1.750" z="0.0" />
    <waypoint x="421.173" y="-1.750" z="0.0" />
  </route>
  <route id="5" town="town01" weather="Clear" daylight="Noon" length="577.3">
    <waypoint x="329.438" y="81.941" z="0.0" />
    <waypoint x="317.846" y="97.769" z="0.0" />
    <waypoint x="225.006" y="84.072" z="0.0" />
    <waypoint x="234.258" y="1.750" z="0.0" />
    <waypoint x="344.133" y="1.750" z="0.0" />
    <waypoint x="438.691" y="14.084" z="0.0" />
    <waypoint x="429.316" y="98.737" z="0.0" />
    <waypoint x="373.381" y="98.326" z="0.0" />
  </route>
  <route id="6" town="town01" weather="Clear" daylight="Noon" length="486.4">
    <waypoint x="85.296" y="100.472" z="0.0" />
    <waypoint x="1.750" y="86.326" z="0.0" />
    <waypoint x="108.708" y="13.982" z="0.0" />
    <waypoint x="110.973" y="116.814" z="0.0" />
    <waypoint x="107.577" y="215.613" z="0.0" />
  </route>
  <route id="7" town="town01" weather="Clear" daylight="Noon" length="314.5">
    <waypoint x="249.279" y="100.014" z="0.0" />
    <waypoint x="345.117" y="101.619" z="0.0" />
    <waypoint x="456.940" y="102.263" z="0.0" />
    <waypoint x="551.750" y="84.500" z="0.0" />
  </route>
  <route id="8" town="town01" weather="Clear" daylight="Noon" length="465.3">
    <waypoint x="399.575" y="401.750" z="0.0" />
    <waypoint x="454.491" y="401.750" z="0.0" />
    <waypoint x="551.750" y="285.848" z="0.0" />
    <waypoint x="536.088" y="198.606" z="0.0" />
    <waypoint x="428.282" y="200.779" z="0.0" />
  </route>
  <route id="9" town="town01" weather="Clear" daylight="Noon" length="398.9">
    <waypoint x="93.699" y="297.378" z="0.0" />
    <waypoint x="1.750" y="286.409" z="0.0" />
    <waypoint x="1.750" y="186.431" z="0.0" />
    <waypoint x="1.750" y="86.453" z="0.0" />
    <waypoint x="23.000" y="1.750" z="0.0" />
  </route>
  <route id="10" town="town01" weather="Clear" daylight="Noon" length="372.7">
    <waypoint x="109.502" y="147.812" z="0.0" />
    <waypoint x="107.510" y="213.713" z="0.0" />
    <waypoint x="98.231" y="297.336" z="0.0" />
    <waypoint x="1.750" y="285.997" z="0.0" />
    <waypoint x="1.750" y="186.072" z="0.0" />
    <waypoint x="1.750" y="176.080" z="0.0" />
  </route>
  <route id="11" town="town01" weather="Clear" daylight="Noon" length="285.2">
    <waypoint x="190.258" y="200.254" z="0.0" />
    <waypoint x="230.147" y="200.148" z="0.0" />
    <waypoint x="334.141" y="187.089" z="0.0" />
    <waypoint x="345.239" y="101.620" z="0.0" />
    <waypoint x="382.139" y="101.891" z="0.0" />
  </route>
  <route id="12" town="town01" weather="Clear" daylight="Noon" length="241.0">
    <waypoint x="-1.750" y="72.692" z="0.0" />
    <waypoint x="-1.750" y="113.524" z="0.0" />
    <waypoint x="-1.750" y="214.110" z="0.0" />
    <waypoint x="15.516" y="301.606" z="0.0" />
  </route>
  <route id="13" town="town01" weather="Clear" daylight="Noon" length="362.8">
    <waypoint x="219.505" y="32.467" z="0.0" />
    <waypoint x="237.781" y="99.803" z="0.0" />
    <waypoint x="345.697" y="101.623" z="0.0" />
    <waypoint x="457.624" y="102.259" z="0.0" />
    <waypoint x="522.581" y="101.901" z="0.0" />
  </route>
  <route id="14" town="town01" weather="Clear" daylight="Noon" length="345.3">
    <waypoint x="333.799" y="155.423" z="0.0" />
    <waypoint x="332.991" y="85.562" z="0.0" />
    <waypoint x="316.086" y="-1.750" z="0.0" />
    <waypoint x="218.779" y="13.691" z="0.0" />
    <waypoint x="221.481" y="83.504" z="0.0" />
  </route>
  <route id="15" town="town01" weather="Clear" daylight="Noon" length="491.3">
    <waypoint x="186.546" y="401.750" z="0.0" />
    <waypoint x="221.771" y="385.765" z="0.0" />
    <waypoint x="221.390" y="288.901" z="0.0" />
    <waypoint x="219.215" y="184.106" z="0.0" />
    <waypoint x="238.053" y="99.808" z="0.0" />
    <waypoint x="345.891" y="101.625" z="0.0" />
    <waypoint x="387.833" y="101.933" z="0.0" />
  </route>
  <route id="16" town="town01" weather="Clear" daylight="Noon" length="346.0">
    <waypoint x="548.250" y="269.628" z="0.0" />
    <waypoint x="536.090" y="297.976" z="0.0" />
    <waypoint x="442.248" y="283.898" z="0.0" />
    <waypoint x="458.159" y="204.104" z="0.0" />
    <waypoint x="551.750" y="185.535" z="0.0" />
    <waypoint x="551.750" y="172.568" z="0.0" />
  </route>
  <route id="17" town="town01" weather="Clear" daylight="Noon" length="263.3">
    <waypoint x="548.250" y="68.640" z="0.0" />
    <waypoint x="536.235" y="98.326" z="0.0" />
    <waypoint x="429.525" y="98.739" z="0.0" />
    <waypoint x="329.854" y="114.257" z="0.0" />
    <waypoint x="329.940" y="122.235" z="0.0" />
  </route>
  <route id="18" town="town01" weather="Clear" daylight="Noon" length="476.9">
    <waypoint x="77.487" y="-1.750" z="0.0" />
    <waypoint x="14.087" y="102.118" z="0.0" />
    <waypoint x="114.680" y="89.172" z="0.0" />
    <waypoint x="124.239" y="1.750" z="0.0" />
    <waypoint x="209.237" y="1.750" z="0.0" />
  </route>
  <route id="19" town="town01" weather="Clear" daylight="Noon" length="404.3">
    <waypoint x="551.750" y="238.368" z="0.0" />
    <waypoint x="551.750" y="186.456" z="0.0" />
    <waypoint x="535.830" y="98.328" z="0.0" />
    <waypoint x="429.011" y="98.735" z="0.0" />
    <waypoint x="332.989" y="85.382" z="0.0" />
    <waypoint x="332.381" y="43.457" z="0.0" />
  </route>
  <route id="20" town="town01" weather="Clear" daylight="Noon" length="532.4">
    <waypoint x="111.772" y="173.827" z="0.0" />
    <waypoint x="114.674" y="88.992" z="0.0" />
    <waypoint x="124.313" y="1.750" z="0.0" />
    <waypoint x="218.799" y="14.219" z="0.0" />
    <waypoint x="237.462" y="99.797" z="0.0" />
    <waypoint x="332.997" y="85.930" z="0.0" />
    <waypoint x="332.316" y="38.987" z="0.0" />
  </route>
  <route id="21" town="town01" weather="Clear" daylight="Noon" length="425.0">
    <waypoint x="472.616" y="296.725" z="0.0" />
    <waypoint x="442.238" y="284.145" z="0.0" />
    <waypoint x="458.141" y="204.104" z="0.0" />
    <waypoint x="548.250" y="213.526" z="0.0" />
    <waypoint x="548.250" y="313.525" z="0.0" />
    <waypoint x="527.000" y="398.250" z="0.0" />
  </route>
  <route id="22" town="town01" weather="Clear" daylight="Noon" length="371.6">
    <waypoint x="-1.750" y="257.612" z="0.0" />
    <waypoint x="14.376" y="301.616" z="0.0" />
    <waypoint x="126.262" y="301.258" z="0.0" />
    <waypoint x="221.396" y="289.057" z="0.0" />
    <waypoint x="231.885" y="200.198" z="0.0" />
  </route>
  <route id="23" town="town01" weather="Clear" daylight="Noon" length="478.2">
    <waypoint x="159.116" y="302.556" z="0.0" />
    <waypoint x="221.401" y="289.198" z="0.0" />
    <waypoint x="230.675" y="200.163" z="0.0" />
    <waypoint x="346.442" y="203.262" z="0.0" />
    <waypoint x="458.248" y="204.101" z="0.0" />
    <waypoint x="538.090" y="202.056" z="0.0" />
  </route>
  <route id="24" town="town01" weather="Clear" daylight="Noon" length="290.7">
    <waypoint x="374.511" y="300.684" z="0.0" />
    <waypoint x="438.195" y="311.682" z="0.0" />
    <waypoint x="426.151" y="398.250" z="0.0" />
    <waypoint x="316.264" y="398.250" z="0.0" />
    <waypoint x="302.279" y="398.250" z="0.0" />
  </route>
  <route id="25" town="town01" weather="Clear" daylight="Noon" length="275.0">
    <waypoint x="222.729" y="25.250" z="0.0" />
    <waypoint x="205.868" y="-1.750" z="0.0" />
    <waypoint x="108.699" y="13.712" z="0.0" />
    <waypoint x="110.949" y="117.307" z="0.0" />
    <waypoint x="109.722" y="143.188" z="0.0" />
  </route>
  <route id="26" town="town01" weather="Clear" daylight="Noon" length="303.7">
    <waypoint x="330.277" y="153.400" z="0.0" />
    <waypoint x="346.162" y="203.258" z="0.0" />
    <waypoint x="441.457" y="216.427" z="0.0" />
    <waypoint x="425.576" y="296.324" z="0.0" />
    <waypoint x="374.637" y="297.181" z="0.0" />
  </route>
  <route id="27" town="town01" weather="Clear" daylight="Noon" length="513.0">
    <waypoint x="305.143" y="202.302" z="0.0" />
    <waypoint x="334.148" y="187.753" z="0.0" />
    <waypoint x="332.994" y="85.759" z="0.0" />
    <waypoint x="343.580" y="1.750" z="0.0" />
    <waypoint x="438.678" y="13.648" z="0.0" />
    <waypoint x="456.781" y="102.264" z="0.0" />
    <waypoint x="534.779" y="101.834" z="0.0" />
  </route>
  <route id="28" town="town01" weather="Clear" daylight="Noon" length="201.7">
    <waypoint x="1.750" y="28.020" z="0.0" />
    <waypoint x="124.226" y="1.750" z="0.0" />
    <waypoint x="184.130" y="1.750" z="0.0" />
  </route>
  <route id="29" town="town01" weather="Clear" daylight="Noon" length="244.9">
    <waypoint x="1.750" y="173.203" z="0.0" />
    <waypoint x="1.750" y="86.245" z="0.0" />
    <waypoint x="82.154" y="1.750" z="0.0" />
  </route>
  <route id="30" town="town01" weather="Clear" daylight="Noon" length="343.5">
    <waypoint x="525.477" y="98.385" z="0.0" />
    <waypoint x="444.480" y="86.918" z="0.0" />
    <waypoint x="454.374" y="1.750" z="0.0" />
    <waypoint x="548.250" y="75.651" z="0.0" />
  </route>
  <route id="31" town="town01" weather="Clear" daylight="Noon" length="358.9">
    <waypoint x="133.751" y="1.750" z="0.0" />
    <waypoint x="218.781" y="13.753" z="0.0" />
    <waypoint x="221.014" y="111.665" z="0.0" />
    <waypoint x="202.307" y="196.523" z="0.0" />
    <waypoint x="128.336" y="197.937" z="0.0" />
  </route>
  <route id="32" town="town01" weather="Clear" daylight="Noon" length="448.9">
    <waypoint x="-1.750" y="368.165" z="0.0" />
    <waypoint x="112.061" y="386.248" z="0.0" />
    <waypoint x="126.315" y="301.260" z="0.0" />
    <waypoint x="218.372" y="317.342" z="0.0" />
    <waypoint x="234.104" y="401.750" z="0.0" />
    <waypoint x="244.103" y="401.750" z="0.0" />
  </route>
  <route id="33" town="town01" weather="Clear" daylight="Noon" length="324.3">
    <waypoint x="112.753" y="355.646" z="0.0" />
    <waypoint x="113.534" y="284.810" z="0.0" />
    <waypoint x="123.136" y="201.537" z="0.0" />
    <waypoint x="219.196" y="184.361" z="0.0" />
    <waypoint x="223.281" y="128.628" z="0.0" />
  </route>
  <route id="34" town="town01" weather="Clear" daylight="Noon" length="267.8">
    <waypoint x="113.279" y="277.629" z="0.0" />
    <waypoint x="94.898" y="198.303" z="0.0" />
    <waypoint x="-1.750" y="213.803" z="0.0" />
    <waypoint x="-1.750" y="284.762" z="0.0" />
  </route>
  <route id="35" town="town01" weather="Clear" daylight="Noon" length="598.2">
    <waypoint x="330.446" y="169.022" z="0.0" />
    <waypoint x="346.792" y="203.266" z="0.0" />
    <waypoint x="441.432" y="217.034" z="0.0" />
    <waypoint x="425.986" y="296.317" z="0.0" />
    <waypoint x="315.146" y="298.398" z="0.0" />
    <waypoint x="206.329" y="300.918" z="0.0" />
    <waypoint x="98.532" y="297.333" z="0.0" />
    <waypoint x="64.576" y="297.649" z="0.0" />
  </route>
  <route id="36" town="town01" weather="Clear" daylight="Noon" length="342.8">
    <waypoint x="-1.750" y="183.757" z="0.0" />
    <waypoint x="13.503" y="201.758" z="0.0" />
    <waypoint x="122.461" y="201.549" z="0.0" />
    <waypoint x="215.187" y="212.125" z="0.0" />
    <waypoint x="235.691" y="304.464" z="0.0" />
  </route>
  <route id="37" town="town01" weather="Clear" daylight="Noon" length="203.3">
    <waypoint x="221.408" y="81.620" z="0.0" />
    <waypoint x="221.026" y="111.502" z="0.0" />
    <waypoint x="215.181" y="211.953" z="0.0" />
    <waypoint x="217.739" y="284.662" z="0.0" />
  </route>
  <route id="38" town="town01" weather="Clear" daylight="Noon" length="569.7">
    <waypoint x="240.547" y="304.308" z="0.0" />
    <waypoint x="327.546" y="313.368" z="0.0" />
    <waypoint x="316.375" y="398.250" z="0.0" />
    <waypoint x="206.433" y="398.250" z="0.0" />
    <waypoint x="96.492" y="398.250" z="0.0" />
    <waypoint x="1.750" y="324.103" z="0.0" />
  </route>
  <route id="39" town="town01" weather="Clear" daylight="Noon" length="309.5">
    <waypoint x="247.617" y="398.250" z="0.0" />
    <waypoint x="205.684" y="398.250" z="0.0" />
    <waypoint x="95.861" y="398.250" z="0.0" />
    <waypoint x="1.750" y="327.639" z="0.0" />
  </route>
  <route id="40" town="town01" weather="Clear" daylight="Noon" length="517.2">
    <waypoint x="331.078" y="317.281" z="0.0" />
    <waypoint x="314.917" y="298.406" z="0.0" />
    <waypoint x="221.392" y="288.954" z="0.0" />
    <waypoint x="229.939" y="200.142" z="0.0" />
    <waypoint x="346.724" y="203.265" z="0.0" />
    <waypoint x="457.552" y="204.119" z="0.0" />
    <waypoint x="518.442" y="202.559" z="0.0" />
  </route>
  <route id="41" town="town01" weather="Clear" daylight="Noon" length="570.2">
    <waypoint x="551.750" y="325.458" z="0.0" />
    <waypoint x="535.867" y="297.971" z="0.0" />
    <waypoint x="438.195" y="311.624" z="0.0" />
    <waypoint x="454.249" y="401.750" z="0.0" />
    <waypoint x="551.750" y="286.044" z="0.0" />
    <waypoint x="551.750" y="186.174" z="0.0" />
    <waypoint x="551.750" y="167.199" z="0.0" />
  </route>
  <route id="42" town="town01" weather="Clear" daylight="Noon" length="269.2">
    <waypoint x="112.932" y="35.962" z="0.0" />
    <waypoint x="95.559" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="113.817" z="0.0" />
    <waypoint x="-1.750" y="129.770" z="0.0" />
  </route>
  <route id="43" town="town01" weather="Clear" daylight="Noon" length="522.1">
    <waypoint x="113.365" y="280.037" z="0.0" />
    <waypoint x="122.967" y="201.540" z="0.0" />
    <waypoint x="215.201" y="212.506" z="0.0" />
    <waypoint x="218.372" y="317.284" z="0.0" />
    <waypoint x="205.609" y="398.250" z="0.0" />
    <waypoint x="112.058" y="386.378" z="0.0" />
    <waypoint x="112.916" y="348.449" z="0.0" />
  </route>
  <route id="44" town="town01" weather="Clear" daylight="Noon" length="487.6">
    <waypoint x="177.107" y="-1.750" z="0.0" />
    <waypoint x="96.168" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="113.653" z="0.0" />
    <waypoint x="-1.750" y="213.577" z="0.0" />
    <waypoint x="-1.750" y="315.500" z="0.0" />
  </route>
  <route id="45" town="town01" weather="Clear" daylight="Noon" length="597.2">
    <waypoint x="154.309" y="401.750" z="0.0" />
    <waypoint x="221.771" y="386.042" z="0.0" />
    <waypoint x="234.265" y="304.510" z="0.0" />
    <waypoint x="343.072" y="301.213" z="0.0" />
    <waypoint x="453.914" y="299.858" z="0.0" />
    <waypoint x="551.750" y="286.367" z="0.0" />
    <waypoint x="551.750" y="184.500" z="0.0" />
  </route>
  <route id="46" town="town01" weather="Clear" daylight="Noon" length="437.5">
    <waypoint x="-1.750" y="32.633" z="0.0" />
    <waypoint x="14.147" y="102.119" z="0.0" />
    <waypoint x="110.966" y="116.945" z="0.0" />
    <waypoint x="95.098" y="198.303" z="0.0" />
    <waypoint x="-1.750" y="213.550" z="0.0" />
    <waypoint x="-1.750" y="268.490" z="0.0" />
  </route>
  <route id="47" town="town01" weather="Clear" daylight="Noon" length="468.7">
    <waypoint x="224.201" y="116.064" z="0.0" />
    <waypoint x="225.007" y="84.109" z="0.0" />
    <waypoint x="234.272" y="1.750" z="0.0" />
    <waypoint x="344.208" y="1.750" z="0.0" />
    <waypoint x="438.696" y="14.217" z="0.0" />
    <waypoint x="429.131" y="98.736" z="0.0" />
    <waypoint x="389.155" y="98.442" z="0.0" />
  </route>
  <route id="48" town="town01" weather="Clear" daylight="Noon" length="472.0">
    <waypoint x="69.980" y="398.250" z="0.0" />
    <waypoint x="1.750" y="285.862" z="0.0" />
    <waypoint x="1.750" y="186.067" z="0.0" />
    <waypoint x="1.750" y="86.272" z="0.0" />
    <waypoint x="23.000" y="1.750" z="0.0" />
  </route>
  <route id="49" town="town01" weather="Clear" daylight="Noon" length="368.7">
    <waypoint x="354.393" y="-1.750" z="0.0" />
    <waypoint x="328.459" y="14.423" z="0.0" />
    <waypoint x="317.417" y="97.761" z="0.0" />
    <waypoint x="224.988" y="83.609" z="0.0" />
    <waypoint x="206.216" y="-1.750" z="0.0" />
    <waypoint x="163.251" y="-1.750" z="0.0" />
  </route>
</routes>
