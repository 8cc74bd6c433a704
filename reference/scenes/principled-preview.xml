<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene (materials): Mitsuba's Disney BSDFs side by side under the sky of
    envmap-spheres, on the floor of material-preview — principled with a textured base_color,
    sheen and clearcoat; a metallic principled with spec_tint; a rough principled glass;
    a half-glass principled from both sides; a principledthin sheet (light through it
    unbent, diffuse transmission) as a sphere.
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

    <shape type="sphere" id="a_coated">
        <point name="center" x="-2.2" y="0" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="principled">
            <texture type="checkerboard" name="base_color">
                <rgb name="color0" value="0.8, 0.2, 0.1"/>
                <rgb name="color1" value="0.9, 0.8, 0.3"/>
                <transform name="to_uv">
                    <scale x="6" y="3"/>
                </transform>
            </texture>
            <float name="roughness" value="0.6"/>
            <float name="sheen" value="0.8"/>
            <float name="sheen_tint" value="0.5"/>
            <float name="clearcoat" value="0.8"/>
            <float name="clearcoat_gloss" value="0.6"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="b_metal">
        <point name="center" x="-1.1" y="0" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.9, 0.6, 0.3"/>
            <float name="metallic" value="0.8"/>
            <float name="roughness" value="0.35"/>
            <float name="spec_tint" value="0.5"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="c_glass">
        <point name="center" x="0" y="0" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.9, 0.95, 1.0"/>
            <float name="spec_trans" value="1.0"/>
            <float name="roughness" value="0.3"/>
            <float name="eta" value="1.45"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="d_half_glass">
        <point name="center" x="1.1" y="0" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.3, 0.5, 0.9"/>
            <float name="spec_trans" value="0.5"/>
            <float name="metallic" value="0.2"/>
            <float name="roughness" value="0.4"/>
            <float name="specular" value="0.7"/>
            <float name="flatness" value="0.5"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="e_sheet">
        <point name="center" x="2.2" y="0" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="principledthin">
            <rgb name="base_color" value="0.4, 0.8, 0.3"/>
            <float name="roughness" value="0.4"/>
            <float name="spec_trans" value="0.4"/>
            <float name="diff_trans" value="1.2"/>
            <float name="sheen" value="0.5"/>
            <float name="eta" value="1.33"/>
        </bsdf>
    </shape>
</scene>
