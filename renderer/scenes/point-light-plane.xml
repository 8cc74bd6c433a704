<?xml version="1.0" encoding="utf-8"?>
<!--
    A diffuse square [-1, 1]^2 in the plane z = 0 (reflectance rho = 0.5) lit by a point light of
    intensity I = 10 W/sr at height h = 1 above its centre. At a point at distance d from the
    foot of the light, cos(theta) = h / r and r^2 = h^2 + d^2, so the irradiance is
    E = I h / r^3 and the reflected radiance is L = (rho / pi) E, seen from the camera above.
    Point lights are reached only by light sampling (a delta in position).
-->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <default name="res" value="64"/>

    <integrator type="path">
        <integer name="max_depth" value="2"/>
    </integrator>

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

    <emitter type="point">
        <point name="position" x="0" y="0" z="1"/>
        <rgb name="intensity" value="10, 10, 10"/>
    </emitter>

    <shape type="rectangle" id="plane">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>
</scene>
