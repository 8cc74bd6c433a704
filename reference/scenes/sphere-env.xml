<?xml version="1.0" encoding="utf-8"?>
<!--
    Reference scene: a Lambertian sphere under a constant environment. A convex diffuse object
    lit by a uniform sky sees nothing but the sky, so every point of it reflects
    L_o = rho * L_env toward the camera (here (0.56, 0.40, 0.18)) and the background is L_env;
    only the silhouette mixes the two. The sphere is tessellated by our loader; the reference
    renders the same triangles.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="128"/>
    <default name="max_depth" value="-1"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="0.8, 1.2, 4.5" target="0.1, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
            <string name="pixel_format" value="rgb"/>
            <string name="component_format" value="float32"/>
        </film>
    </sensor>

    <emitter type="constant">
        <rgb name="radiance" value="0.7, 0.8, 0.9"/>
    </emitter>

    <shape type="sphere" id="sphere">
        <point name="center" x="0" y="0" z="0"/>
        <float name="radius" value="1"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.5, 0.2"/>
        </bsdf>
    </shape>
</scene>
