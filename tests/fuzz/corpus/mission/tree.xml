<Mission name="f"><Platform component="sim" world="x"/><Controller component="admittance" gain="2"/>
<Targets><Target id="a" position="1 0 1" normal="-1 0 0"/></Targets>
<Guards><Geofence min="-1 -1 0" max="5 5 5"/><MaxForce force_n="5"/></Guards>
<Procedure name="p"><Fallback><Retry attempts="2"><Approach/></Retry><Hover duration_s="1"/></Fallback></Procedure>
<ForEachTarget order="nearest" on_failure="retry" attempts="2"><Timeout seconds="30"><Call procedure="p"/></Timeout></ForEachTarget>
<Include file="x.xml"/><Land/></Mission>
