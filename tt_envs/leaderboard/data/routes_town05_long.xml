<?xml version='1.0' encoding='utf-8'?>
<routes suite="town05_long" seed="2023" generator="thinktwice-gym routes_io/1">
  <route id="0" town="town05" weather="Clear" daylight="Noon" length="1025.9">
    <waypoint x="256.606" y="110.250" z="0.0" />
    <waypoint x="272.127" y="106.750" z="0.0" />
    <waypoint x="346.750" y="84.115" z="0.0" />
    <waypoint x="346.750" y="78.115" z="0.0" />
    <waypoint x="353.750" y="47.073" z="0.0" />
    <waypoint x="366.195" y="5.250" z="0.0" />
    <waypoint x="477.191" y="5.250" z="0.0" />
    <waypoint x="684.750" y="122.154" z="0.0" />
    <waypoint x="668.579" y="201.250" z="0.0" />
    <waypoint x="580.250" y="189.313" z="0.0" />
    <waypoint x="592.945" y="110.250" z="0.0" />
    <waypoint x="598.945" y="110.250" z="0.0" />
    <waypoint x="614.466" y="106.750" z="0.0" />
    <waypoint x="691.750" y="87.277" z="0.0" />
    <waypoint x="691.750" y="71.277" z="0.0" />
  </route>
  <route id="1" town="town05" weather="Clear" daylight="Noon" length="795.5">
    <waypoint x="27.318" y="204.750" z="0.0" />
    <waypoint x="-5.250" y="230.918" z="0.0" />
    <waypoint x="-5.250" y="236.914" z="0.0" />
    <waypoint x="-1.750" y="253.426" z="0.0" />
    <waypoint x="17.645" y="316.750" z="0.0" />
    <waypoint x="116.750" y="297.157" z="0.0" />
    <waypoint x="116.750" y="189.217" z="0.0" />
    <waypoint x="116.750" y="87.273" z="0.0" />
    <waypoint x="97.069" y="-1.750" z="0.0" />
    <waypoint x="-1.750" y="122.787" z="0.0" />
    <waypoint x="-1.750" y="131.782" z="0.0" />
  </route>
  <route id="2" town="town05" weather="Clear" daylight="Noon" length="1044.5">
    <waypoint x="235.250" y="23.241" z="0.0" />
    <waypoint x="212.745" y="-1.750" z="0.0" />
    <waypoint x="97.788" y="-1.750" z="0.0" />
    <waypoint x="17.369" y="106.750" z="0.0" />
    <waypoint x="23.367" y="106.750" z="0.0" />
    <waypoint x="39.882" y="110.250" z="0.0" />
    <waypoint x="109.750" y="122.114" z="0.0" />
    <waypoint x="109.750" y="231.073" z="0.0" />
    <waypoint x="97.699" y="309.750" z="0.0" />
    <waypoint x="91.701" y="309.750" z="0.0" />
    <waypoint x="75.186" y="313.250" z="0.0" />
    <waypoint x="-1.750" y="332.041" z="0.0" />
    <waypoint x="17.264" y="421.750" z="0.0" />
    <waypoint x="116.750" y="402.517" z="0.0" />
    <waypoint x="116.750" y="345.539" z="0.0" />
  </route>
  <route id="3" town="town05" weather="Clear" daylight="Noon" length="1678.0">
    <waypoint x="43.865" y="204.750" z="0.0" />
    <waypoint x="28.352" y="201.250" z="0.0" />
    <waypoint x="5.250" y="189.098" z="0.0" />
    <waypoint x="5.250" y="87.151" z="0.0" />
    <waypoint x="109.750" y="17.986" z="0.0" />
    <waypoint x="109.750" y="122.932" z="0.0" />
    <waypoint x="109.750" y="230.876" z="0.0" />
    <waypoint x="109.750" y="332.824" z="0.0" />
    <waypoint x="97.962" y="414.750" z="0.0" />
    <waypoint x="5.250" y="402.753" z="0.0" />
    <waypoint x="5.250" y="297.807" z="0.0" />
    <waypoint x="21.415" y="218.750" z="0.0" />
    <waypoint x="136.356" y="218.750" z="0.0" />
    <waypoint x="224.750" y="230.576" z="0.0" />
    <waypoint x="224.750" y="332.523" z="0.0" />
    <waypoint x="212.263" y="414.750" z="0.0" />
    <waypoint x="206.266" y="414.750" z="0.0" />
    <waypoint x="190.753" y="418.250" z="0.0" />
    <waypoint x="113.250" y="437.461" z="0.0" />
    <waypoint x="113.250" y="443.458" z="0.0" />
    <waypoint x="109.750" y="459.971" z="0.0" />
    <waypoint x="97.803" y="519.750" z="0.0" />
    <waypoint x="66.819" y="519.750" z="0.0" />
  </route>
  <route id="4" town="town05" weather="Clear" daylight="Noon" length="1361.6">
    <waypoint x="691.750" y="386.762" z="0.0" />
    <waypoint x="691.750" y="297.783" z="0.0" />
    <waypoint x="669.046" y="208.250" z="0.0" />
    <waypoint x="573.250" y="230.689" z="0.0" />
    <waypoint x="592.926" y="316.750" z="0.0" />
    <waypoint x="598.925" y="316.750" z="0.0" />
    <waypoint x="614.442" y="320.250" z="0.0" />
    <waypoint x="684.750" y="332.685" z="0.0" />
    <waypoint x="684.750" y="437.660" z="0.0" />
    <waypoint x="580.250" y="507.150" z="0.0" />
    <waypoint x="592.089" y="425.250" z="0.0" />
    <waypoint x="684.750" y="437.326" z="0.0" />
    <waypoint x="557.748" y="519.750" z="0.0" />
    <waypoint x="465.250" y="507.511" z="0.0" />
    <waypoint x="465.250" y="439.527" z="0.0" />
  </route>
  <route id="5" town="town05" weather="Clear" daylight="Noon" length="491.3">
    <waypoint x="120.250" y="468.506" z="0.0" />
    <waypoint x="116.750" y="453.005" z="0.0" />
    <waypoint x="97.805" y="418.250" z="0.0" />
    <waypoint x="91.813" y="418.250" z="0.0" />
    <waypoint x="75.314" y="414.750" z="0.0" />
    <waypoint x="5.250" y="402.155" z="0.0" />
    <waypoint x="5.250" y="297.291" z="0.0" />
    <waypoint x="20.862" y="218.750" z="0.0" />
    <waypoint x="26.855" y="218.750" z="0.0" />
    <waypoint x="57.856" y="211.750" z="0.0" />
    <waypoint x="116.750" y="189.477" z="0.0" />
    <waypoint x="116.750" y="168.505" z="0.0" />
  </route>
  <route id="6" town="town05" weather="Clear" daylight="Noon" length="981.5">
    <waypoint x="-1.750" y="237.940" z="0.0" />
    <waypoint x="-1.750" y="332.894" z="0.0" />
    <waypoint x="17.106" y="421.750" z="0.0" />
    <waypoint x="116.750" y="402.688" z="0.0" />
    <waypoint x="97.477" y="313.250" z="0.0" />
    <waypoint x="91.480" y="313.250" z="0.0" />
    <waypoint x="75.966" y="309.750" z="0.0" />
    <waypoint x="5.250" y="297.744" z="0.0" />
    <waypoint x="5.250" y="188.797" z="0.0" />
    <waypoint x="5.250" y="87.846" z="0.0" />
    <waypoint x="109.750" y="17.297" z="0.0" />
    <waypoint x="109.750" y="88.263" z="0.0" />
  </route>
  <route id="7" town="town05" weather="Clear" daylight="Noon" length="1267.6">
    <waypoint x="527.390" y="201.250" z="0.0" />
    <waypoint x="465.250" y="189.135" z="0.0" />
    <waypoint x="465.250" y="183.136" z="0.0" />
    <waypoint x="461.750" y="166.619" z="0.0" />
    <waypoint x="442.375" y="103.250" z="0.0" />
    <waypoint x="324.400" y="103.250" z="0.0" />
    <waypoint x="212.424" y="103.250" z="0.0" />
    <waypoint x="206.426" y="103.250" z="0.0" />
    <waypoint x="190.908" y="99.750" z="0.0" />
    <waypoint x="120.250" y="87.664" z="0.0" />
    <waypoint x="120.250" y="81.665" z="0.0" />
    <waypoint x="116.750" y="65.148" z="0.0" />
    <waypoint x="97.904" y="-1.750" z="0.0" />
    <waypoint x="17.286" y="106.750" z="0.0" />
    <waypoint x="132.261" y="106.750" z="0.0" />
    <waypoint x="138.260" y="106.750" z="0.0" />
    <waypoint x="154.778" y="110.250" z="0.0" />
    <waypoint x="224.750" y="122.022" z="0.0" />
    <waypoint x="224.750" y="230.998" z="0.0" />
    <waypoint x="224.750" y="236.997" z="0.0" />
    <waypoint x="228.250" y="252.515" z="0.0" />
    <waypoint x="247.759" y="316.750" z="0.0" />
    <waypoint x="277.752" y="316.750" z="0.0" />
  </route>
  <route id="8" town="town05" weather="Clear" daylight="Noon" length="2143.2">
    <waypoint x="1.750" y="486.043" z="0.0" />
    <waypoint x="1.750" y="402.070" z="0.0" />
    <waypoint x="1.750" y="297.103" z="0.0" />
    <waypoint x="1.750" y="291.105" z="0.0" />
    <waypoint x="5.250" y="275.588" z="0.0" />
    <waypoint x="20.660" y="218.750" z="0.0" />
    <waypoint x="135.624" y="218.750" z="0.0" />
    <waypoint x="141.622" y="218.750" z="0.0" />
    <waypoint x="172.655" y="211.750" z="0.0" />
    <waypoint x="231.750" y="188.607" z="0.0" />
    <waypoint x="231.750" y="182.609" z="0.0" />
    <waypoint x="235.250" y="167.093" z="0.0" />
    <waypoint x="247.147" y="110.250" z="0.0" />
    <waypoint x="366.110" y="110.250" z="0.0" />
    <waypoint x="454.750" y="122.340" z="0.0" />
    <waypoint x="454.750" y="231.306" z="0.0" />
    <waypoint x="454.750" y="332.274" z="0.0" />
    <waypoint x="442.494" y="414.750" z="0.0" />
    <waypoint x="353.750" y="399.255" z="0.0" />
    <waypoint x="365.987" y="320.250" z="0.0" />
    <waypoint x="477.952" y="320.250" z="0.0" />
    <waypoint x="569.750" y="332.181" z="0.0" />
    <waypoint x="569.750" y="338.180" z="0.0" />
    <waypoint x="573.250" y="354.696" z="0.0" />
    <waypoint x="592.931" y="421.750" z="0.0" />
    <waypoint x="691.750" y="402.843" z="0.0" />
    <waypoint x="691.750" y="297.876" z="0.0" />
    <waypoint x="691.750" y="188.911" z="0.0" />
    <waypoint x="691.750" y="87.942" z="0.0" />
    <waypoint x="667.000" y="-1.750" z="0.0" />
  </route>
  <route id="9" town="town05" weather="Clear" daylight="Noon" length="1457.0">
    <waypoint x="608.267" y="-1.750" z="0.0" />
    <waypoint x="458.250" y="17.887" z="0.0" />
    <waypoint x="458.250" y="122.818" z="0.0" />
    <waypoint x="480.512" y="211.750" z="0.0" />
    <waypoint x="486.508" y="211.750" z="0.0" />
    <waypoint x="517.530" y="218.750" z="0.0" />
    <waypoint x="569.750" y="230.760" z="0.0" />
    <waypoint x="557.036" y="309.750" z="0.0" />
    <waypoint x="442.112" y="309.750" z="0.0" />
    <waypoint x="324.189" y="309.750" z="0.0" />
    <waypoint x="318.193" y="309.750" z="0.0" />
    <waypoint x="301.683" y="313.250" z="0.0" />
    <waypoint x="228.250" y="332.522" z="0.0" />
    <waypoint x="228.250" y="338.518" z="0.0" />
    <waypoint x="224.750" y="354.029" z="0.0" />
    <waypoint x="212.756" y="414.750" z="0.0" />
    <waypoint x="120.250" y="402.561" z="0.0" />
    <waypoint x="120.250" y="297.629" z="0.0" />
    <waypoint x="120.250" y="188.701" z="0.0" />
    <waypoint x="120.250" y="182.705" z="0.0" />
    <waypoint x="116.750" y="167.194" z="0.0" />
    <waypoint x="97.983" y="103.250" z="0.0" />
    <waypoint x="43.019" y="103.250" z="0.0" />
  </route>
</routes>
