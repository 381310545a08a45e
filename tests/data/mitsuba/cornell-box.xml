<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box of scenes/cornell-box.json as a Mitsuba 3 scene (measured geometry,
     millimetres). Mitsuba's max_depth counts path segments: 9 is our max_depth 8. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="512"/>

    <integrator type="path">
        <integer name="max_depth" value="9"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="39.3"/>
        <transform name="to_world">
            <lookat origin="278, 273, -800" target="278, 273, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <include filename="cornell-box-materials.xml"/>

    <shape type="obj">
        <string name="filename" value="meshes/cbox-white.obj"/>
        <ref id="white"/>
    </shape>
    <shape type="obj">
        <string name="filename" value="meshes/cbox-red.obj"/>
        <ref id="red"/>
    </shape>
    <shape type="obj">
        <string name="filename" value="meshes/cbox-green.obj"/>
        <ref id="green"/>
    </shape>

    <!-- The light: Mitsuba's rectangle is [-1, 1]^2 at z = 0 facing +z; this one is 130 x 105,
         facing down, just below the ceiling. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="65" y="52.5"/>
            <rotate x="1" angle="90"/>
            <translate x="278" y="548.7" z="279.5"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.78, 0.78, 0.78"/>
            </bsdf>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="17, 12, 4"/>
        </emitter>
    </shape>
</scene>
