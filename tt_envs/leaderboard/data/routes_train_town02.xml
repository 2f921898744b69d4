<?xml version='1.0' encoding='utf-8'?>
<routes suite="train_town02" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="0" town="town02" weather="Clear" daylight="Noon" length="211.1">
    <waypoint x="-5.250" y="23.866" z="0.0" />
    <waypoint x="-5.250" y="102.528" z="0.0" />
    <waypoint x="-5.250" y="187.165" z="0.0" />
    <waypoint x="-5.250" y="234.960" z="0.0" />
  </route>
  <route id="1" town="town02" weather="Clear" daylight="Noon" length="342.0">
    <waypoint x="5.250" y="401.299" z="0.0" />
    <waypoint x="5.250" y="322.309" z="0.0" />
    <waypoint x="5.250" y="237.320" z="0.0" />
    <waypoint x="5.250" y="152.331" z="0.0" />
    <waypoint x="5.250" y="67.342" z="0.0" />
    <waypoint x="5.250" y="59.343" z="0.0" />
  </route>
  <route id="2" town="town02" weather="Clear" daylight="Noon" length="477.0">
    <waypoint x="341.750" y="131.316" z="0.0" />
    <waypoint x="345.250" y="115.827" z="0.0" />
    <waypoint x="357.365" y="90.250" z="0.0" />
    <waypoint x="442.193" y="90.250" z="0.0" />
    <waypoint x="448.181" y="90.250" z="0.0" />
    <waypoint x="464.668" y="86.750" z="0.0" />
    <waypoint x="511.750" y="67.192" z="0.0" />
    <waypoint x="407.550" y="-1.750" z="0.0" />
    <waypoint x="338.250" y="17.545" z="0.0" />
    <waypoint x="338.250" y="30.519" z="0.0" />
  </route>
  <route id="3" town="town02" weather="Clear" daylight="Noon" length="531.7">
    <waypoint x="27.934" y="419.750" z="0.0" />
    <waypoint x="17.263" y="345.250" z="0.0" />
    <waypoint x="23.261" y="345.250" z="0.0" />
    <waypoint x="39.776" y="341.750" z="0.0" />
    <waypoint x="86.750" y="322.986" z="0.0" />
    <waypoint x="86.750" y="237.019" z="0.0" />
    <waypoint x="86.750" y="152.051" z="0.0" />
    <waypoint x="86.750" y="67.084" z="0.0" />
    <waypoint x="86.750" y="61.086" z="0.0" />
    <waypoint x="90.250" y="45.571" z="0.0" />
    <waypoint x="102.672" y="5.250" z="0.0" />
    <waypoint x="125.663" y="5.250" z="0.0" />
  </route>
  <route id="4" town="town02" weather="Clear" daylight="Noon" length="478.1">
    <waypoint x="38.561" y="423.250" z="0.0" />
    <waypoint x="1.750" y="397.186" z="0.0" />
    <waypoint x="5.250" y="381.694" z="0.0" />
    <waypoint x="17.486" y="345.250" z="0.0" />
    <waypoint x="23.475" y="345.250" z="0.0" />
    <waypoint x="39.966" y="341.750" z="0.0" />
    <waypoint x="86.750" y="322.880" z="0.0" />
    <waypoint x="67.766" y="253.250" z="0.0" />
    <waypoint x="61.777" y="253.250" z="0.0" />
    <waypoint x="45.287" y="249.750" z="0.0" />
    <waypoint x="5.250" y="237.114" z="0.0" />
    <waypoint x="5.250" y="152.267" z="0.0" />
    <waypoint x="5.250" y="111.341" z="0.0" />
  </route>
  <route id="5" town="town02" weather="Clear" daylight="Noon" length="428.5">
    <waypoint x="370.102" y="83.250" z="0.0" />
    <waypoint x="338.250" y="102.111" z="0.0" />
    <waypoint x="338.250" y="187.019" z="0.0" />
    <waypoint x="338.250" y="193.013" z="0.0" />
    <waypoint x="334.750" y="209.516" z="0.0" />
    <waypoint x="322.276" y="249.750" z="0.0" />
    <waypoint x="260.250" y="237.092" z="0.0" />
    <waypoint x="260.250" y="152.183" z="0.0" />
    <waypoint x="274.000" y="90.250" z="0.0" />
  </route>
  <route id="6" town="town02" weather="Clear" daylight="Noon" length="388.1">
    <waypoint x="465.677" y="249.750" z="0.0" />
    <waypoint x="407.797" y="249.750" z="0.0" />
    <waypoint x="322.973" y="249.750" z="0.0" />
    <waypoint x="316.986" y="249.750" z="0.0" />
    <waypoint x="300.500" y="253.250" z="0.0" />
    <waypoint x="253.250" y="272.637" z="0.0" />
    <waypoint x="253.250" y="278.624" z="0.0" />
    <waypoint x="249.750" y="294.112" z="0.0" />
    <waypoint x="237.728" y="334.750" z="0.0" />
    <waypoint x="175.250" y="322.614" z="0.0" />
    <waypoint x="175.250" y="301.658" z="0.0" />
  </route>
  <route id="7" town="town02" weather="Clear" daylight="Noon" length="353.9">
    <waypoint x="42.036" y="164.750" z="0.0" />
    <waypoint x="26.520" y="168.250" z="0.0" />
    <waypoint x="-1.750" y="187.726" z="0.0" />
    <waypoint x="-1.750" y="272.696" z="0.0" />
    <waypoint x="-1.750" y="357.667" z="0.0" />
    <waypoint x="64.598" y="426.750" z="0.0" />
  </route>
  <route id="8" town="town02" weather="Clear" daylight="Noon" length="362.8">
    <waypoint x="34.091" y="423.250" z="0.0" />
    <waypoint x="1.750" y="322.688" z="0.0" />
    <waypoint x="1.750" y="316.692" z="0.0" />
    <waypoint x="5.250" y="300.180" z="0.0" />
    <waypoint x="17.053" y="260.250" z="0.0" />
    <waypoint x="23.050" y="260.250" z="0.0" />
    <waypoint x="39.561" y="256.750" z="0.0" />
    <waypoint x="86.750" y="237.213" z="0.0" />
    <waypoint x="66.000" y="168.250" z="0.0" />
  </route>
  <route id="9" town="town02" weather="Clear" daylight="Noon" length="381.1">
    <waypoint x="256.750" y="38.126" z="0.0" />
    <waypoint x="237.987" y="-1.750" z="0.0" />
    <waypoint x="168.250" y="17.084" z="0.0" />
    <waypoint x="187.154" y="86.750" z="0.0" />
    <waypoint x="193.140" y="86.750" z="0.0" />
    <waypoint x="209.622" y="90.250" z="0.0" />
    <waypoint x="249.750" y="102.769" z="0.0" />
    <waypoint x="249.750" y="187.571" z="0.0" />
    <waypoint x="249.750" y="196.550" z="0.0" />
  </route>
  <route id="10" town="town02" weather="Clear" daylight="Noon" length="325.2">
    <waypoint x="315.391" y="256.750" z="0.0" />
    <waypoint x="341.750" y="237.436" z="0.0" />
    <waypoint x="341.750" y="152.628" z="0.0" />
    <waypoint x="322.552" y="83.250" z="0.0" />
    <waypoint x="253.250" y="102.524" z="0.0" />
    <waypoint x="253.250" y="140.438" z="0.0" />
  </route>
  <route id="11" town="town02" weather="Clear" daylight="Noon" length="438.0">
    <waypoint x="515.250" y="135.564" z="0.0" />
    <waypoint x="511.750" y="120.077" z="0.0" />
    <waypoint x="492.923" y="83.250" z="0.0" />
    <waypoint x="407.110" y="83.250" z="0.0" />
    <waypoint x="338.250" y="102.972" z="0.0" />
    <waypoint x="357.056" y="171.750" z="0.0" />
    <waypoint x="426.750" y="152.862" z="0.0" />
    <waypoint x="426.750" y="109.955" z="0.0" />
  </route>
  <route id="12" town="town02" weather="Clear" daylight="Noon" length="235.4">
    <waypoint x="515.250" y="219.214" z="0.0" />
    <waypoint x="515.250" y="152.376" z="0.0" />
    <waypoint x="515.250" y="146.390" z="0.0" />
    <waypoint x="511.750" y="130.907" z="0.0" />
    <waypoint x="492.791" y="83.250" z="0.0" />
    <waypoint x="406.000" y="83.250" z="0.0" />
  </route>
  <route id="13" town="town02" weather="Clear" daylight="Noon" length="267.9">
    <waypoint x="111.369" y="334.750" z="0.0" />
    <waypoint x="83.250" y="357.306" z="0.0" />
    <waypoint x="83.250" y="363.304" z="0.0" />
    <waypoint x="79.750" y="379.821" z="0.0" />
    <waypoint x="67.932" y="419.750" z="0.0" />
    <waypoint x="5.250" y="321.000" z="0.0" />
  </route>
  <route id="14" town="town02" weather="Clear" daylight="Noon" length="247.8">
    <waypoint x="26.247" y="430.250" z="0.0" />
    <waypoint x="102.171" y="430.250" z="0.0" />
    <waypoint x="187.087" y="430.250" z="0.0" />
    <waypoint x="274.000" y="430.250" z="0.0" />
  </route>
  <route id="15" town="town02" weather="Clear" daylight="Noon" length="412.0">
    <waypoint x="394.719" y="83.250" z="0.0" />
    <waypoint x="338.250" y="102.377" z="0.0" />
    <waypoint x="338.250" y="187.175" z="0.0" />
    <waypoint x="357.240" y="256.750" z="0.0" />
    <waypoint x="426.750" y="237.695" z="0.0" />
    <waypoint x="426.750" y="231.709" z="0.0" />
    <waypoint x="430.250" y="215.228" z="0.0" />
    <waypoint x="442.916" y="175.250" z="0.0" />
    <waypoint x="465.861" y="175.250" z="0.0" />
  </route>
  <route id="16" town="town02" weather="Clear" daylight="Noon" length="292.4">
    <waypoint x="48.268" y="341.750" z="0.0" />
    <waypoint x="102.158" y="341.750" z="0.0" />
    <waypoint x="171.750" y="322.749" z="0.0" />
    <waypoint x="171.750" y="316.761" z="0.0" />
    <waypoint x="175.250" y="300.275" z="0.0" />
    <waypoint x="187.886" y="260.250" z="0.0" />
    <waypoint x="193.874" y="260.250" z="0.0" />
    <waypoint x="209.362" y="256.750" z="0.0" />
    <waypoint x="256.750" y="237.500" z="0.0" />
    <waypoint x="256.750" y="234.506" z="0.0" />
  </route>
  <route id="17" town="town02" weather="Clear" daylight="Noon" length="278.0">
    <waypoint x="385.672" y="423.250" z="0.0" />
    <waypoint x="370.208" y="419.750" z="0.0" />
    <waypoint x="345.250" y="407.069" z="0.0" />
    <waypoint x="357.938" y="345.250" z="0.0" />
    <waypoint x="363.917" y="345.250" z="0.0" />
    <waypoint x="379.381" y="341.750" z="0.0" />
    <waypoint x="426.750" y="322.573" z="0.0" />
    <waypoint x="426.750" y="316.594" z="0.0" />
    <waypoint x="430.250" y="300.134" z="0.0" />
    <waypoint x="442.952" y="260.250" z="0.0" />
    <waypoint x="446.938" y="260.250" z="0.0" />
  </route>
  <route id="18" town="town02" weather="Clear" daylight="Noon" length="512.6">
    <waypoint x="279.170" y="260.250" z="0.0" />
    <waypoint x="294.680" y="256.750" z="0.0" />
    <waypoint x="341.750" y="237.101" z="0.0" />
    <waypoint x="322.896" y="168.250" z="0.0" />
    <waypoint x="253.250" y="187.307" z="0.0" />
    <waypoint x="253.250" y="272.249" z="0.0" />
    <waypoint x="253.250" y="357.190" z="0.0" />
    <waypoint x="272.393" y="426.750" z="0.0" />
    <waypoint x="294.378" y="426.750" z="0.0" />
  </route>
  <route id="19" town="town02" weather="Clear" daylight="Noon" length="409.2">
    <waypoint x="374.814" y="341.750" z="0.0" />
    <waypoint x="426.750" y="322.042" z="0.0" />
    <waypoint x="407.927" y="253.250" z="0.0" />
    <waypoint x="401.938" y="253.250" z="0.0" />
    <waypoint x="385.447" y="249.750" z="0.0" />
    <waypoint x="345.250" y="237.274" z="0.0" />
    <waypoint x="345.250" y="231.285" z="0.0" />
    <waypoint x="341.750" y="215.793" z="0.0" />
    <waypoint x="322.640" y="168.250" z="0.0" />
    <waypoint x="253.250" y="187.473" z="0.0" />
    <waypoint x="253.250" y="215.423" z="0.0" />
  </route>
  <route id="20" town="town02" weather="Clear" daylight="Noon" length="488.2">
    <waypoint x="504.750" y="52.343" z="0.0" />
    <waypoint x="492.453" y="79.750" z="0.0" />
    <waypoint x="407.587" y="79.750" z="0.0" />
    <waypoint x="401.597" y="79.750" z="0.0" />
    <waypoint x="385.102" y="83.250" z="0.0" />
    <waypoint x="338.250" y="102.065" z="0.0" />
    <waypoint x="357.197" y="171.750" z="0.0" />
    <waypoint x="363.187" y="171.750" z="0.0" />
    <waypoint x="379.682" y="175.250" z="0.0" />
    <waypoint x="419.750" y="187.865" z="0.0" />
    <waypoint x="419.750" y="272.731" z="0.0" />
    <waypoint x="419.750" y="319.657" z="0.0" />
  </route>
  <route id="21" town="town02" weather="Clear" daylight="Noon" length="320.8">
    <waypoint x="313.887" y="164.750" z="0.0" />
    <waypoint x="260.250" y="152.650" z="0.0" />
    <waypoint x="260.250" y="146.652" z="0.0" />
    <waypoint x="256.750" y="130.137" z="0.0" />
    <waypoint x="237.899" y="83.250" z="0.0" />
    <waypoint x="231.901" y="83.250" z="0.0" />
    <waypoint x="215.386" y="79.750" z="0.0" />
    <waypoint x="175.250" y="67.144" z="0.0" />
    <waypoint x="187.090" y="5.250" z="0.0" />
    <waypoint x="222.077" y="5.250" z="0.0" />
  </route>
  <route id="22" town="town02" weather="Clear" daylight="Noon" length="402.0">
    <waypoint x="423.250" y="299.089" z="0.0" />
    <waypoint x="423.250" y="357.950" z="0.0" />
    <waypoint x="442.019" y="426.750" z="0.0" />
    <waypoint x="511.750" y="322.396" z="0.0" />
    <waypoint x="492.329" y="253.250" z="0.0" />
    <waypoint x="477.365" y="253.250" z="0.0" />
  </route>
  <route id="23" town="town02" weather="Clear" daylight="Noon" length="222.9">
    <waypoint x="338.250" y="191.186" z="0.0" />
    <waypoint x="338.250" y="193.186" z="0.0" />
    <waypoint x="334.750" y="209.705" z="0.0" />
    <waypoint x="322.040" y="249.750" z="0.0" />
    <waypoint x="260.250" y="237.788" z="0.0" />
    <waypoint x="272.464" y="175.250" z="0.0" />
    <waypoint x="286.462" y="175.250" z="0.0" />
  </route>
  <route id="24" town="town02" weather="Clear" daylight="Noon" length="382.9">
    <waypoint x="224.514" y="426.750" z="0.0" />
    <waypoint x="272.509" y="426.750" z="0.0" />
    <waypoint x="357.501" y="426.750" z="0.0" />
    <waypoint x="426.750" y="407.245" z="0.0" />
    <waypoint x="426.750" y="322.253" z="0.0" />
    <waypoint x="406.000" y="253.250" z="0.0" />
  </route>
  <route id="25" town="town02" weather="Clear" daylight="Noon" length="377.8">
    <waypoint x="79.750" y="275.595" z="0.0" />
    <waypoint x="67.173" y="334.750" z="0.0" />
    <waypoint x="5.250" y="322.941" z="0.0" />
    <waypoint x="5.250" y="237.977" z="0.0" />
    <waypoint x="17.254" y="175.250" z="0.0" />
    <waypoint x="23.251" y="175.250" z="0.0" />
    <waypoint x="39.765" y="171.750" z="0.0" />
    <waypoint x="86.750" y="151.000" z="0.0" />
  </route>
  <route id="26" town="town02" weather="Clear" daylight="Noon" length="581.9">
    <waypoint x="450.139" y="5.250" z="0.0" />
    <waypoint x="504.750" y="102.106" z="0.0" />
    <waypoint x="504.750" y="187.102" z="0.0" />
    <waypoint x="492.641" y="249.750" z="0.0" />
    <waypoint x="430.250" y="237.383" z="0.0" />
    <waypoint x="430.250" y="152.388" z="0.0" />
    <waypoint x="442.870" y="90.250" z="0.0" />
    <waypoint x="495.867" y="90.250" z="0.0" />
  </route>
  <route id="27" town="town02" weather="Clear" daylight="Noon" length="270.1">
    <waypoint x="471.503" y="338.250" z="0.0" />
    <waypoint x="456.035" y="334.750" z="0.0" />
    <waypoint x="430.250" y="322.889" z="0.0" />
    <waypoint x="430.250" y="237.178" z="0.0" />
    <waypoint x="430.250" y="231.198" z="0.0" />
    <waypoint x="426.750" y="215.730" z="0.0" />
    <waypoint x="407.671" y="168.250" z="0.0" />
    <waypoint x="354.849" y="168.250" z="0.0" />
  </route>
  <route id="28" town="town02" weather="Clear" daylight="Noon" length="312.6">
    <waypoint x="474.931" y="423.250" z="0.0" />
    <waypoint x="407.008" y="423.250" z="0.0" />
    <waypoint x="401.014" y="423.250" z="0.0" />
    <waypoint x="385.511" y="419.750" z="0.0" />
    <waypoint x="345.250" y="407.306" z="0.0" />
    <waypoint x="357.875" y="345.250" z="0.0" />
    <waypoint x="419.750" y="357.056" z="0.0" />
    <waypoint x="419.750" y="390.019" z="0.0" />
  </route>
  <route id="29" town="town02" weather="Clear" daylight="Noon" length="456.9">
    <waypoint x="231.584" y="423.250" z="0.0" />
    <waypoint x="215.063" y="419.750" z="0.0" />
    <waypoint x="175.250" y="407.805" z="0.0" />
    <waypoint x="175.250" y="401.806" z="0.0" />
    <waypoint x="171.750" y="385.285" z="0.0" />
    <waypoint x="152.028" y="338.250" z="0.0" />
    <waypoint x="83.250" y="357.227" z="0.0" />
    <waypoint x="83.250" y="363.227" z="0.0" />
    <waypoint x="79.750" y="379.747" z="0.0" />
    <waypoint x="67.995" y="419.750" z="0.0" />
    <waypoint x="5.250" y="320.030" z="0.0" />
  </route>
  <route id="30" town="town02" weather="Clear" daylight="Noon" length="284.2">
    <waypoint x="284.705" y="90.250" z="0.0" />
    <waypoint x="300.182" y="86.750" z="0.0" />
    <waypoint x="341.750" y="67.707" z="0.0" />
    <waypoint x="341.750" y="61.724" z="0.0" />
    <waypoint x="345.250" y="45.250" z="0.0" />
    <waypoint x="357.875" y="5.250" z="0.0" />
    <waypoint x="419.750" y="17.939" z="0.0" />
    <waypoint x="406.000" y="79.750" z="0.0" />
  </route>
  <route id="31" town="town02" weather="Clear" daylight="Noon" length="246.6">
    <waypoint x="260.250" y="60.422" z="0.0" />
    <waypoint x="256.750" y="44.924" z="0.0" />
    <waypoint x="237.749" y="-1.750" z="0.0" />
    <waypoint x="152.873" y="-1.750" z="0.0" />
    <waypoint x="66.000" y="-1.750" z="0.0" />
  </route>
  <route id="32" town="town02" weather="Clear" daylight="Noon" length="200.5">
    <waypoint x="508.250" y="109.556" z="0.0" />
    <waypoint x="508.250" y="187.374" z="0.0" />
    <waypoint x="508.250" y="193.360" z="0.0" />
    <waypoint x="504.750" y="209.842" z="0.0" />
    <waypoint x="492.012" y="249.750" z="0.0" />
    <waypoint x="441.131" y="249.750" z="0.0" />
  </route>
  <route id="33" town="town02" weather="Clear" daylight="Noon" length="321.8">
    <waypoint x="334.750" y="46.965" z="0.0" />
    <waypoint x="338.250" y="62.477" z="0.0" />
    <waypoint x="357.718" y="86.750" z="0.0" />
    <waypoint x="363.715" y="86.750" z="0.0" />
    <waypoint x="379.227" y="90.250" z="0.0" />
    <waypoint x="419.750" y="102.461" z="0.0" />
    <waypoint x="419.750" y="108.458" z="0.0" />
    <waypoint x="423.250" y="124.970" z="0.0" />
    <waypoint x="442.199" y="171.750" z="0.0" />
    <waypoint x="448.195" y="171.750" z="0.0" />
    <waypoint x="464.707" y="175.250" z="0.0" />
    <waypoint x="504.750" y="187.942" z="0.0" />
    <waypoint x="504.750" y="231.918" z="0.0" />
  </route>
  <route id="34" town="town02" weather="Clear" daylight="Noon" length="334.7">
    <waypoint x="83.250" y="285.129" z="0.0" />
    <waypoint x="79.750" y="300.639" z="0.0" />
    <waypoint x="67.129" y="334.750" z="0.0" />
    <waypoint x="61.134" y="334.750" z="0.0" />
    <waypoint x="45.623" y="338.250" z="0.0" />
    <waypoint x="-1.750" y="357.596" z="0.0" />
    <waypoint x="86.750" y="407.280" z="0.0" />
    <waypoint x="86.750" y="375.302" z="0.0" />
  </route>
  <route id="35" town="town02" weather="Clear" daylight="Noon" length="493.3">
    <waypoint x="360.948" y="168.250" z="0.0" />
    <waypoint x="322.995" y="168.250" z="0.0" />
    <waypoint x="316.004" y="168.250" z="0.0" />
    <waypoint x="300.503" y="164.750" z="0.0" />
    <waypoint x="260.250" y="152.303" z="0.0" />
    <waypoint x="272.869" y="90.250" z="0.0" />
    <waypoint x="357.763" y="90.250" z="0.0" />
    <waypoint x="442.657" y="90.250" z="0.0" />
    <waypoint x="504.750" y="102.829" z="0.0" />
    <waypoint x="491.000" y="164.750" z="0.0" />
  </route>
  <route id="36" town="town02" weather="Clear" daylight="Noon" length="305.4">
    <waypoint x="171.750" y="22.895" z="0.0" />
    <waypoint x="187.542" y="5.250" z="0.0" />
    <waypoint x="272.391" y="5.250" z="0.0" />
    <waypoint x="334.750" y="17.526" z="0.0" />
    <waypoint x="322.340" y="79.750" z="0.0" />
    <waypoint x="270.432" y="79.750" z="0.0" />
  </route>
  <route id="37" town="town02" weather="Clear" daylight="Noon" length="507.4">
    <waypoint x="426.750" y="126.750" z="0.0" />
    <waypoint x="426.750" y="67.819" z="0.0" />
    <waypoint x="407.655" y="-1.750" z="0.0" />
    <waypoint x="322.755" y="-1.750" z="0.0" />
    <waypoint x="253.250" y="17.410" z="0.0" />
    <waypoint x="253.250" y="102.310" z="0.0" />
    <waypoint x="272.474" y="171.750" z="0.0" />
    <waypoint x="305.435" y="171.750" z="0.0" />
  </route>
  <route id="38" town="town02" weather="Clear" daylight="Noon" length="443.0">
    <waypoint x="86.750" y="214.226" z="0.0" />
    <waypoint x="86.750" y="152.358" z="0.0" />
    <waypoint x="67.272" y="83.250" z="0.0" />
    <waypoint x="61.285" y="83.250" z="0.0" />
    <waypoint x="45.798" y="79.750" z="0.0" />
    <waypoint x="5.250" y="67.641" z="0.0" />
    <waypoint x="79.750" y="17.295" z="0.0" />
    <waypoint x="79.750" y="102.114" z="0.0" />
    <waypoint x="79.750" y="106.105" z="0.0" />
  </route>
  <route id="39" town="town02" weather="Clear" daylight="Noon" length="286.0">
    <waypoint x="62.732" y="83.250" z="0.0" />
    <waypoint x="-1.750" y="102.270" z="0.0" />
    <waypoint x="-1.750" y="187.982" z="0.0" />
    <waypoint x="-1.750" y="272.697" z="0.0" />
    <waypoint x="-1.750" y="311.566" z="0.0" />
  </route>
  <route id="40" town="town02" weather="Clear" daylight="Noon" length="313.6">
    <waypoint x="345.250" y="231.871" z="0.0" />
    <waypoint x="357.319" y="175.250" z="0.0" />
    <waypoint x="363.313" y="175.250" z="0.0" />
    <waypoint x="379.815" y="171.750" z="0.0" />
    <waypoint x="426.750" y="152.989" z="0.0" />
    <waypoint x="426.750" y="146.995" z="0.0" />
    <waypoint x="430.250" y="130.493" z="0.0" />
    <waypoint x="442.714" y="90.250" z="0.0" />
    <waypoint x="448.708" y="90.250" z="0.0" />
    <waypoint x="464.212" y="86.750" z="0.0" />
    <waypoint x="511.750" y="67.593" z="0.0" />
    <waypoint x="511.750" y="54.608" z="0.0" />
  </route>
  <route id="41" town="town02" weather="Clear" daylight="Noon" length="445.4">
    <waypoint x="345.250" y="115.457" z="0.0" />
    <waypoint x="357.765" y="90.250" z="0.0" />
    <waypoint x="363.758" y="90.250" z="0.0" />
    <waypoint x="379.261" y="86.750" z="0.0" />
    <waypoint x="426.750" y="67.547" z="0.0" />
    <waypoint x="426.750" y="61.554" z="0.0" />
    <waypoint x="430.250" y="45.052" z="0.0" />
    <waypoint x="442.154" y="5.250" z="0.0" />
    <waypoint x="492.771" y="79.750" z="0.0" />
    <waypoint x="486.778" y="79.750" z="0.0" />
    <waypoint x="470.277" y="83.250" z="0.0" />
    <waypoint x="423.250" y="102.915" z="0.0" />
    <waypoint x="423.250" y="138.874" z="0.0" />
  </route>
  <route id="42" town="town02" weather="Clear" daylight="Noon" length="558.5">
    <waypoint x="114.949" y="5.250" z="0.0" />
    <waypoint x="164.750" y="17.158" z="0.0" />
    <waypoint x="164.750" y="23.152" z="0.0" />
    <waypoint x="168.250" y="39.658" z="0.0" />
    <waypoint x="187.865" y="86.750" z="0.0" />
    <waypoint x="256.750" y="67.948" z="0.0" />
    <waypoint x="237.761" y="-1.750" z="0.0" />
    <waypoint x="152.838" y="-1.750" z="0.0" />
    <waypoint x="83.250" y="17.348" z="0.0" />
    <waypoint x="102.535" y="86.750" z="0.0" />
    <waypoint x="108.529" y="86.750" z="0.0" />
  </route>
  <route id="43" town="town02" weather="Clear" daylight="Noon" length="299.8">
    <waypoint x="423.250" y="303.734" z="0.0" />
    <waypoint x="442.972" y="341.750" z="0.0" />
    <waypoint x="448.969" y="341.750" z="0.0" />
    <waypoint x="464.483" y="345.250" z="0.0" />
    <waypoint x="504.750" y="357.722" z="0.0" />
    <waypoint x="407.372" y="419.750" z="0.0" />
    <waypoint x="383.383" y="419.750" z="0.0" />
  </route>
  <route id="44" town="town02" weather="Clear" daylight="Noon" length="588.8">
    <waypoint x="31.088" y="249.750" z="0.0" />
    <waypoint x="15.571" y="253.250" z="0.0" />
    <waypoint x="-1.750" y="272.680" z="0.0" />
    <waypoint x="-1.750" y="357.654" z="0.0" />
    <waypoint x="86.750" y="407.159" z="0.0" />
    <waypoint x="67.923" y="338.250" z="0.0" />
    <waypoint x="61.924" y="338.250" z="0.0" />
    <waypoint x="45.408" y="334.750" z="0.0" />
    <waypoint x="5.250" y="322.162" z="0.0" />
    <waypoint x="17.077" y="260.250" z="0.0" />
    <waypoint x="79.750" y="274.316" z="0.0" />
  </route>
  <route id="45" town="town02" weather="Clear" daylight="Noon" length="220.8">
    <waypoint x="83.250" y="53.443" z="0.0" />
    <waypoint x="83.250" y="102.394" z="0.0" />
    <waypoint x="83.250" y="187.309" z="0.0" />
    <waypoint x="83.250" y="274.222" z="0.0" />
  </route>
  <route id="46" town="town02" weather="Clear" daylight="Noon" length="275.3">
    <waypoint x="313.468" y="90.250" z="0.0" />
    <waypoint x="334.750" y="102.660" z="0.0" />
    <waypoint x="334.750" y="108.647" z="0.0" />
    <waypoint x="338.250" y="124.131" z="0.0" />
    <waypoint x="357.254" y="171.750" z="0.0" />
    <waypoint x="363.240" y="171.750" z="0.0" />
    <waypoint x="379.723" y="175.250" z="0.0" />
    <waypoint x="419.750" y="187.871" z="0.0" />
    <waypoint x="419.750" y="272.676" z="0.0" />
    <waypoint x="419.750" y="279.660" z="0.0" />
  </route>
  <route id="47" town="town02" weather="Clear" daylight="Noon" length="422.4">
    <waypoint x="511.750" y="211.672" z="0.0" />
    <waypoint x="511.750" y="152.745" z="0.0" />
    <waypoint x="492.586" y="83.250" z="0.0" />
    <waypoint x="423.250" y="102.572" z="0.0" />
    <waypoint x="423.250" y="187.467" z="0.0" />
    <waypoint x="423.250" y="193.459" z="0.0" />
    <waypoint x="419.750" y="209.959" z="0.0" />
    <waypoint x="407.839" y="249.750" z="0.0" />
    <waypoint x="363.894" y="249.750" z="0.0" />
  </route>
  <route id="48" town="town02" weather="Clear" daylight="Noon" length="515.4">
    <waypoint x="419.750" y="390.221" z="0.0" />
    <waypoint x="407.560" y="419.750" z="0.0" />
    <waypoint x="322.654" y="419.750" z="0.0" />
    <waypoint x="237.747" y="419.750" z="0.0" />
    <waypoint x="175.250" y="407.564" z="0.0" />
    <waypoint x="175.250" y="401.571" z="0.0" />
    <waypoint x="171.750" y="385.068" z="0.0" />
    <waypoint x="152.872" y="338.250" z="0.0" />
    <waypoint x="83.250" y="357.298" z="0.0" />
    <waypoint x="83.250" y="363.291" z="0.0" />
    <waypoint x="79.750" y="379.794" z="0.0" />
    <waypoint x="66.000" y="419.750" z="0.0" />
  </route>
  <route id="49" town="town02" weather="Clear" daylight="Noon" length="483.8">
    <waypoint x="60.100" y="253.250" z="0.0" />
    <waypoint x="-1.750" y="272.129" z="0.0" />
    <waypoint x="17.356" y="341.750" z="0.0" />
    <waypoint x="102.320" y="341.750" z="0.0" />
    <waypoint x="187.284" y="341.750" z="0.0" />
    <waypoint x="272.248" y="341.750" z="0.0" />
    <waypoint x="278.246" y="341.750" z="0.0" />
    <waypoint x="294.760" y="345.250" z="0.0" />
    <waypoint x="334.750" y="359.000" z="0.0" />
  </route>
</routes>
