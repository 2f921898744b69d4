<?xml version='1.0' encoding='utf-8'?>
<routes suite="train_town03" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="0" town="town03" weather="Clear" daylight="Noon" length="294.4">
    <waypoint x="418.571" y="107.638" z="0.0" />
    <waypoint x="363.497" y="94.918" z="0.0" />
    <waypoint x="374.245" y="1.750" z="0.0" />
    <waypoint x="503.000" y="1.750" z="0.0" />
  </route>
  <route id="1" town="town03" weather="Clear" daylight="Noon" length="215.0">
    <waypoint x="1.750" y="385.845" z="0.0" />
    <waypoint x="1.750" y="198.875" z="0.0" />
    <waypoint x="1.750" y="170.880" z="0.0" />
  </route>
  <route id="2" town="town03" weather="Clear" daylight="Noon" length="446.4">
    <waypoint x="513.592" y="-1.750" z="0.0" />
    <waypoint x="358.509" y="14.063" z="0.0" />
    <waypoint x="376.185" y="111.137" z="0.0" />
    <waypoint x="500.025" y="111.231" z="0.0" />
    <waypoint x="548.961" y="111.485" z="0.0" />
  </route>
  <route id="3" town="town03" weather="Clear" daylight="Noon" length="532.4">
    <waypoint x="503.523" y="214.616" z="0.0" />
    <waypoint x="455.589" y="214.775" z="0.0" />
    <waypoint x="343.826" y="218.782" z="0.0" />
    <waypoint x="336.842" y="218.455" z="0.0" />
    <waypoint x="306.196" y="210.013" z="0.0" />
    <waypoint x="242.855" y="194.444" z="0.0" />
    <waypoint x="243.464" y="94.558" z="0.0" />
    <waypoint x="257.465" y="1.750" z="0.0" />
    <waypoint x="318.397" y="1.750" z="0.0" />
  </route>
  <route id="4" town="town03" weather="Clear" daylight="Noon" length="406.1">
    <waypoint x="359.137" y="48.236" z="0.0" />
    <waypoint x="360.532" y="123.058" z="0.0" />
    <waypoint x="360.722" y="242.747" z="0.0" />
    <waypoint x="354.489" y="339.284" z="0.0" />
    <waypoint x="375.500" y="441.750" z="0.0" />
  </route>
  <route id="5" town="town03" weather="Clear" daylight="Noon" length="408.9">
    <waypoint x="479.027" y="140.987" z="0.0" />
    <waypoint x="498.367" y="217.925" z="0.0" />
    <waypoint x="504.363" y="218.150" z="0.0" />
    <waypoint x="534.121" y="226.276" z="0.0" />
    <waypoint x="598.250" y="240.778" z="0.0" />
    <waypoint x="585.877" y="328.048" z="0.0" />
    <waypoint x="485.718" y="309.116" z="0.0" />
  </route>
  <route id="6" town="town03" weather="Clear" daylight="Noon" length="513.7">
    <waypoint x="387.858" y="214.947" z="0.0" />
    <waypoint x="343.895" y="215.281" z="0.0" />
    <waypoint x="337.905" y="215.001" z="0.0" />
    <waypoint x="321.575" y="210.733" z="0.0" />
    <waypoint x="242.854" y="194.809" z="0.0" />
    <waypoint x="242.875" y="188.812" z="0.0" />
    <waypoint x="239.432" y="172.289" z="0.0" />
    <waypoint x="220.183" y="110.169" z="0.0" />
    <waypoint x="121.115" y="127.247" z="0.0" />
    <waypoint x="117.343" y="237.079" z="0.0" />
    <waypoint x="119.392" y="280.006" z="0.0" />
  </route>
  <route id="7" town="town03" weather="Clear" daylight="Noon" length="264.9">
    <waypoint x="244.177" y="56.851" z="0.0" />
    <waypoint x="240.970" y="41.273" z="0.0" />
    <waypoint x="222.890" y="-1.750" z="0.0" />
    <waypoint x="105.939" y="-1.750" z="0.0" />
    <waypoint x="28.971" y="-1.750" z="0.0" />
  </route>
  <route id="8" town="town03" weather="Clear" daylight="Noon" length="587.6">
    <waypoint x="565.362" y="223.950" z="0.0" />
    <waypoint x="580.731" y="228.031" z="0.0" />
    <waypoint x="598.250" y="241.405" z="0.0" />
    <waypoint x="586.306" y="328.054" z="0.0" />
    <waypoint x="479.251" y="345.382" z="0.0" />
    <waypoint x="497.657" y="441.750" z="0.0" />
    <waypoint x="601.750" y="314.500" z="0.0" />
  </route>
  <route id="9" town="town03" weather="Clear" daylight="Noon" length="419.6">
    <waypoint x="328.879" y="214.578" z="0.0" />
    <waypoint x="313.551" y="210.357" z="0.0" />
    <waypoint x="242.854" y="194.789" z="0.0" />
    <waypoint x="255.717" y="113.046" z="0.0" />
    <waypoint x="360.535" y="123.233" z="0.0" />
    <waypoint x="360.775" y="242.096" z="0.0" />
    <waypoint x="360.530" y="245.083" z="0.0" />
  </route>
  <route id="10" town="town03" weather="Clear" daylight="Noon" length="469.3">
    <waypoint x="598.250" y="301.731" z="0.0" />
    <waypoint x="598.250" y="343.669" z="0.0" />
    <waypoint x="485.432" y="422.834" z="0.0" />
    <waypoint x="498.834" y="330.302" z="0.0" />
    <waypoint x="601.750" y="314.500" z="0.0" />
  </route>
  <route id="11" town="town03" weather="Clear" daylight="Noon" length="470.1">
    <waypoint x="184.207" y="110.786" z="0.0" />
    <waypoint x="121.120" y="127.157" z="0.0" />
    <waypoint x="117.332" y="236.851" z="0.0" />
    <waypoint x="137.897" y="330.201" z="0.0" />
    <waypoint x="256.665" y="328.166" z="0.0" />
    <waypoint x="320.544" y="327.393" z="0.0" />
  </route>
  <route id="12" town="town03" weather="Clear" daylight="Noon" length="537.0">
    <waypoint x="318.227" y="111.923" z="0.0" />
    <waypoint x="363.508" y="95.518" z="0.0" />
    <waypoint x="373.658" y="1.750" z="0.0" />
    <waypoint x="598.250" y="123.534" z="0.0" />
    <waypoint x="598.250" y="163.464" z="0.0" />
  </route>
  <route id="13" town="town03" weather="Clear" daylight="Noon" length="330.6">
    <waypoint x="356.361" y="389.423" z="0.0" />
    <waypoint x="373.846" y="441.750" z="0.0" />
    <waypoint x="497.686" y="441.750" z="0.0" />
    <waypoint x="601.750" y="393.524" z="0.0" />
  </route>
  <route id="14" town="town03" weather="Clear" daylight="Noon" length="405.0">
    <waypoint x="388.860" y="211.388" z="0.0" />
    <waypoint x="343.983" y="211.782" z="0.0" />
    <waypoint x="338.004" y="211.502" z="0.0" />
    <waypoint x="306.745" y="217.046" z="0.0" />
    <waypoint x="236.071" y="236.444" z="0.0" />
    <waypoint x="236.153" y="242.429" z="0.0" />
    <waypoint x="232.881" y="258.956" z="0.0" />
    <waypoint x="221.745" y="325.190" z="0.0" />
    <waypoint x="121.284" y="342.616" z="0.0" />
    <waypoint x="120.352" y="372.529" z="0.0" />
  </route>
  <route id="15" town="town03" weather="Clear" daylight="Noon" length="577.2">
    <waypoint x="454.380" y="225.356" z="0.0" />
    <waypoint x="497.317" y="224.890" z="0.0" />
    <waypoint x="598.250" y="240.815" z="0.0" />
    <waypoint x="585.956" y="328.049" z="0.0" />
    <waypoint x="485.764" y="310.330" z="0.0" />
    <waypoint x="483.289" y="194.530" z="0.0" />
    <waypoint x="483.596" y="188.545" z="0.0" />
    <waypoint x="480.895" y="172.885" z="0.0" />
    <waypoint x="465.394" y="107.639" z="0.0" />
    <waypoint x="462.398" y="107.639" z="0.0" />
  </route>
  <route id="16" town="town03" weather="Clear" daylight="Noon" length="274.1">
    <waypoint x="240.157" y="84.317" z="0.0" />
    <waypoint x="243.949" y="68.918" z="0.0" />
    <waypoint x="257.968" y="1.750" z="0.0" />
    <waypoint x="358.503" y="13.753" z="0.0" />
    <waypoint x="359.860" y="87.493" z="0.0" />
  </route>
  <route id="17" town="town03" weather="Clear" daylight="Noon" length="450.6">
    <waypoint x="120.457" y="69.635" z="0.0" />
    <waypoint x="109.981" y="111.431" z="0.0" />
    <waypoint x="-1.750" y="123.803" z="0.0" />
    <waypoint x="20.789" y="221.068" z="0.0" />
    <waypoint x="26.781" y="220.871" z="0.0" />
    <waypoint x="58.009" y="226.848" z="0.0" />
    <waypoint x="117.360" y="237.433" z="0.0" />
    <waypoint x="120.313" y="299.309" z="0.0" />
  </route>
  <route id="18" town="town03" weather="Clear" daylight="Noon" length="242.0">
    <waypoint x="362.800" y="57.060" z="0.0" />
    <waypoint x="374.042" y="1.750" z="0.0" />
    <waypoint x="552.315" y="1.750" z="0.0" />
  </route>
  <route id="19" town="town03" weather="Clear" daylight="Noon" length="390.5">
    <waypoint x="475.129" y="404.091" z="0.0" />
    <waypoint x="478.465" y="419.630" z="0.0" />
    <waypoint x="497.932" y="441.750" z="0.0" />
    <waypoint x="601.750" y="316.357" z="0.0" />
    <waypoint x="601.750" y="197.500" z="0.0" />
  </route>
  <route id="20" town="town03" weather="Clear" daylight="Noon" length="529.8">
    <waypoint x="571.429" y="227.680" z="0.0" />
    <waypoint x="598.250" y="241.099" z="0.0" />
    <waypoint x="598.250" y="344.059" z="0.0" />
    <waypoint x="462.552" y="438.250" z="0.0" />
    <waypoint x="361.212" y="425.565" z="0.0" />
    <waypoint x="359.012" y="366.629" z="0.0" />
  </route>
  <route id="21" town="town03" weather="Clear" daylight="Noon" length="475.1">
    <waypoint x="358.996" y="40.582" z="0.0" />
    <waypoint x="347.706" y="107.893" z="0.0" />
    <waypoint x="219.958" y="110.173" z="0.0" />
    <waypoint x="121.110" y="127.336" z="0.0" />
    <waypoint x="97.160" y="208.051" z="0.0" />
    <waypoint x="30.318" y="210.249" z="0.0" />
  </route>
  <route id="22" town="town03" weather="Clear" daylight="Noon" length="469.4">
    <waypoint x="239.446" y="167.990" z="0.0" />
    <waypoint x="219.922" y="110.174" z="0.0" />
    <waypoint x="124.918" y="99.859" z="0.0" />
    <waypoint x="134.423" y="1.750" z="0.0" />
    <waypoint x="257.284" y="1.750" z="0.0" />
    <waypoint x="323.209" y="1.750" z="0.0" />
  </route>
  <route id="23" town="town03" weather="Clear" daylight="Noon" length="511.0">
    <waypoint x="120.301" y="64.712" z="0.0" />
    <waypoint x="109.864" y="111.427" z="0.0" />
    <waypoint x="-1.750" y="124.025" z="0.0" />
    <waypoint x="-1.750" y="241.025" z="0.0" />
    <waypoint x="23.000" y="441.750" z="0.0" />
  </route>
  <route id="24" town="town03" weather="Clear" daylight="Noon" length="598.0">
    <waypoint x="388.443" y="225.431" z="0.0" />
    <waypoint x="391.434" y="225.269" z="0.0" />
    <waypoint x="407.715" y="220.880" z="0.0" />
    <waypoint x="479.805" y="194.134" z="0.0" />
    <waypoint x="464.734" y="107.639" z="0.0" />
    <waypoint x="360.538" y="123.360" z="0.0" />
    <waypoint x="360.773" y="242.128" z="0.0" />
    <waypoint x="354.505" y="339.722" z="0.0" />
    <waypoint x="356.777" y="400.584" z="0.0" />
  </route>
  <route id="25" town="town03" weather="Clear" daylight="Noon" length="564.2">
    <waypoint x="542.073" y="216.068" z="0.0" />
    <waypoint x="512.357" y="207.944" z="0.0" />
    <waypoint x="483.301" y="194.304" z="0.0" />
    <waypoint x="483.608" y="188.320" z="0.0" />
    <waypoint x="480.906" y="172.661" z="0.0" />
    <waypoint x="465.180" y="107.639" z="0.0" />
    <waypoint x="363.509" y="95.553" z="0.0" />
    <waypoint x="373.665" y="1.750" z="0.0" />
    <waypoint x="558.416" y="1.750" z="0.0" />
  </route>
  <route id="26" town="town03" weather="Clear" daylight="Noon" length="434.5">
    <waypoint x="120.377" y="371.737" z="0.0" />
    <waypoint x="133.568" y="441.750" z="0.0" />
    <waypoint x="257.438" y="441.750" z="0.0" />
    <waypoint x="361.218" y="425.706" z="0.0" />
    <waypoint x="358.726" y="309.913" z="0.0" />
  </route>
  <route id="27" town="town03" weather="Clear" daylight="Noon" length="313.9">
    <waypoint x="601.750" y="408.384" z="0.0" />
    <waypoint x="601.750" y="316.418" z="0.0" />
    <waypoint x="601.750" y="199.461" z="0.0" />
    <waypoint x="601.750" y="94.500" z="0.0" />
  </route>
  <route id="28" town="town03" weather="Clear" daylight="Noon" length="488.0">
    <waypoint x="373.007" y="327.393" z="0.0" />
    <waypoint x="475.744" y="345.965" z="0.0" />
    <waypoint x="462.033" y="438.250" z="0.0" />
    <waypoint x="346.258" y="438.250" z="0.0" />
    <waypoint x="245.104" y="422.260" z="0.0" />
    <waypoint x="244.742" y="378.347" z="0.0" />
  </route>
  <route id="29" town="town03" weather="Clear" daylight="Noon" length="229.7">
    <waypoint x="515.170" y="222.060" z="0.0" />
    <waypoint x="530.529" y="226.141" z="0.0" />
    <waypoint x="598.250" y="241.091" z="0.0" />
    <waypoint x="598.250" y="343.967" z="0.0" />
    <waypoint x="598.250" y="378.924" z="0.0" />
  </route>
  <route id="30" town="town03" weather="Clear" daylight="Noon" length="436.3">
    <waypoint x="241.556" y="416.393" z="0.0" />
    <waypoint x="240.580" y="309.570" z="0.0" />
    <waypoint x="216.061" y="213.909" z="0.0" />
    <waypoint x="210.070" y="213.937" z="0.0" />
    <waypoint x="179.047" y="207.083" z="0.0" />
    <waypoint x="120.955" y="195.491" z="0.0" />
    <waypoint x="124.914" y="99.751" z="0.0" />
    <waypoint x="124.313" y="80.792" z="0.0" />
  </route>
  <route id="31" town="town03" weather="Clear" daylight="Noon" length="252.4">
    <waypoint x="122.898" y="280.059" z="0.0" />
    <waypoint x="96.691" y="215.071" z="0.0" />
    <waypoint x="90.708" y="215.267" z="0.0" />
    <waypoint x="59.525" y="209.289" z="0.0" />
    <waypoint x="1.750" y="198.543" z="0.0" />
    <waypoint x="1.750" y="130.698" z="0.0" />
  </route>
  <route id="32" town="town03" weather="Clear" daylight="Noon" length="464.6">
    <waypoint x="1.750" y="383.138" z="0.0" />
    <waypoint x="21.454" y="228.050" z="0.0" />
    <waypoint x="117.331" y="236.837" z="0.0" />
    <waypoint x="121.283" y="342.661" z="0.0" />
    <waypoint x="118.606" y="428.554" z="0.0" />
  </route>
  <route id="33" town="town03" weather="Clear" daylight="Noon" length="312.3">
    <waypoint x="78.913" y="1.750" z="0.0" />
    <waypoint x="133.787" y="1.750" z="0.0" />
    <waypoint x="257.502" y="1.750" z="0.0" />
    <waypoint x="358.515" y="14.398" z="0.0" />
    <waypoint x="358.955" y="38.339" z="0.0" />
  </route>
  <route id="34" town="town03" weather="Clear" daylight="Noon" length="245.8">
    <waypoint x="360.631" y="128.065" z="0.0" />
    <waypoint x="343.226" y="211.746" z="0.0" />
    <waypoint x="216.427" y="206.907" z="0.0" />
    <waypoint x="196.442" y="207.001" z="0.0" />
  </route>
  <route id="35" town="town03" weather="Clear" daylight="Noon" length="293.3">
    <waypoint x="575.538" y="213.825" z="0.0" />
    <waypoint x="573.546" y="213.750" z="0.0" />
    <waypoint x="557.220" y="209.633" z="0.0" />
    <waypoint x="483.295" y="194.404" z="0.0" />
    <waypoint x="483.602" y="188.430" z="0.0" />
    <waypoint x="480.899" y="172.799" z="0.0" />
    <waypoint x="464.455" y="107.639" z="0.0" />
    <waypoint x="372.739" y="107.637" z="0.0" />
  </route>
  <route id="36" town="town03" weather="Clear" daylight="Noon" length="277.9">
    <waypoint x="601.750" y="357.275" z="0.0" />
    <waypoint x="585.610" y="328.044" z="0.0" />
    <waypoint x="479.243" y="346.124" z="0.0" />
    <waypoint x="479.179" y="352.122" z="0.0" />
    <waypoint x="475.515" y="367.602" z="0.0" />
    <waypoint x="462.214" y="438.250" z="0.0" />
    <waypoint x="444.218" y="438.250" z="0.0" />
  </route>
  <route id="37" town="town03" weather="Clear" daylight="Noon" length="548.8">
    <waypoint x="84.413" y="208.471" z="0.0" />
    <waypoint x="69.020" y="212.478" z="0.0" />
    <waypoint x="-1.750" y="241.421" z="0.0" />
    <waypoint x="122.183" y="426.138" z="0.0" />
    <waypoint x="124.529" y="314.221" z="0.0" />
    <waypoint x="124.243" y="308.230" z="0.0" />
  </route>
  <route id="38" town="town03" weather="Clear" daylight="Noon" length="330.8">
    <waypoint x="38.226" y="441.750" z="0.0" />
    <waypoint x="134.181" y="441.750" z="0.0" />
    <waypoint x="241.606" y="422.548" z="0.0" />
    <waypoint x="240.553" y="307.606" z="0.0" />
  </route>
  <route id="39" town="town03" weather="Clear" daylight="Noon" length="516.3">
    <waypoint x="198.906" y="217.490" z="0.0" />
    <waypoint x="239.355" y="194.573" z="0.0" />
    <waypoint x="239.375" y="188.580" z="0.0" />
    <waypoint x="242.932" y="172.092" z="0.0" />
    <waypoint x="255.403" y="113.052" z="0.0" />
    <waypoint x="363.506" y="95.399" z="0.0" />
    <waypoint x="345.897" y="-1.750" z="0.0" />
    <waypoint x="237.927" y="17.063" z="0.0" />
    <waypoint x="237.456" y="42.028" z="0.0" />
  </route>
  <route id="40" town="town03" weather="Clear" daylight="Noon" length="307.6">
    <waypoint x="277.567" y="212.177" z="0.0" />
    <waypoint x="262.244" y="207.956" z="0.0" />
    <waypoint x="242.855" y="194.396" z="0.0" />
    <waypoint x="242.876" y="188.403" z="0.0" />
    <waypoint x="239.430" y="172.888" z="0.0" />
    <waypoint x="220.824" y="110.158" z="0.0" />
    <waypoint x="121.099" y="127.542" z="0.0" />
    <waypoint x="118.046" y="184.396" z="0.0" />
  </route>
  <route id="41" town="town03" weather="Clear" daylight="Noon" length="482.5">
    <waypoint x="1.750" y="289.344" z="0.0" />
    <waypoint x="21.309" y="228.054" z="0.0" />
    <waypoint x="27.300" y="227.857" z="0.0" />
    <waypoint x="58.067" y="219.842" z="0.0" />
    <waypoint x="120.962" y="195.352" z="0.0" />
    <waypoint x="109.677" y="111.422" z="0.0" />
    <waypoint x="-1.750" y="124.101" z="0.0" />
    <waypoint x="-1.750" y="200.033" z="0.0" />
  </route>
  <route id="42" town="town03" weather="Clear" daylight="Noon" length="366.6">
    <waypoint x="200.920" y="206.980" z="0.0" />
    <waypoint x="97.038" y="208.056" z="0.0" />
    <waypoint x="1.750" y="199.034" z="0.0" />
    <waypoint x="1.750" y="96.141" z="0.0" />
    <waypoint x="1.750" y="39.201" z="0.0" />
  </route>
  <route id="43" town="town03" weather="Clear" daylight="Noon" length="500.7">
    <waypoint x="571.974" y="-1.750" z="0.0" />
    <waypoint x="358.503" y="13.783" z="0.0" />
    <waypoint x="348.422" y="107.881" z="0.0" />
    <waypoint x="243.462" y="94.657" z="0.0" />
    <waypoint x="244.576" y="35.697" z="0.0" />
  </route>
  <route id="44" town="town03" weather="Clear" daylight="Noon" length="404.4">
    <waypoint x="340.114" y="-1.750" z="0.0" />
    <waypoint x="237.913" y="17.838" z="0.0" />
    <waypoint x="236.082" y="128.671" z="0.0" />
    <waypoint x="258.815" y="218.307" z="0.0" />
    <waypoint x="333.631" y="221.809" z="0.0" />
  </route>
  <route id="45" town="town03" weather="Clear" daylight="Noon" length="352.9">
    <waypoint x="156.456" y="221.188" z="0.0" />
    <waypoint x="258.425" y="221.792" z="0.0" />
    <waypoint x="264.417" y="222.073" z="0.0" />
    <waypoint x="279.755" y="226.295" z="0.0" />
    <waypoint x="360.735" y="242.594" z="0.0" />
    <waypoint x="369.903" y="327.317" z="0.0" />
    <waypoint x="413.881" y="328.397" z="0.0" />
  </route>
  <route id="46" town="town03" weather="Clear" daylight="Noon" length="403.8">
    <waypoint x="274.585" y="327.949" z="0.0" />
    <waypoint x="358.618" y="311.234" z="0.0" />
    <waypoint x="343.232" y="218.754" z="0.0" />
    <waypoint x="216.404" y="213.908" z="0.0" />
    <waypoint x="139.447" y="214.268" z="0.0" />
  </route>
  <route id="47" town="town03" weather="Clear" daylight="Noon" length="365.6">
    <waypoint x="123.407" y="386.851" z="0.0" />
    <waypoint x="124.564" y="314.955" z="0.0" />
    <waypoint x="120.972" y="195.180" z="0.0" />
    <waypoint x="124.903" y="99.387" z="0.0" />
    <waypoint x="122.433" y="21.508" z="0.0" />
  </route>
  <route id="48" town="town03" weather="Clear" daylight="Noon" length="226.0">
    <waypoint x="503.027" y="221.603" z="0.0" />
    <waypoint x="504.022" y="221.640" z="0.0" />
    <waypoint x="519.330" y="225.719" z="0.0" />
    <waypoint x="598.250" y="240.594" z="0.0" />
    <waypoint x="598.250" y="344.137" z="0.0" />
    <waypoint x="598.250" y="363.054" z="0.0" />
  </route>
  <route id="49" town="town03" weather="Clear" daylight="Noon" length="558.1">
    <waypoint x="196.890" y="-1.750" z="0.0" />
    <waypoint x="118.690" y="13.916" z="0.0" />
    <waypoint x="137.389" y="115.089" z="0.0" />
    <waypoint x="255.186" y="113.055" z="0.0" />
    <waypoint x="363.511" y="95.657" z="0.0" />
    <waypoint x="373.540" y="1.750" z="0.0" />
    <waypoint x="392.510" y="1.750" z="0.0" />
  </route>
</routes>
