<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene for chapter 8: a heterogeneous cloud. sigma_t comes from a 16^3 grid volume
    (cloud.vol: a soft ball with ripples, values in [0, 0.75], trilinear) scaled by 6, filling
    the cube [-1, 1]^3 whose null boundary holds the medium; a coloured albedo and a
    Henyey-Greenstein phase function. Lit by an area light above and a dim sky. Free flights
    are delta tracking, shadow rays ratio tracking (Mitsuba: the same, with one majorant).
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <default name="max_depth" value="-1"/>

    <integrator type="volpath">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <medium type="heterogeneous" id="cloud">
        <volume type="gridvolume" name="sigma_t">
            <string name="filename" value="cloud.vol"/>
            <transform name="to_world">
                <scale value="2"/>
                <translate x="-1" y="-1" z="-1"/>
            </transform>
        </volume>
        <float name="scale" value="6"/>
        <rgb name="albedo" value="0.9, 0.8, 0.7"/>
        <phase type="hg">
            <float name="g" value="0.3"/>
        </phase>
    </medium>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0.5, 4" target="0, 0, 0" up="0, 1, 0"/>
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

    <shape type="cube" id="cloudbox">
        <bsdf type="null"/>
        <ref name="interior" id="cloud"/>
    </shape>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
            <translate y="-1.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>

    <shape type="rectangle" id="light">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate y="2.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="8, 8, 8"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.1, 0.1, 0.1"/>
    </emitter>
</scene>
