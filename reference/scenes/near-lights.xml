<?xml version="1.0" encoding="utf-8"?>
<!--
    Bench scene (issue 12, light sampling by solid angle): large lights near the surfaces they
    light, where a light's area density r²/(A·|cos θ_light|) varies strongly across it. A grey
    diffuse floor and back wall; a 1.4 × 1.0 panel light 0.35 above the floor, facing down
    (seen from the floor under it, A/d² is up to 11: the spherical rectangle's case); a sphere
    light of radius 0.45 just above the floor (area sampling wastes the half of its points on
    the far side: the cone's case). max_depth 4.
-->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="width" value="64"/>
    <default name="height" value="64"/>
    <default name="max_depth" value="4"/>

    <integrator type="path"><integer name="max_depth" value="$max_depth"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world"><lookat origin="0, -3.2, 1.4" target="0, 0, 0.4" up="0, 0, 1"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/><integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.7, 0.7, 0.7"/></bsdf>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="90"/><translate value="0, 1.5, 0"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.7" y="0.5"/><rotate x="1" angle="180"/><translate value="-0.6, 0.3, 0.35"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="3, 3, 3"/></emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.8" y="0.4" z="0.55"/>
        <float name="radius" value="0.45"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="4, 4, 4"/></emitter>
    </shape>
</scene>
