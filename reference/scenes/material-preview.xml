<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene (materials): the new BSDFs side by side under the sky of envmap-spheres —
    plastic, roughplastic (GGX), roughdielectric (Beckmann), a conductor with material Au,
    a blendbsdf of diffuse and rough copper — on a floor textured by an 8-bit sRGB bitmap
    (maps/tiles.png, repeated 3x3 by to_uv).
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="128"/>
    <default name="height" value="64"/>
    <default name="max_depth" value="6"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
        <!-- the sky seen directly is left black: the camera would see a map so smooth at this
             resolution that its pixels are noise-free, and only the lighting is on test -->
        <boolean name="hide_emitters" value="true"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="38"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 6.5" target="0, 0.3, 0" up="0, 1, 0"/>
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

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="4"/>
            <translate y="-0.5"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="maps/tiles.png"/>
                <transform name="to_uv">
                    <scale x="3" y="3"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="sphere" id="a_plastic">
        <point name="center" x="-2.2" y="0" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.7, 0.15, 0.1"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="b_roughplastic">
        <point name="center" x="-1.1" y="0" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
            <rgb name="diffuse_reflectance" value="0.1, 0.25, 0.7"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="c_roughglass">
        <point name="center" x="0" y="0" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughdielectric">
            <float name="alpha" value="0.1"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="d_gold">
        <point name="center" x="1.1" y="0" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="conductor">
            <string name="material" value="Au"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="e_blend">
        <point name="center" x="2.2" y="0" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="blendbsdf">
            <float name="weight" value="0.4"/>
            <bsdf type="diffuse" id="a_base">
                <rgb name="reflectance" value="0.3, 0.6, 0.3"/>
            </bsdf>
            <bsdf type="roughconductor" id="b_coat">
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.1"/>
                <string name="material" value="Cu"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>
