<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene for chapter 8: a glass sphere (smooth dielectric, η = 1.5) filled with a
    scattering medium (homogeneous, forward-scattering HG, a coloured albedo) on a diffuse floor
    under a constant environment. The glass is a real surface, not a null boundary: a path
    refracts into the sphere, enters its interior medium, scatters there and refracts out; NEE
    from inside the glass is blocked by it, so the fog is lit only through refraction paths.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <default name="max_depth" value="16"/>

    <integrator type="volpath">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <medium type="homogeneous" id="fog">
        <float name="sigma_t" value="2.0"/>
        <rgb name="albedo" value="0.95, 0.8, 0.6"/>
        <phase type="hg">
            <float name="g" value="0.3"/>
        </phase>
    </medium>

    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 4.5" target="0, 0.7, 0" up="0, 1, 0"/>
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
        <point name="center" x="0" y="0.8" z="0"/>
        <float name="radius" value="0.8"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
        <ref name="interior" id="fog"/>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="1.0, 1.0, 1.0"/>
    </emitter>
</scene>
