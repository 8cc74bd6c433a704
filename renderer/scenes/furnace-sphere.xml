<?xml version="1.0" encoding="utf-8"?>
<!--
    A white-furnace test. A convex diffuse sphere of reflectance rho under a uniform sky of
    radiance L sees only the sky, so every point of it reflects L_o = rho * L (here 0.5) toward
    the camera, whatever the lighting integral's estimator; the background is L (here 1).
    Needs max_depth >= 2 (one bounce to reach the sky).
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="64"/>
    <default name="max_depth" value="8"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world">
            <lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>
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

    <emitter type="constant">
        <rgb name="radiance" value="1, 1, 1"/>
    </emitter>

    <shape type="sphere" id="sphere">
        <point name="center" x="0" y="0" z="0"/>
        <float name="radius" value="1"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>
</scene>
