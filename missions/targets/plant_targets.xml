<?xml version="1.0" encoding="UTF-8"?>
<targets version="1" source="maps/plant.pcd" frame="world">
    <target id="S001" position="7.299976382006012 -3.502576866413845 4.987759927906433" normal="-0.9999994018496429 -0.001085892989431372 0.0001309074946538869" surface="plane" source="extractor">
        <meta key="curvature" value="0.000215306"/>
        <meta key="residual_m" value="0.00102266"/>
    </target>
    <target id="S002" position="7.6600450071911 -3.6999741310421497 5.057777390276741" normal="0.0007397929677271319 -0.9999997263297843 6.835305176764633e-06" surface="plane" source="extractor">
        <meta key="curvature" value="0.00103107"/>
        <meta key="residual_m" value="0.00204428"/>
    </target>
    <target id="S003" position="7.694034757212228 -3.6999454384224144 5.57673503016576" normal="0.0007397929677271319 -0.9999997263297843 6.835305176764633e-06" surface="plane" source="extractor">
        <meta key="curvature" value="0.000643164"/>
        <meta key="residual_m" value="0.00252725"/>
    </target>
</targets>
