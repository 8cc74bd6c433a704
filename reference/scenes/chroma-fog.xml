<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene for chapter 8's spectral MIS: the fog box (fog-box.xml) with a chromatic
    medium whose extinction differs tenfold between the colour channels (σ_t = 3·(0.1, 0.33, 1)),
    a grey albedo, rendered with `volpathmis`. With one channel per path (volpath) a red-drawn
    flight weighs blue by T_b/T_r, which explodes; volpathmis divides by the mixture of the three
    channels' densities.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <default name="max_depth" value="-1"/>

    <integrator type="volpathmis">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <medium type="homogeneous" id="fog">
        <rgb name="sigma_t" value="0.1, 0.33, 1.0"/>
        <float name="scale" value="3"/>
        <float name="albedo" value="0.8"/>
        <phase type="hg">
            <float name="g" value="0.4"/>
        </phase>
    </medium>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.2, 5.5" target="0, 0.3, 0" up="0, 1, 0"/>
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

    <shape type="cube" id="fogbox">
        <transform name="to_world">
            <scale value="0.8"/>
            <rotate y="1" angle="30"/>
            <translate y="0.9"/>
        </transform>
        <bsdf type="null"/>
        <ref name="interior" id="fog"/>
    </shape>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
        </bsdf>
    </shape>

    <shape type="rectangle" id="wall">
        <transform name="to_world">
            <scale value="4"/>
            <translate y="2" z="-2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3, 0.4, 0.7"/>
        </bsdf>
    </shape>

    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate x="1" angle="90"/>
            <translate y="3.2"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="30, 30, 30"/>
        </emitter>
    </shape>
</scene>
