<scene version="3.0.0">
    <default name="r" value="1"/>
    <sensor type="perspective"><float name="fov" value="$rr"/></sensor>
    <shape type="spehre"><float name="radius" value="1.2.3"/></shape>
    <shape type="sphere"><ref id="nowhere"/><flaot name="x" value="1"/></shape>
    <shape type="rectangle"><transform name="to_world"><rotate angle="90"/><matrix value="1 2 3"/></transform></shape>
    <bsdf type="diffuse" id="a"/><bsdf type="diffuse" id="a"/>
    <include filename="fuzz.xml"/>
    <include filename="missing.xml"/>
    <integrator type="aov"/>
    <shape type="serialized"/>
</scene>
