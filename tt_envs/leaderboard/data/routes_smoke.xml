<?xml version='1.0' encoding='utf-8'?>
<routes suite="smoke" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="0" town="town01" weather="Clear" daylight="Noon" length="247.2">
    <waypoint x="108.306" y="173.029" z="0.0" />
    <waypoint x="107.516" y="213.883" z="0.0" />
    <waypoint x="98.273" y="297.335" z="0.0" />
    <waypoint x="1.750" y="286.281" z="0.0" />
    <waypoint x="1.750" y="276.311" z="0.0" />
  </route>
  <route id="1" town="town01" weather="Clear" daylight="Noon" length="198.5">
    <waypoint x="444.834" y="219.550" z="0.0" />
    <waypoint x="429.741" y="200.798" z="0.0" />
    <waypoint x="334.148" y="187.665" z="0.0" />
    <waypoint x="333.436" y="121.823" z="0.0" />
  </route>
  <route id="2" town="town01" weather="Clear" daylight="Noon" length="187.1">
    <waypoint x="496.318" y="-1.750" z="0.0" />
    <waypoint x="425.660" y="-1.750" z="0.0" />
    <waypoint x="316.190" y="-1.750" z="0.0" />
    <waypoint x="309.223" y="-1.750" z="0.0" />
  </route>
</routes>
