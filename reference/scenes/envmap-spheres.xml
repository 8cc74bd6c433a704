<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene (materials): two spheres lit only by an environment map — a small sky with
    a bright sun (maps/sky.exr, 64x32, lat-long in Mitsuba's orientation, rotated by to_world).
    A diffuse sphere and a rough copper one (GGX, alpha 0.15): the sun makes environment
    sampling (NEE) win on the diffuse one and BSDF sampling on the glossy one; MIS combines them.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="96"/>
    <default name="height" value="64"/>
    <default name="max_depth" value="3"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
        <!-- the sky seen directly is left black: the camera would see a map so smooth at this
             resolution that its pixels are noise-free, and only the lighting is on test -->
        <boolean name="hide_emitters" value="true"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0.4, 4.2" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <emitter type="envmap">
        <string name="filename" value="maps/sky.exr"/>
        <float name="scale" value="0.8"/>
        <transform name="to_world">
            <rotate y="1" angle="30"/>
        </transform>
    </emitter>

    <shape type="sphere" id="matte">
        <point name="center" x="-0.75" y="0" z="0"/>
        <float name="radius" value="0.65"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="copper">
        <point name="center" x="0.75" y="0" z="0"/>
        <float name="radius" value="0.65"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.15"/>
            <string name="material" value="Cu"/>
        </bsdf>
    </shape>
</scene>
