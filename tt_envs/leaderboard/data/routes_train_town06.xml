<?xml version='1.0' encoding='utf-8'?>
<routes suite="train_town06" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="0" town="town06" weather="Clear" daylight="Noon" length="247.0">
    <waypoint x="681.342" y="325.250" z="0.0" />
    <waypoint x="928.313" y="325.250" z="0.0" />
  </route>
  <route id="1" town="town06" weather="Clear" daylight="Noon" length="321.3">
    <waypoint x="1235.121" y="325.250" z="0.0" />
    <waypoint x="1250.606" y="321.750" z="0.0" />
    <waypoint x="1281.750" y="298.738" z="0.0" />
    <waypoint x="1281.750" y="139.105" z="0.0" />
    <waypoint x="1281.750" y="39.334" z="0.0" />
  </route>
  <route id="2" town="town06" weather="Clear" daylight="Noon" length="310.8">
    <waypoint x="523.006" y="5.250" z="0.0" />
    <waypoint x="538.517" y="8.750" z="0.0" />
    <waypoint x="638.250" y="21.388" z="0.0" />
    <waypoint x="618.765" y="151.250" z="0.0" />
    <waypoint x="576.793" y="151.250" z="0.0" />
  </route>
  <route id="3" town="town06" weather="Clear" daylight="Noon" length="381.0">
    <waypoint x="1278.250" y="39.182" z="0.0" />
    <waypoint x="1300.585" y="161.750" z="0.0" />
    <waypoint x="1544.945" y="161.750" z="0.0" />
  </route>
  <route id="4" town="town06" weather="Clear" daylight="Noon" length="294.4">
    <waypoint x="965.250" y="95.173" z="0.0" />
    <waypoint x="980.901" y="8.750" z="0.0" />
    <waypoint x="1177.509" y="8.750" z="0.0" />
  </route>
  <route id="5" town="town06" weather="Clear" daylight="Noon" length="582.7">
    <waypoint x="961.750" y="246.627" z="0.0" />
    <waypoint x="938.914" y="158.250" z="0.0" />
    <waypoint x="932.916" y="158.250" z="0.0" />
    <waypoint x="901.889" y="151.250" z="0.0" />
    <waypoint x="641.750" y="139.069" z="0.0" />
    <waypoint x="619.381" y="-1.750" z="0.0" />
    <waypoint x="600.390" y="-1.750" z="0.0" />
  </route>
  <route id="6" town="town06" weather="Clear" daylight="Noon" length="362.7">
    <waypoint x="1371.761" y="-5.250" z="0.0" />
    <waypoint x="1356.251" y="-1.750" z="0.0" />
    <waypoint x="1278.250" y="21.444" z="0.0" />
    <waypoint x="1258.714" y="151.250" z="0.0" />
    <waypoint x="1149.792" y="151.250" z="0.0" />
  </route>
  <route id="7" town="town06" weather="Clear" daylight="Noon" length="291.1">
    <waypoint x="265.777" y="1.750" z="0.0" />
    <waypoint x="340.553" y="1.750" z="0.0" />
    <waypoint x="556.907" y="1.750" z="0.0" />
  </route>
  <route id="8" town="town06" weather="Clear" daylight="Noon" length="272.0">
    <waypoint x="410.454" y="161.750" z="0.0" />
    <waypoint x="641.750" y="138.671" z="0.0" />
    <waypoint x="641.750" y="112.765" z="0.0" />
  </route>
  <route id="9" town="town06" weather="Clear" daylight="Noon" length="574.0">
    <waypoint x="683.120" y="321.750" z="0.0" />
    <waypoint x="981.114" y="321.750" z="0.0" />
    <waypoint x="1257.108" y="321.750" z="0.0" />
  </route>
  <route id="10" town="town06" weather="Clear" daylight="Noon" length="432.8">
    <waypoint x="1314.746" y="165.250" z="0.0" />
    <waypoint x="1330.262" y="168.750" z="0.0" />
    <waypoint x="1591.250" y="181.431" z="0.0" />
    <waypoint x="1565.000" y="311.250" z="0.0" />
  </route>
  <route id="11" town="town06" weather="Clear" daylight="Noon" length="252.8">
    <waypoint x="38.868" y="-8.750" z="0.0" />
    <waypoint x="-8.750" y="181.101" z="0.0" />
    <waypoint x="-8.750" y="213.078" z="0.0" />
  </route>
  <route id="12" town="town06" weather="Clear" daylight="Noon" length="482.8">
    <waypoint x="819.719" y="325.250" z="0.0" />
    <waypoint x="980.646" y="325.250" z="0.0" />
    <waypoint x="1302.500" y="325.250" z="0.0" />
  </route>
  <route id="13" town="town06" weather="Clear" daylight="Noon" length="247.3">
    <waypoint x="294.224" y="-8.750" z="0.0" />
    <waypoint x="46.933" y="-8.750" z="0.0" />
  </route>
  <route id="14" town="town06" weather="Clear" daylight="Noon" length="455.9">
    <waypoint x="5.250" y="62.907" z="0.0" />
    <waypoint x="341.145" y="5.250" z="0.0" />
    <waypoint x="414.132" y="5.250" z="0.0" />
  </route>
  <route id="15" town="town06" weather="Clear" daylight="Noon" length="451.6">
    <waypoint x="325.250" y="229.240" z="0.0" />
    <waypoint x="340.970" y="168.750" z="0.0" />
    <waypoint x="638.250" y="180.663" z="0.0" />
    <waypoint x="638.250" y="255.602" z="0.0" />
  </route>
  <route id="16" town="town06" weather="Clear" daylight="Noon" length="588.8">
    <waypoint x="670.988" y="321.750" z="0.0" />
    <waypoint x="980.878" y="321.750" z="0.0" />
    <waypoint x="1259.778" y="321.750" z="0.0" />
  </route>
  <route id="17" town="town06" weather="Clear" daylight="Noon" length="512.7">
    <waypoint x="318.250" y="217.227" z="0.0" />
    <waypoint x="314.750" y="232.740" z="0.0" />
    <waypoint x="299.034" y="311.250" z="0.0" />
    <waypoint x="8.750" y="185.612" z="0.0" />
  </route>
  <route id="18" town="town06" weather="Clear" daylight="Noon" length="511.3">
    <waypoint x="296.889" y="168.750" z="0.0" />
    <waypoint x="314.750" y="181.125" z="0.0" />
    <waypoint x="298.794" y="311.250" z="0.0" />
    <waypoint x="8.750" y="248.631" z="0.0" />
  </route>
  <route id="19" town="town06" weather="Clear" daylight="Noon" length="409.3">
    <waypoint x="860.850" y="314.750" z="0.0" />
    <waypoint x="619.247" y="314.750" z="0.0" />
    <waypoint x="451.522" y="314.750" z="0.0" />
  </route>
  <route id="20" town="town06" weather="Clear" daylight="Noon" length="424.1">
    <waypoint x="1206.551" y="321.750" z="0.0" />
    <waypoint x="1281.750" y="298.864" z="0.0" />
    <waypoint x="1281.750" y="139.176" z="0.0" />
    <waypoint x="1301.483" y="8.750" z="0.0" />
    <waypoint x="1330.426" y="8.750" z="0.0" />
  </route>
  <route id="21" town="town06" weather="Clear" daylight="Noon" length="540.1">
    <waypoint x="1050.847" y="168.750" z="0.0" />
    <waypoint x="1278.250" y="181.422" z="0.0" />
    <waypoint x="1258.860" y="311.250" z="0.0" />
    <waypoint x="1099.111" y="311.250" z="0.0" />
  </route>
  <route id="22" town="town06" weather="Clear" daylight="Noon" length="460.6">
    <waypoint x="965.250" y="249.299" z="0.0" />
    <waypoint x="965.250" y="139.388" z="0.0" />
    <waypoint x="980.767" y="8.750" z="0.0" />
    <waypoint x="1189.599" y="8.750" z="0.0" />
  </route>
  <route id="23" town="town06" weather="Clear" daylight="Noon" length="488.2">
    <waypoint x="1608.750" y="45.291" z="0.0" />
    <waypoint x="1258.826" y="-8.750" z="0.0" />
    <waypoint x="1157.998" y="-8.750" z="0.0" />
  </route>
  <route id="24" town="town06" weather="Clear" daylight="Noon" length="431.3">
    <waypoint x="63.836" y="8.750" z="0.0" />
    <waypoint x="341.403" y="8.750" z="0.0" />
    <waypoint x="495.163" y="8.750" z="0.0" />
  </route>
  <route id="25" town="town06" weather="Clear" daylight="Noon" length="233.9">
    <waypoint x="954.750" y="49.549" z="0.0" />
    <waypoint x="958.250" y="65.064" z="0.0" />
    <waypoint x="980.782" y="161.750" z="0.0" />
    <waypoint x="1087.740" y="161.750" z="0.0" />
  </route>
  <route id="26" town="town06" weather="Clear" daylight="Noon" length="290.1">
    <waypoint x="1252.566" y="8.750" z="0.0" />
    <waypoint x="1278.250" y="21.409" z="0.0" />
    <waypoint x="1278.250" y="180.930" z="0.0" />
    <waypoint x="1278.250" y="277.640" z="0.0" />
  </route>
  <route id="27" town="town06" weather="Clear" daylight="Noon" length="585.3">
    <waypoint x="1061.495" y="168.750" z="0.0" />
    <waypoint x="1278.250" y="181.200" z="0.0" />
    <waypoint x="1259.010" y="311.250" z="0.0" />
    <waypoint x="1043.241" y="311.250" z="0.0" />
  </route>
  <route id="28" town="town06" weather="Clear" daylight="Noon" length="390.9">
    <waypoint x="1096.210" y="328.750" z="0.0" />
    <waypoint x="1126.245" y="321.750" z="0.0" />
    <waypoint x="1281.750" y="299.035" z="0.0" />
    <waypoint x="1300.874" y="168.750" z="0.0" />
    <waypoint x="1345.863" y="168.750" z="0.0" />
  </route>
  <route id="29" town="town06" weather="Clear" daylight="Noon" length="251.7">
    <waypoint x="-5.250" y="91.150" z="0.0" />
    <waypoint x="-1.750" y="106.651" z="0.0" />
    <waypoint x="21.324" y="161.750" z="0.0" />
    <waypoint x="187.115" y="161.750" z="0.0" />
  </route>
  <route id="30" town="town06" weather="Clear" daylight="Noon" length="299.1">
    <waypoint x="808.103" y="161.750" z="0.0" />
    <waypoint x="980.562" y="161.750" z="0.0" />
    <waypoint x="1107.165" y="161.750" z="0.0" />
  </route>
  <route id="31" town="town06" weather="Clear" daylight="Noon" length="300.1">
    <waypoint x="1278.250" y="98.177" z="0.0" />
    <waypoint x="1278.250" y="180.947" z="0.0" />
    <waypoint x="1258.513" y="311.250" z="0.0" />
    <waypoint x="1186.713" y="311.250" z="0.0" />
  </route>
  <route id="32" town="town06" weather="Clear" daylight="Noon" length="530.6">
    <waypoint x="823.117" y="314.750" z="0.0" />
    <waypoint x="807.607" y="311.250" z="0.0" />
    <waypoint x="641.750" y="298.787" z="0.0" />
    <waypoint x="641.750" y="138.902" z="0.0" />
    <waypoint x="619.252" y="-1.750" z="0.0" />
    <waypoint x="593.271" y="-1.750" z="0.0" />
  </route>
  <route id="33" town="town06" weather="Clear" daylight="Noon" length="437.2">
    <waypoint x="318.250" y="279.829" z="0.0" />
    <waypoint x="314.750" y="295.322" z="0.0" />
    <waypoint x="299.455" y="311.250" z="0.0" />
    <waypoint x="8.750" y="198.526" z="0.0" />
  </route>
  <route id="34" town="town06" weather="Clear" daylight="Noon" length="526.1">
    <waypoint x="1247.363" y="165.250" z="0.0" />
    <waypoint x="1281.750" y="139.439" z="0.0" />
    <waypoint x="1258.946" y="-1.750" z="0.0" />
    <waypoint x="937.500" y="-1.750" z="0.0" />
  </route>
  <route id="35" town="town06" weather="Clear" daylight="Noon" length="358.5">
    <waypoint x="961.750" y="280.996" z="0.0" />
    <waypoint x="961.750" y="139.197" z="0.0" />
    <waypoint x="961.750" y="133.205" z="0.0" />
    <waypoint x="965.250" y="116.708" z="0.0" />
    <waypoint x="981.392" y="8.750" z="0.0" />
    <waypoint x="1055.288" y="8.750" z="0.0" />
  </route>
  <route id="36" town="town06" weather="Clear" daylight="Noon" length="285.1">
    <waypoint x="-1.750" y="237.051" z="0.0" />
    <waypoint x="212.319" y="321.750" z="0.0" />
  </route>
  <route id="37" town="town06" weather="Clear" daylight="Noon" length="316.7">
    <waypoint x="475.851" y="-8.750" z="0.0" />
    <waypoint x="445.832" y="-1.750" z="0.0" />
    <waypoint x="318.250" y="20.820" z="0.0" />
    <waypoint x="318.250" y="26.815" z="0.0" />
    <waypoint x="314.750" y="43.323" z="0.0" />
    <waypoint x="297.500" y="151.250" z="0.0" />
  </route>
  <route id="38" town="town06" weather="Clear" daylight="Noon" length="356.0">
    <waypoint x="442.625" y="-1.750" z="0.0" />
    <waypoint x="299.013" y="-1.750" z="0.0" />
    <waypoint x="86.586" y="-1.750" z="0.0" />
  </route>
  <route id="39" town="town06" weather="Clear" daylight="Noon" length="541.2">
    <waypoint x="1467.800" y="325.250" z="0.0" />
    <waypoint x="1605.250" y="139.043" z="0.0" />
    <waypoint x="1501.771" y="-5.250" z="0.0" />
  </route>
  <route id="40" town="town06" weather="Clear" daylight="Noon" length="530.6">
    <waypoint x="522.906" y="8.750" z="0.0" />
    <waypoint x="638.250" y="20.774" z="0.0" />
    <waypoint x="638.250" y="180.675" z="0.0" />
    <waypoint x="619.471" y="311.250" z="0.0" />
    <waypoint x="516.535" y="311.250" z="0.0" />
  </route>
  <route id="41" town="town06" weather="Clear" daylight="Noon" length="481.7">
    <waypoint x="-1.750" y="76.522" z="0.0" />
    <waypoint x="-1.750" y="181.464" z="0.0" />
    <waypoint x="248.380" y="321.750" z="0.0" />
  </route>
  <route id="42" town="town06" weather="Clear" daylight="Noon" length="493.4">
    <waypoint x="1.750" y="78.153" z="0.0" />
    <waypoint x="39.352" y="1.750" z="0.0" />
    <waypoint x="70.358" y="8.750" z="0.0" />
    <waypoint x="314.750" y="21.338" z="0.0" />
    <waypoint x="314.750" y="128.215" z="0.0" />
  </route>
  <route id="43" town="town06" weather="Clear" daylight="Noon" length="273.1">
    <waypoint x="505.826" y="158.250" z="0.0" />
    <waypoint x="298.536" y="158.250" z="0.0" />
    <waypoint x="232.761" y="158.250" z="0.0" />
  </route>
  <route id="44" town="town06" weather="Clear" daylight="Noon" length="464.5">
    <waypoint x="758.598" y="314.750" z="0.0" />
    <waypoint x="743.094" y="311.250" z="0.0" />
    <waypoint x="641.750" y="299.269" z="0.0" />
    <waypoint x="618.678" y="158.250" z="0.0" />
    <waypoint x="434.880" y="158.250" z="0.0" />
  </route>
  <route id="45" town="town06" weather="Clear" daylight="Noon" length="300.2">
    <waypoint x="321.750" y="186.826" z="0.0" />
    <waypoint x="321.750" y="138.953" z="0.0" />
    <waypoint x="321.750" y="132.969" z="0.0" />
    <waypoint x="325.250" y="117.490" z="0.0" />
    <waypoint x="341.461" y="8.750" z="0.0" />
    <waypoint x="451.171" y="8.750" z="0.0" />
  </route>
  <route id="46" town="town06" weather="Clear" daylight="Noon" length="587.3">
    <waypoint x="385.024" y="151.250" z="0.0" />
    <waypoint x="325.250" y="138.826" z="0.0" />
    <waypoint x="341.293" y="8.750" z="0.0" />
    <waypoint x="638.250" y="20.914" z="0.0" />
    <waypoint x="638.250" y="93.836" z="0.0" />
  </route>
  <route id="47" town="town06" weather="Clear" daylight="Noon" length="365.3">
    <waypoint x="111.801" y="-5.250" z="0.0" />
    <waypoint x="-5.250" y="39.535" z="0.0" />
    <waypoint x="-1.750" y="55.025" z="0.0" />
    <waypoint x="20.549" y="161.750" z="0.0" />
    <waypoint x="102.389" y="161.750" z="0.0" />
  </route>
  <route id="48" town="town06" weather="Clear" daylight="Noon" length="505.8">
    <waypoint x="638.250" y="120.128" z="0.0" />
    <waypoint x="618.942" y="151.250" z="0.0" />
    <waypoint x="612.944" y="151.250" z="0.0" />
    <waypoint x="581.912" y="158.250" z="0.0" />
    <waypoint x="318.250" y="180.757" z="0.0" />
    <waypoint x="318.250" y="186.755" z="0.0" />
    <waypoint x="314.750" y="203.270" z="0.0" />
    <waypoint x="297.500" y="311.250" z="0.0" />
  </route>
  <route id="49" town="town06" weather="Clear" daylight="Noon" length="586.3">
    <waypoint x="-5.250" y="222.481" z="0.0" />
    <waypoint x="39.958" y="325.250" z="0.0" />
    <waypoint x="55.462" y="321.750" z="0.0" />
    <waypoint x="321.750" y="299.088" z="0.0" />
    <waypoint x="297.500" y="158.250" z="0.0" />
  </route>
</routes>
