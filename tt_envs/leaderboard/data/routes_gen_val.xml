<?xml version='1.0' encoding='utf-8'?>
<routes suite="gen_val" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="0" town="gen:1000" weather="Clear" daylight="Noon" length="836.6">
    <waypoint x="183.393" y="192.433" z="0.0" />
    <waypoint x="223.128" y="166.311" z="0.0" />
    <waypoint x="229.126" y="166.311" z="0.0" />
    <waypoint x="245.641" y="162.811" z="0.0" />
    <waypoint x="327.540" y="143.985" z="0.0" />
    <waypoint x="153.919" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="178.930" z="0.0" />
    <waypoint x="-1.750" y="207.919" z="0.0" />
  </route>
  <route id="1" town="gen:1000" weather="Clear" daylight="Noon" length="870.0">
    <waypoint x="262.633" y="336.277" z="0.0" />
    <waypoint x="308.440" y="159.311" z="0.0" />
    <waypoint x="199.142" y="144.793" z="0.0" />
    <waypoint x="169.975" y="109.421" z="0.0" />
    <waypoint x="181.941" y="1.750" z="0.0" />
    <waypoint x="324.040" y="178.291" z="0.0" />
    <waypoint x="324.040" y="209.258" z="0.0" />
  </route>
  <route id="2" town="gen:1000" weather="Clear" daylight="Noon" length="444.0">
    <waypoint x="88.446" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="178.939" z="0.0" />
    <waypoint x="30.980" y="336.277" z="0.0" />
  </route>
  <route id="3" town="gen:1000" weather="Clear" daylight="Noon" length="443.1">
    <waypoint x="265.715" y="155.811" z="0.0" />
    <waypoint x="199.037" y="144.538" z="0.0" />
    <waypoint x="169.975" y="109.193" z="0.0" />
    <waypoint x="153.907" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="50.662" z="0.0" />
  </route>
  <route id="4" town="gen:1000" weather="Clear" daylight="Noon" length="913.0">
    <waypoint x="166.475" y="216.152" z="0.0" />
    <waypoint x="154.471" y="332.777" z="0.0" />
    <waypoint x="1.750" y="143.877" z="0.0" />
    <waypoint x="166.475" y="14.308" z="0.0" />
    <waypoint x="155.086" y="128.847" z="0.0" />
    <waypoint x="137.389" y="144.597" z="0.0" />
  </route>
  <route id="5" town="gen:1001" weather="Clear" daylight="Noon" length="898.7">
    <waypoint x="225.923" y="505.753" z="0.0" />
    <waypoint x="284.906" y="505.753" z="0.0" />
    <waypoint x="377.880" y="505.753" z="0.0" />
    <waypoint x="439.544" y="488.024" z="0.0" />
    <waypoint x="427.176" y="342.553" z="0.0" />
    <waypoint x="363.513" y="358.360" z="0.0" />
    <waypoint x="366.803" y="451.087" z="0.0" />
    <waypoint x="362.032" y="466.262" z="0.0" />
    <waypoint x="343.061" y="498.753" z="0.0" />
    <waypoint x="337.062" y="498.753" z="0.0" />
    <waypoint x="321.546" y="502.253" z="0.0" />
    <waypoint x="249.566" y="502.253" z="0.0" />
    <waypoint x="54.620" y="502.253" z="0.0" />
  </route>
  <route id="6" town="gen:1001" weather="Clear" daylight="Noon" length="871.5">
    <waypoint x="540.068" y="85.183" z="0.0" />
    <waypoint x="540.068" y="187.122" z="0.0" />
    <waypoint x="540.068" y="357.021" z="0.0" />
    <waypoint x="427.476" y="502.253" z="0.0" />
    <waypoint x="343.526" y="502.253" z="0.0" />
    <waypoint x="249.582" y="502.253" z="0.0" />
    <waypoint x="78.685" y="502.253" z="0.0" />
  </route>
  <route id="7" town="gen:1001" weather="Clear" daylight="Noon" length="804.7">
    <waypoint x="389.284" y="8.750" z="0.0" />
    <waypoint x="419.316" y="1.750" z="0.0" />
    <waypoint x="464.302" y="1.750" z="0.0" />
    <waypoint x="540.068" y="186.878" z="0.0" />
    <waypoint x="540.068" y="356.824" z="0.0" />
    <waypoint x="446.544" y="488.262" z="0.0" />
    <waypoint x="446.690" y="425.282" z="0.0" />
  </route>
  <route id="8" town="gen:1001" weather="Clear" daylight="Noon" length="567.2">
    <waypoint x="329.686" y="505.753" z="0.0" />
    <waypoint x="378.623" y="505.753" z="0.0" />
    <waypoint x="439.543" y="488.356" z="0.0" />
    <waypoint x="439.890" y="326.566" z="0.0" />
    <waypoint x="439.893" y="320.574" z="0.0" />
    <waypoint x="446.910" y="289.576" z="0.0" />
    <waypoint x="459.577" y="173.058" z="0.0" />
    <waypoint x="540.068" y="187.307" z="0.0" />
    <waypoint x="540.068" y="216.269" z="0.0" />
  </route>
  <route id="9" town="gen:1001" weather="Clear" daylight="Noon" length="728.4">
    <waypoint x="362.311" y="137.886" z="0.0" />
    <waypoint x="376.685" y="173.269" z="0.0" />
    <waypoint x="439.928" y="157.180" z="0.0" />
    <waypoint x="421.786" y="-1.750" z="0.0" />
    <waypoint x="339.845" y="-1.750" z="0.0" />
    <waypoint x="159.041" y="0.232" z="0.0" />
    <waypoint x="0.250" y="23.065" z="0.0" />
  </route>
  <route id="10" town="gen:1002" weather="Clear" daylight="Noon" length="843.1">
    <waypoint x="98.636" y="7.304" z="0.0" />
    <waypoint x="125.362" y="-12.089" z="0.0" />
    <waypoint x="-13.833" y="-125.111" z="0.0" />
    <waypoint x="-125.362" y="22.570" z="0.0" />
    <waypoint x="5.716" y="105.475" z="0.0" />
    <waypoint x="7.712" y="33.579" z="0.0" />
  </route>
  <route id="11" town="gen:1002" weather="Clear" daylight="Noon" length="850.0">
    <waypoint x="320.292" y="161.668" z="0.0" />
    <waypoint x="-320.292" y="127.094" z="0.0" />
  </route>
  <route id="12" town="gen:1002" weather="Clear" daylight="Noon" length="428.5">
    <waypoint x="251.131" y="-284.126" z="0.0" />
    <waypoint x="-17.543" y="-284.126" z="0.0" />
    <waypoint x="-177.350" y="-284.126" z="0.0" />
  </route>
  <route id="13" town="gen:1002" weather="Clear" daylight="Noon" length="881.8">
    <waypoint x="-23.781" y="-118.111" z="0.0" />
    <waypoint x="5.219" y="-140.826" z="0.0" />
    <waypoint x="-17.718" y="-284.126" z="0.0" />
    <waypoint x="-330.792" y="25.771" z="0.0" />
    <waypoint x="-330.792" y="113.757" z="0.0" />
  </route>
  <route id="14" town="gen:1002" weather="Clear" daylight="Noon" length="428.3">
    <waypoint x="2.555" y="93.237" z="0.0" />
    <waypoint x="-14.336" y="118.111" z="0.0" />
    <waypoint x="-118.362" y="95.855" z="0.0" />
    <waypoint x="-121.862" y="80.360" z="0.0" />
    <waypoint x="-141.329" y="3.210" z="0.0" />
    <waypoint x="-306.065" y="3.210" z="0.0" />
  </route>
  <route id="15" town="gen:1003" weather="Clear" daylight="Noon" length="1043.8">
    <waypoint x="8.176" y="66.516" z="0.0" />
    <waypoint x="234.245" y="178.080" z="0.0" />
    <waypoint x="343.852" y="184.587" z="0.0" />
    <waypoint x="359.530" y="187.287" z="0.0" />
    <waypoint x="376.855" y="203.273" z="0.0" />
    <waypoint x="359.292" y="357.062" z="0.0" />
    <waypoint x="216.382" y="370.799" z="0.0" />
    <waypoint x="229.858" y="565.801" z="0.0" />
    <waypoint x="253.846" y="565.156" z="0.0" />
  </route>
  <route id="16" town="gen:1003" weather="Clear" daylight="Noon" length="687.8">
    <waypoint x="236.436" y="356.708" z="0.0" />
    <waypoint x="219.126" y="343.237" z="0.0" />
    <waypoint x="233.912" y="181.567" z="0.0" />
    <waypoint x="376.845" y="203.230" z="0.0" />
    <waypoint x="359.347" y="357.059" z="0.0" />
    <waypoint x="203.575" y="357.421" z="0.0" />
    <waypoint x="189.714" y="359.369" z="0.0" />
  </route>
  <route id="17" town="gen:1003" weather="Clear" daylight="Noon" length="1005.3">
    <waypoint x="302.915" y="184.513" z="0.0" />
    <waypoint x="379.226" y="160.322" z="0.0" />
    <waypoint x="195.308" y="177.459" z="0.0" />
  </route>
  <route id="18" town="gen:1003" weather="Clear" daylight="Noon" length="1076.6">
    <waypoint x="30.403" y="359.867" z="0.0" />
    <waypoint x="229.156" y="565.819" z="0.0" />
    <waypoint x="359.601" y="357.042" z="0.0" />
    <waypoint x="219.134" y="343.576" z="0.0" />
    <waypoint x="217.957" y="246.620" z="0.0" />
  </route>
  <route id="19" town="gen:1003" weather="Clear" daylight="Noon" length="411.1">
    <waypoint x="387.559" y="390.506" z="0.0" />
    <waypoint x="217.883" y="550.235" z="0.0" />
    <waypoint x="220.804" y="479.458" z="0.0" />
  </route>
  <route id="20" town="gen:1004" weather="Clear" daylight="Noon" length="1169.2">
    <waypoint x="342.010" y="-1.750" z="0.0" />
    <waypoint x="269.164" y="20.980" z="0.0" />
    <waypoint x="265.939" y="212.534" z="0.0" />
    <waypoint x="266.010" y="218.530" z="0.0" />
    <waypoint x="259.379" y="249.635" z="0.0" />
    <waypoint x="248.765" y="383.835" z="0.0" />
    <waypoint x="154.614" y="364.984" z="0.0" />
    <waypoint x="160.081" y="169.178" z="0.0" />
    <waypoint x="166.203" y="1.750" z="0.0" />
    <waypoint x="291.129" y="1.750" z="0.0" />
    <waypoint x="380.474" y="24.317" z="0.0" />
  </route>
  <route id="21" town="gen:1004" weather="Clear" daylight="Noon" length="832.3">
    <waypoint x="277.210" y="277.406" z="0.0" />
    <waypoint x="269.854" y="247.473" z="0.0" />
    <waypoint x="246.165" y="189.302" z="0.0" />
    <waypoint x="129.261" y="188.379" z="0.0" />
    <waypoint x="1.750" y="176.305" z="0.0" />
    <waypoint x="165.888" y="1.750" z="0.0" />
    <waypoint x="262.188" y="21.613" z="0.0" />
    <waypoint x="263.916" y="52.541" z="0.0" />
  </route>
  <route id="22" town="gen:1004" weather="Clear" daylight="Noon" length="418.2">
    <waypoint x="-1.750" y="76.116" z="0.0" />
    <waypoint x="14.437" y="191.943" z="0.0" />
    <waypoint x="171.137" y="192.069" z="0.0" />
    <waypoint x="258.938" y="212.494" z="0.0" />
    <waypoint x="259.317" y="244.431" z="0.0" />
  </route>
  <route id="23" town="gen:1004" weather="Clear" daylight="Noon" length="902.9">
    <waypoint x="143.719" y="38.788" z="0.0" />
    <waypoint x="144.692" y="210.499" z="0.0" />
    <waypoint x="166.366" y="387.335" z="0.0" />
    <waypoint x="290.361" y="387.335" z="0.0" />
    <waypoint x="368.694" y="188.576" z="0.0" />
    <waypoint x="265.953" y="213.779" z="0.0" />
  </route>
  <route id="24" town="gen:1004" weather="Clear" daylight="Noon" length="951.6">
    <waypoint x="146.284" y="163.834" z="0.0" />
    <waypoint x="171.569" y="192.073" z="0.0" />
    <waypoint x="288.522" y="192.815" z="0.0" />
    <waypoint x="383.974" y="176.241" z="0.0" />
    <waypoint x="248.603" y="-1.750" z="0.0" />
    <waypoint x="124.738" y="-4.266" z="0.0" />
    <waypoint x="-1.750" y="135.219" z="0.0" />
  </route>
  <route id="25" town="gen:1005" weather="Clear" daylight="Noon" length="1056.7">
    <waypoint x="78.259" y="389.160" z="0.0" />
    <waypoint x="158.746" y="373.838" z="0.0" />
    <waypoint x="171.354" y="219.861" z="0.0" />
    <waypoint x="275.387" y="232.677" z="0.0" />
    <waypoint x="290.361" y="389.160" z="0.0" />
    <waypoint x="385.115" y="373.703" z="0.0" />
    <waypoint x="385.091" y="367.704" z="0.0" />
    <waypoint x="388.524" y="351.172" z="0.0" />
    <waypoint x="399.824" y="219.937" z="0.0" />
    <waypoint x="478.804" y="233.967" z="0.0" />
    <waypoint x="457.554" y="385.660" z="0.0" />
  </route>
  <route id="26" town="gen:1005" weather="Clear" daylight="Noon" length="671.4">
    <waypoint x="363.885" y="385.660" z="0.0" />
    <waypoint x="262.973" y="385.660" z="0.0" />
    <waypoint x="158.746" y="373.912" z="0.0" />
    <waypoint x="171.168" y="219.859" z="0.0" />
    <waypoint x="275.300" y="233.409" z="0.0" />
    <waypoint x="290.984" y="389.160" z="0.0" />
    <waypoint x="305.970" y="389.160" z="0.0" />
  </route>
  <route id="27" town="gen:1005" weather="Clear" daylight="Noon" length="785.9">
    <waypoint x="384.999" y="86.720" z="0.0" />
    <waypoint x="373.371" y="-1.750" z="0.0" />
    <waypoint x="262.381" y="-1.750" z="0.0" />
    <waypoint x="144.392" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="139.559" z="0.0" />
    <waypoint x="-1.750" y="233.551" z="0.0" />
    <waypoint x="-1.750" y="321.543" z="0.0" />
  </route>
  <route id="28" town="gen:1005" weather="Clear" daylight="Noon" length="906.7">
    <waypoint x="130.274" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="139.646" z="0.0" />
    <waypoint x="13.820" y="219.877" z="0.0" />
    <waypoint x="170.787" y="219.855" z="0.0" />
    <waypoint x="275.336" y="233.105" z="0.0" />
    <waypoint x="290.788" y="389.160" z="0.0" />
    <waypoint x="385.113" y="373.278" z="0.0" />
    <waypoint x="385.085" y="366.279" z="0.0" />
  </route>
  <route id="29" town="gen:1005" weather="Clear" daylight="Noon" length="482.1">
    <waypoint x="182.987" y="124.729" z="0.0" />
    <waypoint x="158.550" y="112.191" z="0.0" />
    <waypoint x="173.145" y="1.750" z="0.0" />
    <waypoint x="276.458" y="14.279" z="0.0" />
    <waypoint x="276.209" y="140.047" z="0.0" />
    <waypoint x="290.538" y="220.777" z="0.0" />
  </route>
  <route id="30" town="gen:1006" weather="Clear" daylight="Noon" length="1183.1">
    <waypoint x="356.283" y="159.531" z="0.0" />
    <waypoint x="341.316" y="117.354" z="0.0" />
    <waypoint x="226.431" y="119.718" z="0.0" />
    <waypoint x="220.437" y="119.553" z="0.0" />
    <waypoint x="204.030" y="115.599" z="0.0" />
    <waypoint x="85.786" y="96.384" z="0.0" />
    <waypoint x="85.714" y="90.389" z="0.0" />
    <waypoint x="82.018" y="73.922" z="0.0" />
    <waypoint x="55.127" y="-1.750" z="0.0" />
    <waypoint x="17.509" y="120.071" z="0.0" />
    <waypoint x="98.446" y="119.690" z="0.0" />
    <waypoint x="261.285" y="123.190" z="0.0" />
    <waypoint x="267.278" y="123.015" z="0.0" />
    <waypoint x="283.883" y="126.032" z="0.0" />
    <waypoint x="355.003" y="136.294" z="0.0" />
    <waypoint x="257.319" y="260.279" z="0.0" />
  </route>
  <route id="31" town="gen:1006" weather="Clear" daylight="Noon" length="1031.0">
    <waypoint x="197.708" y="115.425" z="0.0" />
    <waypoint x="55.881" y="112.451" z="0.0" />
    <waypoint x="1.750" y="101.178" z="0.0" />
    <waypoint x="67.389" y="21.112" z="0.0" />
    <waypoint x="68.335" y="137.997" z="0.0" />
    <waypoint x="68.277" y="143.991" z="0.0" />
    <waypoint x="71.618" y="160.530" z="0.0" />
    <waypoint x="97.276" y="263.779" z="0.0" />
    <waypoint x="242.247" y="248.249" z="0.0" />
    <waypoint x="260.995" y="126.700" z="0.0" />
    <waypoint x="354.902" y="137.349" z="0.0" />
  </route>
  <route id="32" town="gen:1006" weather="Clear" daylight="Noon" length="488.2">
    <waypoint x="353.214" y="68.362" z="0.0" />
    <waypoint x="356.714" y="83.859" z="0.0" />
    <waypoint x="355.057" y="135.731" z="0.0" />
    <waypoint x="227.120" y="260.279" z="0.0" />
    <waypoint x="53.388" y="260.279" z="0.0" />
  </route>
  <route id="33" town="gen:1006" weather="Clear" daylight="Noon" length="427.4">
    <waypoint x="41.397" y="260.279" z="0.0" />
    <waypoint x="17.568" y="123.571" z="0.0" />
    <waypoint x="68.334" y="138.085" z="0.0" />
    <waypoint x="68.276" y="144.076" z="0.0" />
    <waypoint x="71.617" y="160.607" z="0.0" />
    <waypoint x="97.297" y="263.779" z="0.0" />
    <waypoint x="138.240" y="263.779" z="0.0" />
  </route>
  <route id="34" town="gen:1006" weather="Clear" daylight="Noon" length="515.1">
    <waypoint x="169.112" y="125.140" z="0.0" />
    <waypoint x="184.695" y="122.069" z="0.0" />
    <waypoint x="245.244" y="104.591" z="0.0" />
    <waypoint x="224.247" y="-1.750" z="0.0" />
    <waypoint x="54.551" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="88.179" z="0.0" />
  </route>
  <route id="35" town="gen:1007" weather="Clear" daylight="Noon" length="1135.5">
    <waypoint x="359.334" y="340.224" z="0.0" />
    <waypoint x="402.708" y="336.724" z="0.0" />
    <waypoint x="504.523" y="348.629" z="0.0" />
    <waypoint x="386.680" y="453.372" z="0.0" />
    <waypoint x="386.680" y="317.422" z="0.0" />
    <waypoint x="402.635" y="154.171" z="0.0" />
    <waypoint x="504.523" y="166.511" z="0.0" />
    <waypoint x="492.539" y="333.224" z="0.0" />
    <waypoint x="367.585" y="333.224" z="0.0" />
    <waypoint x="343.594" y="333.224" z="0.0" />
  </route>
  <route id="36" town="gen:1007" weather="Clear" daylight="Noon" length="1077.3">
    <waypoint x="508.023" y="44.064" z="0.0" />
    <waypoint x="383.180" y="14.230" z="0.0" />
    <waypoint x="402.414" y="150.671" z="0.0" />
    <waypoint x="408.411" y="150.671" z="0.0" />
    <waypoint x="424.923" y="154.171" z="0.0" />
    <waypoint x="504.523" y="166.789" z="0.0" />
    <waypoint x="492.298" y="333.224" z="0.0" />
    <waypoint x="386.680" y="317.648" z="0.0" />
    <waypoint x="386.680" y="131.754" z="0.0" />
    <waypoint x="371.007" y="-1.750" z="0.0" />
    <waypoint x="347.021" y="-1.750" z="0.0" />
  </route>
  <route id="37" town="gen:1007" weather="Clear" daylight="Noon" length="1137.2">
    <waypoint x="245.723" y="387.605" z="0.0" />
    <waypoint x="386.680" y="453.577" z="0.0" />
    <waypoint x="402.000" y="336.724" z="0.0" />
    <waypoint x="508.023" y="320.568" z="0.0" />
    <waypoint x="508.023" y="131.698" z="0.0" />
    <waypoint x="371.176" y="-1.750" z="0.0" />
    <waypoint x="233.270" y="-1.750" z="0.0" />
    <waypoint x="153.325" y="-1.750" z="0.0" />
  </route>
  <route id="38" town="gen:1007" weather="Clear" daylight="Noon" length="674.8">
    <waypoint x="-1.750" y="352.030" z="0.0" />
    <waypoint x="106.882" y="333.224" z="0.0" />
    <waypoint x="1.750" y="320.620" z="0.0" />
    <waypoint x="17.532" y="154.171" z="0.0" />
    <waypoint x="23.531" y="154.171" z="0.0" />
  </route>
  <route id="39" town="gen:1007" weather="Clear" daylight="Noon" length="446.2">
    <waypoint x="1.750" y="313.300" z="0.0" />
    <waypoint x="1.750" y="131.634" z="0.0" />
    <waypoint x="143.355" y="1.750" z="0.0" />
  </route>
  <route id="40" town="gen:1008" weather="Clear" daylight="Noon" length="1018.5">
    <waypoint x="380.359" y="94.789" z="0.0" />
    <waypoint x="363.979" y="230.606" z="0.0" />
    <waypoint x="215.380" y="247.603" z="0.0" />
    <waypoint x="237.356" y="456.057" z="0.0" />
    <waypoint x="625.744" y="461.491" z="0.0" />
    <waypoint x="730.049" y="469.913" z="0.0" />
  </route>
  <route id="41" town="gen:1008" weather="Clear" daylight="Noon" length="911.5">
    <waypoint x="612.010" y="320.133" z="0.0" />
    <waypoint x="616.372" y="218.283" z="0.0" />
    <waypoint x="616.360" y="37.491" z="0.0" />
    <waypoint x="611.825" y="21.232" z="0.0" />
    <waypoint x="590.730" y="-0.436" z="0.0" />
    <waypoint x="381.848" y="17.948" z="0.0" />
    <waypoint x="381.330" y="195.779" z="0.0" />
    <waypoint x="376.979" y="211.076" z="0.0" />
    <waypoint x="363.572" y="230.599" z="0.0" />
    <waypoint x="231.664" y="231.720" z="0.0" />
  </route>
  <route id="42" town="gen:1008" weather="Clear" daylight="Noon" length="548.1">
    <waypoint x="32.386" y="453.708" z="0.0" />
    <waypoint x="2.299" y="213.638" z="0.0" />
    <waypoint x="74.727" y="10.662" z="0.0" />
  </route>
  <route id="43" town="gen:1008" weather="Clear" daylight="Noon" length="940.9">
    <waypoint x="619.029" y="142.957" z="0.0" />
    <waypoint x="616.330" y="37.025" z="0.0" />
    <waypoint x="611.858" y="21.756" z="0.0" />
    <waypoint x="591.236" y="-0.474" z="0.0" />
    <waypoint x="381.832" y="17.545" z="0.0" />
    <waypoint x="381.348" y="195.459" z="0.0" />
    <waypoint x="376.942" y="211.762" z="0.0" />
    <waypoint x="363.872" y="230.604" z="0.0" />
    <waypoint x="215.379" y="247.773" z="0.0" />
    <waypoint x="219.909" y="427.667" z="0.0" />
  </route>
  <route id="44" town="gen:1008" weather="Clear" daylight="Noon" length="419.9">
    <waypoint x="634.940" y="232.796" z="0.0" />
    <waypoint x="607.636" y="252.764" z="0.0" />
    <waypoint x="605.674" y="420.653" z="0.0" />
    <waypoint x="602.774" y="437.287" z="0.0" />
    <waypoint x="591.172" y="454.081" z="0.0" />
    <waypoint x="420.290" y="453.124" z="0.0" />
  </route>
  <route id="45" town="gen:1009" weather="Clear" daylight="Noon" length="506.8">
    <waypoint x="-314.490" y="143.147" z="0.0" />
    <waypoint x="-314.490" y="-32.774" z="0.0" />
    <waypoint x="-254.490" y="-327.221" z="0.0" />
  </route>
  <route id="46" town="gen:1009" weather="Clear" daylight="Noon" length="865.2">
    <waypoint x="116.552" y="-327.221" z="0.0" />
    <waypoint x="254.490" y="327.221" z="0.0" />
  </route>
  <route id="47" town="gen:1009" weather="Clear" daylight="Noon" length="539.3">
    <waypoint x="-55.525" y="-10.916" z="0.0" />
    <waypoint x="1.739" y="-27.334" z="0.0" />
    <waypoint x="-14.762" y="-111.033" z="0.0" />
    <waypoint x="-122.834" y="2.118" z="0.0" />
    <waypoint x="-58.469" y="111.033" z="0.0" />
  </route>
  <route id="48" town="gen:1009" weather="Clear" daylight="Noon" length="764.0">
    <waypoint x="94.036" y="327.221" z="0.0" />
    <waypoint x="64.031" y="320.221" z="0.0" />
    <waypoint x="0.596" y="308.298" z="0.0" />
    <waypoint x="0.746" y="95.561" z="0.0" />
    <waypoint x="-13.639" y="-14.939" z="0.0" />
    <waypoint x="-135.481" y="-13.599" z="0.0" />
    <waypoint x="-317.990" y="8.911" z="0.0" />
    <waypoint x="-317.990" y="18.899" z="0.0" />
  </route>
  <route id="49" town="gen:1009" weather="Clear" daylight="Noon" length="1041.0">
    <waypoint x="-37.703" y="-107.533" z="0.0" />
    <waypoint x="-2.714" y="-95.696" z="0.0" />
    <waypoint x="14.355" y="-11.434" z="0.0" />
    <waypoint x="119.334" y="2.494" z="0.0" />
    <waypoint x="-2.904" y="123.276" z="0.0" />
    <waypoint x="19.707" y="330.721" z="0.0" />
    <waypoint x="317.990" y="267.221" z="0.0" />
  </route>
  <route id="50" town="gen:1010" weather="Clear" daylight="Noon" length="430.4">
    <waypoint x="570.488" y="161.417" z="0.0" />
    <waypoint x="519.554" y="161.347" z="0.0" />
    <waypoint x="346.534" y="148.949" z="0.0" />
    <waypoint x="190.778" y="149.420" z="0.0" />
    <waypoint x="174.147" y="152.234" z="0.0" />
    <waypoint x="155.230" y="172.294" z="0.0" />
  </route>
  <route id="51" town="gen:1010" weather="Clear" daylight="Noon" length="557.4">
    <waypoint x="427.622" y="7.974" z="0.0" />
    <waypoint x="510.508" y="6.820" z="0.0" />
    <waypoint x="563.529" y="-1.507" z="0.0" />
    <waypoint x="751.357" y="182.412" z="0.0" />
    <waypoint x="749.882" y="238.330" z="0.0" />
  </route>
  <route id="52" town="gen:1010" weather="Clear" daylight="Noon" length="974.2">
    <waypoint x="471.936" y="8.018" z="0.0" />
    <waypoint x="509.887" y="6.842" z="0.0" />
    <waypoint x="562.933" y="-1.415" z="0.0" />
    <waypoint x="732.154" y="157.718" z="0.0" />
    <waypoint x="519.404" y="161.350" z="0.0" />
    <waypoint x="363.789" y="135.463" z="0.0" />
    <waypoint x="342.173" y="-7.749" z="0.0" />
  </route>
  <route id="53" town="gen:1010" weather="Clear" daylight="Noon" length="879.3">
    <waypoint x="421.013" y="368.218" z="0.0" />
    <waypoint x="557.112" y="381.193" z="0.0" />
    <waypoint x="754.844" y="354.432" z="0.0" />
    <waypoint x="751.462" y="140.837" z="0.0" />
    <waypoint x="575.981" y="-6.951" z="0.0" />
  </route>
  <route id="54" town="gen:1010" weather="Clear" daylight="Noon" length="822.5">
    <waypoint x="539.190" y="195.542" z="0.0" />
    <waypoint x="536.497" y="340.411" z="0.0" />
    <waypoint x="515.906" y="371.317" z="0.0" />
    <waypoint x="335.687" y="363.016" z="0.0" />
    <waypoint x="140.065" y="372.281" z="0.0" />
    <waypoint x="2.474" y="357.934" z="0.0" />
    <waypoint x="4.455" y="245.027" z="0.0" />
  </route>
  <route id="55" town="gen:1011" weather="Clear" daylight="Noon" length="1175.8">
    <waypoint x="158.484" y="526.220" z="0.0" />
    <waypoint x="141.201" y="510.919" z="0.0" />
    <waypoint x="141.014" y="337.941" z="0.0" />
    <waypoint x="138.961" y="200.974" z="0.0" />
    <waypoint x="139.003" y="194.975" z="0.0" />
    <waypoint x="132.221" y="163.888" z="0.0" />
    <waypoint x="120.174" y="120.876" z="0.0" />
    <waypoint x="1.750" y="106.294" z="0.0" />
    <waypoint x="153.152" y="1.750" z="0.0" />
    <waypoint x="248.826" y="14.127" z="0.0" />
    <waypoint x="234.945" y="121.774" z="0.0" />
    <waypoint x="139.741" y="105.175" z="0.0" />
    <waypoint x="140.375" y="59.184" z="0.0" />
  </route>
  <route id="56" town="gen:1011" weather="Clear" daylight="Noon" length="428.6">
    <waypoint x="218.797" y="529.720" z="0.0" />
    <waypoint x="266.753" y="529.720" z="0.0" />
    <waypoint x="397.159" y="510.335" z="0.0" />
    <waypoint x="385.952" y="351.965" z="0.0" />
    <waypoint x="316.020" y="352.811" z="0.0" />
  </route>
  <route id="57" town="gen:1011" weather="Clear" daylight="Noon" length="709.5">
    <waypoint x="397.307" y="492.164" z="0.0" />
    <waypoint x="385.733" y="351.967" z="0.0" />
    <waypoint x="234.848" y="353.558" z="0.0" />
    <waypoint x="141.011" y="337.739" z="0.0" />
    <waypoint x="151.336" y="220.725" z="0.0" />
    <waypoint x="245.492" y="236.077" z="0.0" />
    <waypoint x="246.292" y="312.020" z="0.0" />
  </route>
  <route id="58" town="gen:1011" weather="Clear" daylight="Noon" length="838.1">
    <waypoint x="565.675" y="304.089" z="0.0" />
    <waypoint x="565.675" y="201.200" z="0.0" />
    <waypoint x="565.675" y="102.306" z="0.0" />
    <waypoint x="385.639" y="-3.707" z="0.0" />
    <waypoint x="234.969" y="-1.750" z="0.0" />
    <waypoint x="122.090" y="-1.750" z="0.0" />
    <waypoint x="26.193" y="-1.750" z="0.0" />
  </route>
  <route id="59" town="gen:1011" weather="Clear" daylight="Noon" length="527.6">
    <waypoint x="178.692" y="529.720" z="0.0" />
    <waypoint x="266.622" y="529.720" z="0.0" />
    <waypoint x="416.504" y="529.720" z="0.0" />
    <waypoint x="565.675" y="380.643" z="0.0" />
  </route>
  <route id="60" town="gen:1012" weather="Clear" daylight="Noon" length="1088.5">
    <waypoint x="766.037" y="56.024" z="0.0" />
    <waypoint x="753.455" y="77.161" z="0.0" />
    <waypoint x="596.986" y="74.115" z="0.0" />
    <waypoint x="410.076" y="73.293" z="0.0" />
    <waypoint x="325.180" y="69.983" z="0.0" />
    <waypoint x="188.264" y="88.976" z="0.0" />
    <waypoint x="167.690" y="134.131" z="0.0" />
    <waypoint x="5.250" y="57.201" z="0.0" />
    <waypoint x="148.689" y="5.250" z="0.0" />
  </route>
  <route id="61" town="gen:1012" weather="Clear" daylight="Noon" length="565.6">
    <waypoint x="164.876" y="134.131" z="0.0" />
    <waypoint x="5.250" y="57.446" z="0.0" />
    <waypoint x="187.406" y="17.637" z="0.0" />
    <waypoint x="203.958" y="75.629" z="0.0" />
    <waypoint x="232.820" y="73.021" z="0.0" />
  </route>
  <route id="62" town="gen:1012" weather="Clear" daylight="Noon" length="1091.3">
    <waypoint x="765.662" y="19.221" z="0.0" />
    <waypoint x="754.279" y="77.094" z="0.0" />
    <waypoint x="612.615" y="93.533" z="0.0" />
    <waypoint x="634.990" y="141.131" z="0.0" />
    <waypoint x="772.732" y="118.559" z="0.0" />
    <waypoint x="772.783" y="114.562" z="0.0" />
    <waypoint x="776.480" y="99.095" z="0.0" />
    <waypoint x="788.674" y="78.570" z="0.0" />
    <waypoint x="839.714" y="88.468" z="0.0" />
    <waypoint x="749.975" y="137.631" z="0.0" />
    <waypoint x="743.978" y="137.631" z="0.0" />
    <waypoint x="712.953" y="130.631" z="0.0" />
    <waypoint x="619.442" y="117.998" z="0.0" />
    <waypoint x="619.634" y="58.031" z="0.0" />
    <waypoint x="631.283" y="5.250" z="0.0" />
    <waypoint x="637.280" y="5.250" z="0.0" />
    <waypoint x="653.792" y="1.750" z="0.0" />
    <waypoint x="789.717" y="1.750" z="0.0" />
  </route>
  <route id="63" town="gen:1012" weather="Clear" daylight="Noon" length="593.8">
    <waypoint x="370.081" y="134.131" z="0.0" />
    <waypoint x="315.097" y="134.131" z="0.0" />
    <waypoint x="309.099" y="134.131" z="0.0" />
    <waypoint x="293.582" y="130.631" z="0.0" />
    <waypoint x="191.061" y="117.937" z="0.0" />
    <waypoint x="175.947" y="74.249" z="0.0" />
    <waypoint x="-1.750" y="92.317" z="0.0" />
    <waypoint x="118.864" y="141.131" z="0.0" />
  </route>
  <route id="64" town="gen:1012" weather="Clear" daylight="Noon" length="1107.1">
    <waypoint x="66.337" y="-5.250" z="0.0" />
    <waypoint x="-5.250" y="92.016" z="0.0" />
    <waypoint x="27.052" y="144.631" z="0.0" />
    <waypoint x="43.560" y="141.131" z="0.0" />
    <waypoint x="191.054" y="118.222" z="0.0" />
    <waypoint x="176.258" y="74.230" z="0.0" />
    <waypoint x="5.250" y="56.910" z="0.0" />
    <waypoint x="27.011" y="5.250" z="0.0" />
    <waypoint x="43.519" y="1.750" z="0.0" />
    <waypoint x="206.391" y="1.750" z="0.0" />
    <waypoint x="336.633" y="87.917" z="0.0" />
  </route>
  <route id="65" town="gen:1013" weather="Clear" daylight="Noon" length="1176.1">
    <waypoint x="520.720" y="99.524" z="0.0" />
    <waypoint x="533.139" y="1.750" z="0.0" />
    <waypoint x="661.026" y="180.875" z="0.0" />
    <waypoint x="556.290" y="169.361" z="0.0" />
    <waypoint x="543.445" y="149.963" z="0.0" />
    <waypoint x="527.782" y="147.249" z="0.0" />
    <waypoint x="499.734" y="148.667" z="0.0" />
    <waypoint x="476.560" y="198.356" z="0.0" />
    <waypoint x="489.100" y="219.172" z="0.0" />
    <waypoint x="510.220" y="249.403" z="0.0" />
    <waypoint x="498.388" y="330.777" z="0.0" />
    <waypoint x="314.521" y="330.777" z="0.0" />
    <waypoint x="160.628" y="317.027" z="0.0" />
  </route>
  <route id="66" town="gen:1013" weather="Clear" daylight="Noon" length="1126.4">
    <waypoint x="157.128" y="116.494" z="0.0" />
    <waypoint x="172.964" y="187.875" z="0.0" />
    <waypoint x="330.234" y="171.975" z="0.0" />
    <waypoint x="311.298" y="-1.750" z="0.0" />
    <waypoint x="141.389" y="-1.750" z="0.0" />
    <waypoint x="14.042" y="187.875" z="0.0" />
    <waypoint x="160.628" y="172.285" z="0.0" />
    <waypoint x="160.628" y="143.301" z="0.0" />
  </route>
  <route id="67" town="gen:1013" weather="Clear" daylight="Noon" length="522.3">
    <waypoint x="-1.750" y="109.806" z="0.0" />
    <waypoint x="14.322" y="187.875" z="0.0" />
    <waypoint x="157.128" y="199.629" z="0.0" />
    <waypoint x="172.546" y="334.277" z="0.0" />
    <waypoint x="310.362" y="334.277" z="0.0" />
  </route>
  <route id="68" town="gen:1013" weather="Clear" daylight="Noon" length="589.8">
    <waypoint x="368.541" y="334.277" z="0.0" />
    <waypoint x="517.220" y="315.228" z="0.0" />
    <waypoint x="531.293" y="223.547" z="0.0" />
    <waypoint x="553.044" y="170.671" z="0.0" />
    <waypoint x="542.292" y="153.284" z="0.0" />
    <waypoint x="520.720" y="122.323" z="0.0" />
    <waypoint x="533.390" y="1.750" z="0.0" />
    <waypoint x="608.375" y="1.750" z="0.0" />
  </route>
  <route id="69" town="gen:1013" weather="Clear" daylight="Noon" length="582.3">
    <waypoint x="497.828" y="149.456" z="0.0" />
    <waypoint x="481.709" y="161.462" z="0.0" />
    <waypoint x="472.543" y="174.445" z="0.0" />
    <waypoint x="455.990" y="184.375" z="0.0" />
    <waypoint x="330.234" y="172.529" z="0.0" />
    <waypoint x="310.973" y="-1.750" z="0.0" />
    <waypoint x="141.174" y="-1.750" z="0.0" />
    <waypoint x="107.214" y="-1.750" z="0.0" />
  </route>
  <route id="70" town="gen:1014" weather="Clear" daylight="Noon" length="616.1">
    <waypoint x="-85.778" y="-167.327" z="0.0" />
    <waypoint x="-46.834" y="-167.327" z="0.0" />
    <waypoint x="-40.843" y="-167.327" z="0.0" />
    <waypoint x="-24.346" y="-163.827" z="0.0" />
    <waypoint x="58.470" y="-151.564" z="0.0" />
    <waypoint x="76.506" y="-47.838" z="0.0" />
    <waypoint x="170.794" y="-68.291" z="0.0" />
    <waypoint x="43.176" y="-170.827" z="0.0" />
    <waypoint x="24.204" y="-170.827" z="0.0" />
  </route>
  <route id="71" town="gen:1014" weather="Clear" daylight="Noon" length="1016.8">
    <waypoint x="-97.134" y="-44.436" z="0.0" />
    <waypoint x="-48.147" y="-43.950" z="0.0" />
    <waypoint x="57.797" y="-31.754" z="0.0" />
    <waypoint x="73.670" y="72.116" z="0.0" />
    <waypoint x="182.649" y="72.255" z="0.0" />
    <waypoint x="418.059" y="52.951" z="0.0" />
    <waypoint x="418.059" y="-329.976" z="0.0" />
  </route>
  <route id="72" town="gen:1014" weather="Clear" daylight="Noon" length="802.1">
    <waypoint x="-134.008" y="-170.827" z="0.0" />
    <waypoint x="-151.382" y="-48.806" z="0.0" />
    <waypoint x="-145.389" y="-48.710" z="0.0" />
    <waypoint x="-129.943" y="-44.962" z="0.0" />
    <waypoint x="-69.881" y="-31.136" z="0.0" />
    <waypoint x="-69.699" y="-25.145" z="0.0" />
    <waypoint x="-65.733" y="-9.753" z="0.0" />
    <waypoint x="-43.988" y="74.184" z="0.0" />
    <waypoint x="61.748" y="55.880" z="0.0" />
    <waypoint x="41.590" y="-51.081" z="0.0" />
    <waypoint x="35.596" y="-51.073" z="0.0" />
    <waypoint x="20.086" y="-54.550" z="0.0" />
    <waypoint x="-59.752" y="-66.175" z="0.0" />
    <waypoint x="-58.918" y="-149.084" z="0.0" />
  </route>
  <route id="73" town="gen:1014" weather="Clear" daylight="Noon" length="677.7">
    <waypoint x="-139.811" y="-45.120" z="0.0" />
    <waypoint x="-69.906" y="-31.963" z="0.0" />
    <waypoint x="-69.724" y="-25.968" z="0.0" />
    <waypoint x="-65.727" y="-9.566" z="0.0" />
    <waypoint x="-43.736" y="74.179" z="0.0" />
    <waypoint x="61.752" y="56.548" z="0.0" />
    <waypoint x="61.334" y="-66.404" z="0.0" />
    <waypoint x="78.333" y="-167.327" z="0.0" />
    <waypoint x="167.294" y="-120.362" z="0.0" />
  </route>
  <route id="74" town="gen:1014" weather="Clear" daylight="Noon" length="426.0">
    <waypoint x="-414.559" y="-250.311" z="0.0" />
    <waypoint x="-137.518" y="-419.483" z="0.0" />
  </route>
  <route id="75" town="gen:1015" weather="Clear" daylight="Noon" length="685.9">
    <waypoint x="27.814" y="-5.624" z="0.0" />
    <waypoint x="-6.273" y="226.778" z="0.0" />
    <waypoint x="17.628" y="413.294" z="0.0" />
    <waypoint x="242.554" y="420.100" z="0.0" />
  </route>
  <route id="76" town="gen:1015" weather="Clear" daylight="Noon" length="471.6">
    <waypoint x="20.761" y="416.470" z="0.0" />
    <waypoint x="186.968" y="419.172" z="0.0" />
    <waypoint x="202.845" y="418.330" z="0.0" />
    <waypoint x="225.922" y="402.695" z="0.0" />
    <waypoint x="200.243" y="219.465" z="0.0" />
    <waypoint x="143.610" y="225.183" z="0.0" />
  </route>
  <route id="77" town="gen:1015" weather="Clear" daylight="Noon" length="466.4">
    <waypoint x="212.283" y="551.874" z="0.0" />
    <waypoint x="196.365" y="576.137" z="0.0" />
    <waypoint x="18.186" y="416.754" z="0.0" />
    <waypoint x="85.879" y="411.686" z="0.0" />
  </route>
  <route id="78" town="gen:1015" weather="Clear" daylight="Noon" length="762.2">
    <waypoint x="78.663" y="591.257" z="0.0" />
    <waypoint x="218.345" y="561.331" z="0.0" />
    <waypoint x="225.920" y="402.749" z="0.0" />
    <waypoint x="222.472" y="252.074" z="0.0" />
    <waypoint x="224.292" y="235.300" z="0.0" />
    <waypoint x="235.126" y="221.222" z="0.0" />
    <waypoint x="365.935" y="86.489" z="0.0" />
  </route>
  <route id="79" town="gen:1015" weather="Clear" daylight="Noon" length="557.4">
    <waypoint x="-17.820" y="546.480" z="0.0" />
    <waypoint x="181.362" y="589.445" z="0.0" />
    <waypoint x="196.024" y="583.306" z="0.0" />
    <waypoint x="218.361" y="561.181" z="0.0" />
    <waypoint x="225.008" y="454.544" z="0.0" />
    <waypoint x="228.611" y="438.062" z="0.0" />
    <waypoint x="240.908" y="423.764" z="0.0" />
    <waypoint x="364.873" y="435.379" z="0.0" />
  </route>
  <route id="80" town="gen:1016" weather="Clear" daylight="Noon" length="1158.6">
    <waypoint x="38.097" y="310.017" z="0.0" />
    <waypoint x="206.412" y="306.159" z="0.0" />
    <waypoint x="260.610" y="283.016" z="0.0" />
    <waypoint x="260.662" y="277.018" z="0.0" />
    <waypoint x="267.930" y="246.046" z="0.0" />
    <waypoint x="281.087" y="143.471" z="0.0" />
    <waypoint x="330.509" y="152.378" z="0.0" />
    <waypoint x="343.584" y="306.159" z="0.0" />
    <waypoint x="414.194" y="138.636" z="0.0" />
    <waypoint x="334.354" y="123.749" z="0.0" />
    <waypoint x="315.150" y="57.972" z="0.0" />
    <waypoint x="309.154" y="58.148" z="0.0" />
    <waypoint x="293.541" y="55.106" z="0.0" />
    <waypoint x="265.886" y="40.750" z="0.0" />
    <waypoint x="279.847" y="5.250" z="0.0" />
    <waypoint x="296.843" y="5.250" z="0.0" />
  </route>
  <route id="81" town="gen:1016" weather="Clear" daylight="Noon" length="1014.1">
    <waypoint x="429.837" y="209.126" z="0.0" />
    <waypoint x="315.552" y="302.659" z="0.0" />
    <waypoint x="267.608" y="283.334" z="0.0" />
    <waypoint x="267.659" y="277.339" z="0.0" />
    <waypoint x="264.294" y="261.800" z="0.0" />
    <waypoint x="238.719" y="137.375" z="0.0" />
    <waypoint x="193.703" y="123.938" z="0.0" />
    <waypoint x="208.427" y="69.173" z="0.0" />
    <waypoint x="255.535" y="82.125" z="0.0" />
    <waypoint x="280.842" y="143.488" z="0.0" />
    <waypoint x="330.513" y="152.104" z="0.0" />
    <waypoint x="344.226" y="306.159" z="0.0" />
    <waypoint x="433.337" y="273.883" z="0.0" />
  </route>
  <route id="82" town="gen:1016" weather="Clear" daylight="Noon" length="768.5">
    <waypoint x="190.095" y="119.823" z="0.0" />
    <waypoint x="190.669" y="158.798" z="0.0" />
    <waypoint x="206.586" y="306.159" z="0.0" />
    <waypoint x="279.548" y="306.159" z="0.0" />
    <waypoint x="331.803" y="290.053" z="0.0" />
    <waypoint x="334.351" y="124.158" z="0.0" />
    <waypoint x="315.577" y="57.959" z="0.0" />
    <waypoint x="235.669" y="60.764" z="0.0" />
    <waypoint x="229.681" y="61.071" z="0.0" />
    <waypoint x="213.010" y="58.424" z="0.0" />
    <waypoint x="196.230" y="47.537" z="0.0" />
    <waypoint x="196.425" y="41.543" z="0.0" />
    <waypoint x="193.463" y="24.925" z="0.0" />
    <waypoint x="173.448" y="-0.498" z="0.0" />
  </route>
  <route id="83" town="gen:1016" weather="Clear" daylight="Noon" length="1007.1">
    <waypoint x="436.837" y="40.778" z="0.0" />
    <waypoint x="312.016" y="-5.250" z="0.0" />
    <waypoint x="238.075" y="-5.250" z="0.0" />
    <waypoint x="232.080" y="-5.250" z="0.0" />
    <waypoint x="215.572" y="-1.750" z="0.0" />
    <waypoint x="190.189" y="17.915" z="0.0" />
    <waypoint x="189.995" y="23.907" z="0.0" />
    <waypoint x="185.993" y="39.294" z="0.0" />
    <waypoint x="173.980" y="57.140" z="0.0" />
    <waypoint x="5.250" y="41.934" z="0.0" />
    <waypoint x="210.196" y="5.250" z="0.0" />
    <waypoint x="249.120" y="21.051" z="0.0" />
    <waypoint x="235.452" y="57.270" z="0.0" />
    <waypoint x="229.464" y="57.578" z="0.0" />
    <waypoint x="213.158" y="61.921" z="0.0" />
    <waypoint x="189.113" y="82.094" z="0.0" />
    <waypoint x="174.816" y="139.622" z="0.0" />
    <waypoint x="149.836" y="139.550" z="0.0" />
  </route>
  <route id="84" town="gen:1016" weather="Clear" daylight="Noon" length="651.0">
    <waypoint x="71.319" y="309.856" z="0.0" />
    <waypoint x="21.182" y="142.678" z="0.0" />
    <waypoint x="190.669" y="158.657" z="0.0" />
    <waypoint x="206.288" y="306.159" z="0.0" />
    <waypoint x="281.175" y="306.159" z="0.0" />
  </route>
  <route id="85" town="gen:1017" weather="Clear" daylight="Noon" length="979.7">
    <waypoint x="632.368" y="306.022" z="0.0" />
    <waypoint x="601.377" y="305.779" z="0.0" />
    <waypoint x="493.277" y="320.607" z="0.0" />
    <waypoint x="493.497" y="326.602" z="0.0" />
    <waypoint x="487.638" y="357.872" z="0.0" />
    <waypoint x="478.261" y="423.268" z="0.0" />
    <waypoint x="323.299" y="423.268" z="0.0" />
    <waypoint x="172.335" y="423.268" z="0.0" />
    <waypoint x="81.357" y="423.268" z="0.0" />
    <waypoint x="1.750" y="288.950" z="0.0" />
    <waypoint x="1.750" y="174.978" z="0.0" />
  </route>
  <route id="86" town="gen:1017" weather="Clear" daylight="Noon" length="1012.0">
    <waypoint x="-1.750" y="262.824" z="0.0" />
    <waypoint x="-1.750" y="324.765" z="0.0" />
    <waypoint x="109.527" y="426.768" z="0.0" />
    <waypoint x="200.440" y="426.768" z="0.0" />
    <waypoint x="337.710" y="411.017" z="0.0" />
    <waypoint x="340.830" y="293.215" z="0.0" />
    <waypoint x="333.245" y="178.624" z="0.0" />
    <waypoint x="336.759" y="84.785" z="0.0" />
    <waypoint x="354.883" y="5.250" z="0.0" />
    <waypoint x="441.800" y="5.250" z="0.0" />
  </route>
  <route id="87" town="gen:1017" weather="Clear" daylight="Noon" length="778.1">
    <waypoint x="247.503" y="308.209" z="0.0" />
    <waypoint x="182.283" y="322.337" z="0.0" />
    <waypoint x="171.857" y="423.268" z="0.0" />
    <waypoint x="81.954" y="423.268" z="0.0" />
    <waypoint x="1.750" y="289.720" z="0.0" />
    <waypoint x="1.750" y="283.727" z="0.0" />
    <waypoint x="5.250" y="267.224" z="0.0" />
    <waypoint x="17.847" y="193.237" z="0.0" />
    <waypoint x="96.114" y="175.955" z="0.0" />
    <waypoint x="80.310" y="100.172" z="0.0" />
    <waypoint x="62.339" y="100.762" z="0.0" />
  </route>
  <route id="88" town="gen:1017" weather="Clear" daylight="Noon" length="796.1">
    <waypoint x="314.259" y="306.044" z="0.0" />
    <waypoint x="182.288" y="322.471" z="0.0" />
    <waypoint x="200.215" y="426.768" z="0.0" />
    <waypoint x="351.050" y="426.768" z="0.0" />
    <waypoint x="508.877" y="426.768" z="0.0" />
    <waypoint x="615.279" y="410.628" z="0.0" />
    <waypoint x="599.743" y="305.765" z="0.0" />
  </route>
  <route id="89" town="gen:1017" weather="Clear" daylight="Noon" length="1021.5">
    <waypoint x="100.199" y="261.683" z="0.0" />
    <waypoint x="99.607" y="175.723" z="0.0" />
    <waypoint x="99.335" y="169.732" z="0.0" />
    <waypoint x="95.134" y="154.391" z="0.0" />
    <waypoint x="80.654" y="100.161" z="0.0" />
    <waypoint x="-1.750" y="118.950" z="0.0" />
    <waypoint x="-1.750" y="211.917" z="0.0" />
    <waypoint x="-1.750" y="324.876" z="0.0" />
    <waypoint x="95.965" y="410.938" z="0.0" />
    <waypoint x="84.600" y="305.322" z="0.0" />
    <waypoint x="5.250" y="289.714" z="0.0" />
    <waypoint x="17.409" y="193.255" z="0.0" />
    <waypoint x="56.362" y="191.639" z="0.0" />
  </route>
  <route id="90" town="gen:1018" weather="Clear" daylight="Noon" length="1070.8">
    <waypoint x="169.879" y="-66.914" z="0.0" />
    <waypoint x="201.784" y="-55.060" z="0.0" />
    <waypoint x="189.404" y="68.301" z="0.0" />
    <waypoint x="50.422" y="68.280" z="0.0" />
    <waypoint x="-71.281" y="83.825" z="0.0" />
    <waypoint x="-185.610" y="71.802" z="0.0" />
    <waypoint x="-55.627" y="71.789" z="0.0" />
    <waypoint x="62.521" y="84.368" z="0.0" />
    <waypoint x="62.517" y="89.367" z="0.0" />
  </route>
  <route id="91" town="gen:1018" weather="Clear" daylight="Noon" length="642.6">
    <waypoint x="201.784" y="161.640" z="0.0" />
    <waypoint x="65.943" y="184.629" z="0.0" />
    <waypoint x="50.194" y="68.280" z="0.0" />
    <waypoint x="-71.281" y="83.992" z="0.0" />
    <waypoint x="-176.038" y="197.027" z="0.0" />
  </route>
  <route id="92" town="gen:1018" weather="Clear" daylight="Noon" length="1106.0">
    <waypoint x="-452.214" y="-296.918" z="0.0" />
    <waypoint x="81.240" y="-367.537" z="0.0" />
    <waypoint x="452.214" y="-202.437" z="0.0" />
  </route>
  <route id="93" town="gen:1018" weather="Clear" daylight="Noon" length="1120.5">
    <waypoint x="-53.746" y="71.789" z="0.0" />
    <waypoint x="78.202" y="71.781" z="0.0" />
    <waypoint x="201.784" y="83.928" z="0.0" />
    <waypoint x="65.943" y="184.338" z="0.0" />
    <waypoint x="66.024" y="56.389" z="0.0" />
    <waypoint x="65.950" y="-86.555" z="0.0" />
    <waypoint x="65.932" y="-216.503" z="0.0" />
    <waypoint x="46.274" y="-374.537" z="0.0" />
    <waypoint x="12.287" y="-374.537" z="0.0" />
  </route>
  <route id="94" town="gen:1018" weather="Clear" daylight="Noon" length="991.4">
    <waypoint x="462.714" y="-237.215" z="0.0" />
    <waypoint x="403.048" y="-378.037" z="0.0" />
    <waypoint x="386.536" y="-374.537" z="0.0" />
    <waypoint x="62.432" y="-355.066" z="0.0" />
    <waypoint x="62.435" y="-181.161" z="0.0" />
    <waypoint x="62.463" y="-51.233" z="0.0" />
    <waypoint x="62.521" y="83.693" z="0.0" />
    <waypoint x="62.506" y="103.682" z="0.0" />
  </route>
  <route id="95" town="gen:1019" weather="Clear" daylight="Noon" length="872.6">
    <waypoint x="139.298" y="348.591" z="0.0" />
    <waypoint x="139.298" y="294.612" z="0.0" />
    <waypoint x="139.298" y="288.614" z="0.0" />
    <waypoint x="142.798" y="273.099" z="0.0" />
    <waypoint x="154.740" y="125.832" z="0.0" />
    <waypoint x="236.079" y="137.565" z="0.0" />
    <waypoint x="250.991" y="160.138" z="0.0" />
    <waypoint x="267.588" y="163.224" z="0.0" />
    <waypoint x="289.769" y="162.291" z="0.0" />
    <waypoint x="315.642" y="111.581" z="0.0" />
    <waypoint x="265.689" y="85.727" z="0.0" />
    <waypoint x="244.559" y="99.274" z="0.0" />
    <waypoint x="235.006" y="113.192" z="0.0" />
    <waypoint x="217.908" y="122.332" z="0.0" />
    <waypoint x="142.798" y="106.207" z="0.0" />
    <waypoint x="154.567" y="1.750" z="0.0" />
    <waypoint x="249.530" y="1.750" z="0.0" />
  </route>
  <route id="96" town="gen:1019" weather="Clear" daylight="Noon" length="653.1">
    <waypoint x="428.959" y="101.338" z="0.0" />
    <waypoint x="554.454" y="141.161" z="0.0" />
    <waypoint x="554.454" y="147.153" z="0.0" />
    <waypoint x="550.954" y="163.652" z="0.0" />
    <waypoint x="538.825" y="307.086" z="0.0" />
    <waypoint x="532.833" y="307.086" z="0.0" />
    <waypoint x="516.334" y="310.586" z="0.0" />
    <waypoint x="425.459" y="331.336" z="0.0" />
  </route>
  <route id="97" town="gen:1019" weather="Clear" daylight="Noon" length="657.8">
    <waypoint x="132.298" y="364.528" z="0.0" />
    <waypoint x="135.798" y="380.046" z="0.0" />
    <waypoint x="154.689" y="474.895" z="0.0" />
    <waypoint x="279.302" y="455.773" z="0.0" />
    <waypoint x="279.302" y="294.804" z="0.0" />
    <waypoint x="291.125" y="165.517" z="0.0" />
    <waypoint x="336.339" y="125.832" z="0.0" />
    <waypoint x="373.332" y="125.832" z="0.0" />
  </route>
  <route id="98" town="gen:1019" weather="Clear" daylight="Noon" length="646.0">
    <waypoint x="355.578" y="122.332" z="0.0" />
    <waypoint x="319.117" y="110.823" z="0.0" />
    <waypoint x="279.302" y="64.719" z="0.0" />
    <waypoint x="119.613" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="137.994" z="0.0" />
    <waypoint x="-1.750" y="205.895" z="0.0" />
  </route>
  <route id="99" town="gen:1019" weather="Clear" daylight="Noon" length="893.6">
    <waypoint x="557.954" y="74.177" z="0.0" />
    <waypoint x="441.535" y="125.832" z="0.0" />
    <waypoint x="550.954" y="141.635" z="0.0" />
    <waypoint x="538.715" y="307.086" z="0.0" />
    <waypoint x="409.766" y="307.086" z="0.0" />
    <waypoint x="279.302" y="293.336" z="0.0" />
  </route>
</routes>
