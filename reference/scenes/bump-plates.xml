<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene (materials): two plates under the sky envmap with its sun, seen at an angle.
    Left: a normal map (maps/bumps-normal.exr, 32x32, raw) on a diffuse plate; right: a bump map
    (maps/bumps-height.exr, scale 0.08) on a rough plastic plate. The plates' uv repeats the maps
    twice per side (to_uv), so the shading frame varies across every pixel row: dp/du, dp/dv,
    the gradient of the height lookup, the tangent frame of the normal map, Mitsuba's flip of
    invalid normals and its shadow-terminator term are all on test.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="96"/>
    <default name="height" value="48"/>
    <default name="max_depth" value="3"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
        <boolean name="hide_emitters" value="true"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 3.2" target="0, 0, 0" up="0, 1, 0"/>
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
            <rotate y="1" angle="120"/>
        </transform>
    </emitter>

    <shape type="rectangle" id="normal-mapped">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="-1.05"/>
        </transform>
        <bsdf type="normalmap">
            <texture name="normalmap" type="bitmap">
                <string name="filename" value="maps/bumps-normal.exr"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv">
                    <scale x="2" y="2"/>
                </transform>
            </texture>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.7, 0.6, 0.5"/>
            </bsdf>
        </bsdf>
    </shape>

    <shape type="rectangle" id="bump-mapped">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="1.05"/>
        </transform>
        <bsdf type="bumpmap">
            <texture type="bitmap">
                <string name="filename" value="maps/bumps-height.exr"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv">
                    <scale x="2" y="2"/>
                </transform>
            </texture>
            <float name="scale" value="0.08"/>
            <bsdf type="roughplastic">
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.2"/>
                <rgb name="diffuse_reflectance" value="0.3, 0.4, 0.6"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>
