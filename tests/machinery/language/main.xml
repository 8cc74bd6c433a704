<?xml version="1.0" encoding="utf-8"?>
<!-- A scene laid out the way Mitsuba users share them: a search path for the meshes, materials
     and lights in included files (one nested, found next to the file that includes it), an
     alias, spectra as wavelength:value pairs and from a .spd file, a version 2 header. -->
<scene version="2.1.0">
    <path value="meshes"/>
    <default name="spp" value="64"/>
    <default name="res" value="32"/>

    <include filename="parts/materials.xml"/>
    <alias id="red" as="left_wall"/>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/>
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

    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>

    <!-- found through <path value="meshes"/>, not next to this file -->
    <shape type="obj">
        <string name="filename" value="quad.obj"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world">
            <scale value="2"/>
            <translate z="-1"/>
        </transform>
        <ref id="gray"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1.5"/>
        </transform>
        <ref id="left_wall"/>
    </shape>
    <shape type="sphere">
        <float name="radius" value="0.5"/>
        <point name="center" x="0.3" y="-0.2" z="0"/>
        <bsdf type="diffuse">
            <spectrum name="reflectance" filename="spectra/green.spd"/>
        </bsdf>
    </shape>

    <include filename="parts/lights.xml"/>
</scene>
