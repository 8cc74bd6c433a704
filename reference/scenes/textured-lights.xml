<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene (emitters): a diffuse floor lit by three textured lights, seen from above.
    Back: a rectangle whose area emitter's radiance is a bitmap (maps/lamp.exr, 16x16, up to
    ~7 W/(m²·sr), a dark corner), facing the camera and the floor: its texture is looked up at
    camera hits (eval), at the points NEE draws by its luminance, and in MIS's density for the
    BSDF rays that hit it. Left: a spot light projecting maps/slide.exr over its cutoff cone.
    Right: a projector with the same slide (Mitsuba's normalisation: irradiance π·scale·T on its
    unit plane). No environment: everything the floor receives comes from the three lights.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="96"/>
    <default name="height" value="64"/>
    <default name="max_depth" value="3"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 3.3, 4.0" target="0, 0.2, -0.4" up="0, 1, 0"/>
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

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
        </bsdf>
    </shape>

    <shape type="rectangle" id="lamp">
        <transform name="to_world">
            <scale x="0.8" y="0.5"/>
            <lookat origin="0, 1.0, -1.6" target="0, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <emitter type="area">
            <texture type="bitmap" name="radiance">
                <string name="filename" value="maps/lamp.exr"/>
            </texture>
        </emitter>
    </shape>

    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="-1.5, 2.0, 0.7" target="-1.45, 0, 0.6" up="0, 0, -1"/>
        </transform>
        <rgb name="intensity" value="6, 6, 6"/>
        <float name="cutoff_angle" value="28"/>
        <texture type="bitmap" name="texture">
            <string name="filename" value="maps/slide.exr"/>
        </texture>
    </emitter>

    <emitter type="projector">
        <transform name="to_world">
            <lookat origin="1.4, 2.2, 0.8" target="1.4, 0, 0.6" up="0, 0, -1"/>
        </transform>
        <float name="fov" value="32"/>
        <float name="scale" value="1.5"/>
        <texture type="bitmap" name="irradiance">
            <string name="filename" value="maps/slide.exr"/>
        </texture>
    </emitter>
</scene>
