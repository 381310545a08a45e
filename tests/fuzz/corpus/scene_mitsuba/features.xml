<scene version="3.0.0">
    <default name="spp" value="4"/>
    <default name="angle" value="30"/>
    <integrator type="bdpt"><integer name="max_depth" value="5"/></integrator>
    <sensor type="thinlens">
        <float name="aperture_radius" value="0.05"/>
        <float name="focus_distance" value="5"/>
        <string name="fov_axis" value="diagonal"/>
        <float name="fov" value="45"/>
        <transform name="to_world">
            <scale x="-1"/>
            <lookat origin="0 1 5" target="0 0 0" up="0 1 0"/>
        </transform>
        <sampler type="multijitter"><integer name="sample_count" value="$spp"/><integer name="seed" value="3"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="8"/><integer name="height" value="6"/>
            <integer name="crop_offset_x" value="2"/><integer name="crop_width" value="4"/>
            <rfilter type="tent"/>
        </film>
    </sensor>
    <texture type="bitmap" id="tex">
        <string name="filename" value="tex.png"/>
        <transform name="to_uv"><scale x="2" y="2"/></transform>
    </texture>
    <bsdf type="twosided" id="wood">
        <bsdf type="roughplastic">
            <ref name="diffuse_reflectance" id="tex"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </bsdf>
    <bsdf type="roughdielectric" id="glass">
        <float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/>
        <string name="int_ior" value="bk7"/>
    </bsdf>
    <bsdf type="conductor" id="gold"><string name="material" value="Au"/></bsdf>
    <bsdf type="roughconductor" id="metal">
        <rgb name="eta" value="0.2, 0.9, 1.1"/><rgb name="k" value="3.9, 2.4, 2.2"/>
    </bsdf>
    <bsdf type="dielectric" id="water"><float name="int_ior" value="1.33"/></bsdf>
    <bsdf type="principled" id="fancy"/>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <ref id="wood"/>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.5"/><rotate y="1" angle="$angle"/><translate y="0.5"/></transform>
        <ref id="glass"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.5" y="0.5" z="0"/><float name="radius" value="0.5"/>
        <ref id="gold"/>
    </shape>
    <shape type="disk">
        <transform name="to_world"><matrix value="0.3 0 0 -1.5  0 0 0.3 2  0 -0.3 0 0  0 0 0 1"/></transform>
        <boolean name="flip_normals" value="true"/>
        <emitter type="area"><rgb name="radiance" value="5, 4, 3"/></emitter>
    </shape>
    <shape type="obj">
        <string name="filename" value="mesh.obj"/>
        <boolean name="face_normals" value="true"/>
        <ref id="metal"/>
    </shape>
    <shape type="ply"><string name="filename" value="mesh.ply"/><ref id="water"/></shape>
    <shape type="cylinder"/>
    <emitter type="point"><point name="position" value="0, 3, 0"/><rgb name="intensity" value="2"/></emitter>
    <emitter type="spot">
        <transform name="to_world"><lookat origin="2 3 2" target="0 0 0"/></transform>
        <float name="cutoff_angle" value="25"/><float name="beam_width" value="20"/>
    </emitter>
    <emitter type="directional"><vector name="direction" x="0" y="-1" z="-1"/><spectrum name="irradiance" value="400:0.5, 700:1"/></emitter>
    <emitter type="envmap">
        <string name="filename" value="env.hdr"/>
        <transform name="to_world"><rotate y="1" angle="90"/></transform>
        <float name="scale" value="0.5"/>
    </emitter>
    <emitter type="constant"><float name="radiance" value="0.1"/></emitter>
    <medium type="homogeneous" id="fog"/>
</scene>
