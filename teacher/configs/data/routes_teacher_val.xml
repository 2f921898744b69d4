<?xml version='1.0' encoding='utf-8'?>
<routes suite="teacher_val" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="town01_48" town="town01" weather="Clear" daylight="Noon" length="472.0">
    <waypoint x="69.980" y="398.250" z="0.0" />
    <waypoint x="1.750" y="285.862" z="0.0" />
    <waypoint x="1.750" y="186.067" z="0.0" />
    <waypoint x="1.750" y="86.272" z="0.0" />
    <waypoint x="23.000" y="1.750" z="0.0" />
  </route>
  <route id="town01_49" town="town01" weather="Clear" daylight="Noon" length="368.7">
    <waypoint x="354.393" y="-1.750" z="0.0" />
    <waypoint x="328.459" y="14.423" z="0.0" />
    <waypoint x="317.417" y="97.761" z="0.0" />
    <waypoint x="224.988" y="83.609" z="0.0" />
    <waypoint x="206.216" y="-1.750" z="0.0" />
    <waypoint x="163.251" y="-1.750" z="0.0" />
  </route>
  <route id="town03_48" town="town03" weather="Clear" daylight="Noon" length="226.0">
    <waypoint x="503.027" y="221.603" z="0.0" />
    <waypoint x="504.022" y="221.640" z="0.0" />
    <waypoint x="519.330" y="225.719" z="0.0" />
    <waypoint x="598.250" y="240.594" z="0.0" />
    <waypoint x="598.250" y="344.137" z="0.0" />
    <waypoint x="598.250" y="363.054" z="0.0" />
  </route>
  <route id="town03_49" town="town03" weather="Clear" daylight="Noon" length="558.1">
    <waypoint x="196.890" y="-1.750" z="0.0" />
    <waypoint x="118.690" y="13.916" z="0.0" />
    <waypoint x="137.389" y="115.089" z="0.0" />
    <waypoint x="255.186" y="113.055" z="0.0" />
    <waypoint x="363.511" y="95.657" z="0.0" />
    <waypoint x="373.540" y="1.750" z="0.0" />
    <waypoint x="392.510" y="1.750" z="0.0" />
  </route>
  <route id="town04_48" town="town04" weather="Clear" daylight="Noon" length="314.1">
    <waypoint x="428.750" y="295.408" z="0.0" />
    <waypoint x="421.750" y="264.457" z="0.0" />
    <waypoint x="397.500" y="-1.750" z="0.0" />
  </route>
  <route id="town04_49" town="town04" weather="Clear" daylight="Noon" length="444.6">
    <waypoint x="108.250" y="-62.391" z="0.0" />
    <waypoint x="108.250" y="13.549" z="0.0" />
    <waypoint x="-1.750" y="123.619" z="0.0" />
    <waypoint x="-1.750" y="284.492" z="0.0" />
  </route>
  <route id="town06_48" town="town06" weather="Clear" daylight="Noon" length="505.8">
    <waypoint x="638.250" y="120.128" z="0.0" />
    <waypoint x="618.942" y="151.250" z="0.0" />
    <waypoint x="612.944" y="151.250" z="0.0" />
    <waypoint x="581.912" y="158.250" z="0.0" />
    <waypoint x="318.250" y="180.757" z="0.0" />
    <waypoint x="318.250" y="186.755" z="0.0" />
    <waypoint x="314.750" y="203.270" z="0.0" />
    <waypoint x="297.500" y="311.250" z="0.0" />
  </route>
  <route id="town06_49" town="town06" weather="Clear" daylight="Noon" length="586.3">
    <waypoint x="-5.250" y="222.481" z="0.0" />
    <waypoint x="39.958" y="325.250" z="0.0" />
    <waypoint x="55.462" y="321.750" z="0.0" />
    <waypoint x="321.750" y="299.088" z="0.0" />
    <waypoint x="297.500" y="158.250" z="0.0" />
  </route>
  <route id="town02_48" town="town02" weather="Clear" daylight="Noon" length="515.4">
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
  <route id="town02_49" town="town02" weather="Clear" daylight="Noon" length="483.8">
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
