<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene (chapter 9): Veach's multiple importance sampling test. Four glossy plates
    (GGX rough conductors with F = 1, alpha 0.01 to 0.3 from back to front) reflect four
    spherical lights of radius 0.03 to 0.6 with the same power (radiance ∝ 1/r²). Light sampling
    wins on rough plates and small lights, BSDF sampling on smooth plates and large lights.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="128"/>
    <default name="max_depth" value="3"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 2, 7" target="0, 0.2, 0" up="0, 1, 0"/>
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

    <bsdf type="diffuse" id="black">
        <rgb name="reflectance" value="0, 0, 0"/>
    </bsdf>

    <shape type="sphere">
        <point name="center" x="-2.25" y="2.2" z="-2"/>
        <float name="radius" value="0.03"/>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="400, 400, 400"/></emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.75" y="2.2" z="-2"/>
        <float name="radius" value="0.1"/>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="36, 36, 36"/></emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.75" y="2.2" z="-2"/>
        <float name="radius" value="0.3"/>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="4, 4, 4"/></emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.25" y="2.2" z="-2"/>
        <float name="radius" value="0.6"/>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="1, 1, 1"/></emitter>
    </shape>

    <shape type="rectangle" id="plate-1">
        <transform name="to_world">
            <scale x="2.6" y="0.4" z="1"/>
            <rotate x="1" angle="-67.7"/>
            <translate x="0" y="0.9" z="-1.0"/>
        </transform>
        <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.01"/></bsdf>
    </shape>
    <shape type="rectangle" id="plate-2">
        <transform name="to_world">
            <scale x="2.6" y="0.4" z="1"/>
            <rotate x="1" angle="-74"/>
            <translate x="0" y="0.45" z="-0.2"/>
        </transform>
        <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.05"/></bsdf>
    </shape>
    <shape type="rectangle" id="plate-3">
        <transform name="to_world">
            <scale x="2.6" y="0.4" z="1"/>
            <rotate x="1" angle="-78.8"/>
            <translate x="0" y="0.1" z="0.6"/>
        </transform>
        <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.12"/></bsdf>
    </shape>
    <shape type="rectangle" id="plate-4">
        <transform name="to_world">
            <scale x="2.6" y="0.4" z="1"/>
            <rotate x="1" angle="-83.1"/>
            <translate x="0" y="-0.15" z="1.4"/>
        </transform>
        <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.3"/></bsdf>
    </shape>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-0.6" z="0"/>
        </transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.3, 0.3"/></bsdf>
    </shape>
</scene>
