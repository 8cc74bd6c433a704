<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene: a closed furnace. The camera sits inside a cube whose six faces are all
    diffuse with albedo rho = 0.5 and all emit the radiance L_e = 1 toward the inside
    (flip_normals turns the cube's front faces inward). Every point then has the same outgoing
    radiance L = L_e + rho * L, so L = L_e / (1 - rho) = 2 in every pixel and channel, for any
    camera, when paths are unlimited (max_depth = -1). A path tracer that loses or creates
    energy at a bounce shows up as a uniform offset.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="128"/>
    <default name="max_depth" value="-1"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="75"/>
        <float name="near_clip" value="0.01"/>
        <transform name="to_world">
            <lookat origin="0.3, -0.2, 0.4" target="-0.6, 0.4, -1" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
            <string name="pixel_format" value="rgb"/>
            <string name="component_format" value="float32"/>
        </film>
    </sensor>

    <shape type="cube" id="furnace">
        <boolean name="flip_normals" value="true"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="1, 1, 1"/>
        </emitter>
    </shape>
</scene>
