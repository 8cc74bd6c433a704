<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene for chapter 8's lens integral: a thin-lens camera (aperture radius 0.12,
    focused at 5 on the middle of three spheres) looking along a checkerboard floor under a
    square area light and a dim sky. The middle sphere and the floor around it are sharp; the
    near and far spheres and the checks far from the focus plane blur over the circle of
    confusion. Each pixel is an integral over the pixel and the aperture disk.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>

    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>

    <sensor type="thinlens">
        <float name="fov" value="35"/>
        <float name="aperture_radius" value="0.12"/>
        <float name="focus_distance" value="5"/>
        <transform name="to_world">
            <lookat origin="0, 1.0, 5.0" target="0, 0.5, 0" up="0, 1, 0"/>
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

    <shape type="sphere">
        <point name="center" x="-0.9" y="0.45" z="2.6"/>
        <float name="radius" value="0.45"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.2, 0.15"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.0" y="0.5" z="0.0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.7, 0.25"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.2" y="0.6" z="-3.0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.3, 0.85"/></bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="8"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.15, 0.15, 0.15"/>
                <rgb name="color1" value="0.8, 0.8, 0.8"/>
                <transform name="to_uv">
                    <scale x="16" y="16"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1.0"/>
            <rotate x="1" angle="90"/>
            <translate y="4"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="12, 12, 12"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.15, 0.15, 0.15"/>
    </emitter>
</scene>
