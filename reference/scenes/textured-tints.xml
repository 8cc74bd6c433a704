<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene (materials): textured specular tints and a mesh_attribute reflectance under
    the sky envmap of envmap-spheres, all on flat shapes (no tessellation error against
    Mitsuba's analytic surfaces). Left: a mirror (conductor, material none) whose
    specular_reflectance is an 8-bit sRGB bitmap (maps/tiles.png, repeated 2x2 by to_uv).
    Middle: a glass cube (dielectric, eta 1.5) whose specular_transmittance is the same bitmap,
    per face in Mitsuba's cube parameterisation. Right: a PLY plate with uchar vertex colours
    read by mesh_attribute vertex_color (scale 1/255: Mitsuba does not divide by 255) as a
    diffuse reflectance.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="96"/>
    <default name="height" value="64"/>
    <default name="max_depth" value="8"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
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

    <shape type="rectangle" id="tinted-mirror">
        <transform name="to_world">
            <scale value="0.4"/>
            <lookat origin="-1.0, 0, 0" target="-0.8, 0.5, 1" up="0, 1, 0"/>
        </transform>
        <bsdf type="conductor">
            <string name="material" value="none"/>
            <texture type="bitmap" name="specular_reflectance">
                <string name="filename" value="maps/tiles.png"/>
                <transform name="to_uv">
                    <scale x="2" y="2"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="cube" id="tinted-glass">
        <transform name="to_world">
            <scale value="0.34"/>
            <rotate x="1" angle="20"/>
            <rotate y="1" angle="35"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <texture type="bitmap" name="specular_transmittance">
                <string name="filename" value="maps/tiles.png"/>
            </texture>
        </bsdf>
    </shape>

    <shape type="ply" id="coloured-plate">
        <string name="filename" value="maps/coloured-plate.ply"/>
        <transform name="to_world">
            <scale value="0.4"/>
            <lookat origin="1.0, 0, 0" target="1.2, 0.6, 1" up="0, 1, 0"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="mesh_attribute" name="reflectance">
                <string name="name" value="vertex_color"/>
                <float name="scale" value="0.00392156862745098"/>
            </texture>
        </bsdf>
    </shape>
</scene>
