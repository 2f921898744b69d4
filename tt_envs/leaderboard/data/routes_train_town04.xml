<?xml version='1.0' encoding='utf-8'?>
<routes suite="train_town04" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="0" town="town04" weather="Clear" daylight="Noon" length="349.3">
    <waypoint x="-185.141" y="428.750" z="0.0" />
    <waypoint x="21.417" y="428.750" z="0.0" />
    <waypoint x="164.112" y="428.750" z="0.0" />
  </route>
  <route id="1" town="town04" weather="Clear" daylight="Noon" length="575.4">
    <waypoint x="-421.750" y="149.341" z="0.0" />
    <waypoint x="-92.247" y="421.750" z="0.0" />
  </route>
  <route id="2" town="town04" weather="Clear" daylight="Noon" length="456.8">
    <waypoint x="-1.750" y="-321.500" z="0.0" />
    <waypoint x="-13.692" y="-111.750" z="0.0" />
    <waypoint x="-95.639" y="1.750" z="0.0" />
    <waypoint x="-70.647" y="1.750" z="0.0" />
  </route>
  <route id="3" town="town04" weather="Clear" daylight="Noon" length="245.1">
    <waypoint x="-411.250" y="-85.623" z="0.0" />
    <waypoint x="-411.250" y="-330.756" z="0.0" />
  </route>
  <route id="4" town="town04" weather="Clear" daylight="Noon" length="290.2">
    <waypoint x="-201.892" y="425.250" z="0.0" />
    <waypoint x="21.470" y="425.250" z="0.0" />
    <waypoint x="88.279" y="425.250" z="0.0" />
  </route>
  <route id="5" town="town04" weather="Clear" daylight="Noon" length="367.9">
    <waypoint x="-1.750" y="46.624" z="0.0" />
    <waypoint x="14.358" y="111.750" z="0.0" />
    <waypoint x="111.750" y="-14.263" z="0.0" />
    <waypoint x="111.750" y="-91.237" z="0.0" />
  </route>
  <route id="6" town="town04" weather="Clear" daylight="Noon" length="542.2">
    <waypoint x="-421.750" y="-80.171" z="0.0" />
    <waypoint x="-421.750" y="20.676" z="0.0" />
    <waypoint x="-355.000" y="421.750" z="0.0" />
  </route>
  <route id="7" town="town04" weather="Clear" daylight="Noon" length="236.3">
    <waypoint x="-428.750" y="-213.795" z="0.0" />
    <waypoint x="-428.750" y="22.500" z="0.0" />
  </route>
  <route id="8" town="town04" weather="Clear" daylight="Noon" length="251.6">
    <waypoint x="418.250" y="340.292" z="0.0" />
    <waypoint x="219.616" y="418.250" z="0.0" />
  </route>
  <route id="9" town="town04" weather="Clear" daylight="Noon" length="406.5">
    <waypoint x="-46.399" y="1.750" z="0.0" />
    <waypoint x="13.528" y="1.750" z="0.0" />
    <waypoint x="124.392" y="1.750" z="0.0" />
    <waypoint x="360.103" y="1.750" z="0.0" />
  </route>
  <route id="10" town="town04" weather="Clear" daylight="Noon" length="221.3">
    <waypoint x="108.250" y="69.600" z="0.0" />
    <waypoint x="1.750" y="96.101" z="0.0" />
    <waypoint x="1.750" y="21.323" z="0.0" />
  </route>
  <route id="11" town="town04" weather="Clear" daylight="Noon" length="575.4">
    <waypoint x="-414.750" y="-317.966" z="0.0" />
    <waypoint x="-350.192" y="-414.750" z="0.0" />
    <waypoint x="-334.688" y="-411.250" z="0.0" />
    <waypoint x="-1.750" y="-399.106" z="0.0" />
    <waypoint x="-1.750" y="-318.192" z="0.0" />
  </route>
  <route id="12" town="town04" weather="Clear" daylight="Noon" length="269.7">
    <waypoint x="348.756" y="-414.750" z="0.0" />
    <waypoint x="414.750" y="-187.546" z="0.0" />
  </route>
  <route id="13" town="town04" weather="Clear" daylight="Noon" length="521.5">
    <waypoint x="161.745" y="-425.250" z="0.0" />
    <waypoint x="146.240" y="-421.750" z="0.0" />
    <waypoint x="-1.750" y="-398.639" z="0.0" />
    <waypoint x="-14.331" y="-111.750" z="0.0" />
    <waypoint x="-61.285" y="-111.750" z="0.0" />
  </route>
  <route id="14" town="town04" weather="Clear" daylight="Noon" length="567.4">
    <waypoint x="428.750" y="-295.304" z="0.0" />
    <waypoint x="350.898" y="-428.750" z="0.0" />
    <waypoint x="319.890" y="-421.750" z="0.0" />
    <waypoint x="-1.750" y="-399.490" z="0.0" />
    <waypoint x="-1.750" y="-381.510" z="0.0" />
  </route>
  <route id="15" town="town04" weather="Clear" daylight="Noon" length="350.6">
    <waypoint x="-421.750" y="346.229" z="0.0" />
    <waypoint x="-120.195" y="421.750" z="0.0" />
  </route>
  <route id="16" town="town04" weather="Clear" daylight="Noon" length="293.1">
    <waypoint x="-35.312" y="108.250" z="0.0" />
    <waypoint x="-123.976" y="-1.750" z="0.0" />
    <waypoint x="-230.649" y="-1.750" z="0.0" />
  </route>
  <route id="17" town="town04" weather="Clear" daylight="Noon" length="256.8">
    <waypoint x="199.680" y="-418.250" z="0.0" />
    <waypoint x="418.250" y="-355.000" z="0.0" />
  </route>
  <route id="18" town="town04" weather="Clear" daylight="Noon" length="498.1">
    <waypoint x="234.165" y="-411.250" z="0.0" />
    <waypoint x="411.250" y="-68.217" z="0.0" />
  </route>
  <route id="19" town="town04" weather="Clear" daylight="Noon" length="478.5">
    <waypoint x="428.750" y="-22.780" z="0.0" />
    <waypoint x="326.759" y="-428.750" z="0.0" />
  </route>
  <route id="20" town="town04" weather="Clear" daylight="Noon" length="569.0">
    <waypoint x="-411.250" y="126.967" z="0.0" />
    <waypoint x="-399.247" y="1.750" z="0.0" />
    <waypoint x="-108.250" y="-14.002" z="0.0" />
    <waypoint x="-60.751" y="-108.250" z="0.0" />
  </route>
  <route id="21" town="town04" weather="Clear" daylight="Noon" length="422.1">
    <waypoint x="425.250" y="100.853" z="0.0" />
    <waypoint x="421.750" y="85.367" z="0.0" />
    <waypoint x="398.830" y="-1.750" z="0.0" />
    <waypoint x="94.500" y="-1.750" z="0.0" />
  </route>
  <route id="22" town="town04" weather="Clear" daylight="Noon" length="264.6">
    <waypoint x="421.750" y="-275.605" z="0.0" />
    <waypoint x="276.820" y="-421.750" z="0.0" />
  </route>
  <route id="23" town="town04" weather="Clear" daylight="Noon" length="237.7">
    <waypoint x="66.788" y="108.250" z="0.0" />
    <waypoint x="-1.750" y="123.885" z="0.0" />
    <waypoint x="-1.750" y="282.710" z="0.0" />
  </route>
  <route id="24" town="town04" weather="Clear" daylight="Noon" length="544.8">
    <waypoint x="-173.140" y="425.250" z="0.0" />
    <waypoint x="-157.624" y="421.750" z="0.0" />
    <waypoint x="1.750" y="398.925" z="0.0" />
    <waypoint x="1.750" y="96.033" z="0.0" />
    <waypoint x="1.750" y="44.052" z="0.0" />
  </route>
  <route id="25" town="town04" weather="Clear" daylight="Noon" length="470.5">
    <waypoint x="253.261" y="-428.750" z="0.0" />
    <waypoint x="-21.433" y="-428.750" z="0.0" />
    <waypoint x="-217.214" y="-428.750" z="0.0" />
  </route>
  <route id="26" town="town04" weather="Clear" daylight="Noon" length="541.3">
    <waypoint x="421.750" y="-194.908" z="0.0" />
    <waypoint x="80.810" y="-421.750" z="0.0" />
  </route>
  <route id="27" town="town04" weather="Clear" daylight="Noon" length="228.0">
    <waypoint x="33.714" y="108.250" z="0.0" />
    <waypoint x="1.750" y="95.626" z="0.0" />
    <waypoint x="-13.680" y="-1.750" z="0.0" />
    <waypoint x="-93.344" y="-1.750" z="0.0" />
  </route>
  <route id="28" town="town04" weather="Clear" daylight="Noon" length="465.0">
    <waypoint x="-115.712" y="428.750" z="0.0" />
    <waypoint x="21.275" y="428.750" z="0.0" />
    <waypoint x="349.243" y="428.750" z="0.0" />
  </route>
  <route id="29" town="town04" weather="Clear" daylight="Noon" length="450.1">
    <waypoint x="-1.750" y="-19.482" z="0.0" />
    <waypoint x="-1.750" y="14.453" z="0.0" />
    <waypoint x="-1.750" y="124.242" z="0.0" />
    <waypoint x="-20.607" y="411.250" z="0.0" />
    <waypoint x="-25.597" y="411.250" z="0.0" />
  </route>
  <route id="30" town="town04" weather="Clear" daylight="Noon" length="262.2">
    <waypoint x="19.215" y="108.250" z="0.0" />
    <waypoint x="1.750" y="96.027" z="0.0" />
    <waypoint x="-14.430" y="-1.750" z="0.0" />
    <waypoint x="-111.750" y="13.890" z="0.0" />
    <waypoint x="-111.750" y="33.835" z="0.0" />
  </route>
  <route id="31" town="town04" weather="Clear" daylight="Noon" length="226.7">
    <waypoint x="421.750" y="348.460" z="0.0" />
    <waypoint x="421.750" y="121.769" z="0.0" />
  </route>
  <route id="32" town="town04" weather="Clear" daylight="Noon" length="424.9">
    <waypoint x="-191.614" y="-414.750" z="0.0" />
    <waypoint x="-176.095" y="-411.250" z="0.0" />
    <waypoint x="-1.750" y="-399.173" z="0.0" />
    <waypoint x="-1.750" y="-172.203" z="0.0" />
  </route>
  <route id="33" town="town04" weather="Clear" daylight="Noon" length="407.6">
    <waypoint x="134.069" y="428.750" z="0.0" />
    <waypoint x="428.750" y="286.360" z="0.0" />
  </route>
  <route id="34" town="town04" weather="Clear" daylight="Noon" length="592.0">
    <waypoint x="-414.750" y="-159.453" z="0.0" />
    <waypoint x="-54.549" y="-414.750" z="0.0" />
  </route>
  <route id="35" town="town04" weather="Clear" daylight="Noon" length="374.7">
    <waypoint x="-108.250" y="-72.131" z="0.0" />
    <waypoint x="-1.750" y="-96.249" z="0.0" />
    <waypoint x="-1.750" y="13.662" z="0.0" />
    <waypoint x="-13.840" y="108.250" z="0.0" />
    <waypoint x="-31.825" y="108.250" z="0.0" />
  </route>
  <route id="36" town="town04" weather="Clear" daylight="Noon" length="438.6">
    <waypoint x="-428.750" y="301.114" z="0.0" />
    <waypoint x="-88.291" y="428.750" z="0.0" />
  </route>
  <route id="37" town="town04" weather="Clear" daylight="Noon" length="314.9">
    <waypoint x="-243.698" y="-425.250" z="0.0" />
    <waypoint x="-425.250" y="-263.899" z="0.0" />
  </route>
  <route id="38" town="town04" weather="Clear" daylight="Noon" length="323.5">
    <waypoint x="1.750" y="42.913" z="0.0" />
    <waypoint x="1.750" y="-14.004" z="0.0" />
    <waypoint x="14.116" y="-108.250" z="0.0" />
    <waypoint x="108.250" y="-31.648" z="0.0" />
  </route>
  <route id="39" town="town04" weather="Clear" daylight="Noon" length="440.0">
    <waypoint x="-411.250" y="-337.768" z="0.0" />
    <waypoint x="-22.716" y="-411.250" z="0.0" />
  </route>
  <route id="40" town="town04" weather="Clear" daylight="Noon" length="253.8">
    <waypoint x="-418.250" y="-318.253" z="0.0" />
    <waypoint x="-239.421" y="-418.250" z="0.0" />
  </route>
  <route id="41" town="town04" weather="Clear" daylight="Noon" length="539.1">
    <waypoint x="375.790" y="-1.750" z="0.0" />
    <waypoint x="108.250" y="13.500" z="0.0" />
    <waypoint x="-13.620" y="108.250" z="0.0" />
    <waypoint x="-65.532" y="108.250" z="0.0" />
  </route>
  <route id="42" town="town04" weather="Clear" daylight="Noon" length="414.0">
    <waypoint x="-418.250" y="-42.488" z="0.0" />
    <waypoint x="-355.000" y="-418.250" z="0.0" />
  </route>
  <route id="43" town="town04" weather="Clear" daylight="Noon" length="209.0">
    <waypoint x="-425.250" y="-131.128" z="0.0" />
    <waypoint x="-421.750" y="-115.610" z="0.0" />
    <waypoint x="-398.875" y="1.750" z="0.0" />
    <waypoint x="-337.887" y="1.750" z="0.0" />
  </route>
  <route id="44" town="town04" weather="Clear" daylight="Noon" length="560.6">
    <waypoint x="-418.250" y="318.338" z="0.0" />
    <waypoint x="-418.250" y="-21.397" z="0.0" />
    <waypoint x="-418.250" y="-242.225" z="0.0" />
  </route>
  <route id="45" town="town04" weather="Clear" daylight="Noon" length="234.2">
    <waypoint x="18.837" y="-108.250" z="0.0" />
    <waypoint x="124.430" y="1.750" z="0.0" />
    <waypoint x="155.332" y="1.750" z="0.0" />
  </route>
  <route id="46" town="town04" weather="Clear" daylight="Noon" length="392.5">
    <waypoint x="80.424" y="1.750" z="0.0" />
    <waypoint x="111.750" y="-14.132" z="0.0" />
    <waypoint x="-1.750" y="-96.396" z="0.0" />
    <waypoint x="-1.750" y="14.466" z="0.0" />
    <waypoint x="-1.750" y="41.433" z="0.0" />
  </route>
  <route id="47" town="town04" weather="Clear" daylight="Noon" length="259.6">
    <waypoint x="-1.750" y="40.038" z="0.0" />
    <waypoint x="-1.750" y="123.901" z="0.0" />
    <waypoint x="-1.750" y="299.614" z="0.0" />
  </route>
  <route id="48" town="town04" weather="Clear" daylight="Noon" length="314.1">
    <waypoint x="428.750" y="295.408" z="0.0" />
    <waypoint x="421.750" y="264.457" z="0.0" />
    <waypoint x="397.500" y="-1.750" z="0.0" />
  </route>
  <route id="49" town="town04" weather="Clear" daylight="Noon" length="444.6">
    <waypoint x="108.250" y="-62.391" z="0.0" />
    <waypoint x="108.250" y="13.549" z="0.0" />
    <waypoint x="-1.750" y="123.619" z="0.0" />
    <waypoint x="-1.750" y="284.492" z="0.0" />
  </route>
</routes>
