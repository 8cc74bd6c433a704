<?xml version="1.0"?>
<!-- A Mitsuba 0.6-era file: camelCase property names, upgraded as Mitsuba 3 upgrades them. -->
<scene version="0.6.0">
    <integrator type="path">
        <integer name="maxDepth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <float name="nearClip" value="0.1"/>
        <transform name="toWorld">
            <lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sampleCount" value="16"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="sphere">
        <bsdf type="diffuse">
            <rgb name="diffuseReflectance" value="0.2, 0.4, 0.6"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0" z="-3"/>
        <bsdf type="dielectric">
            <float name="intIOR" value="1.33"/>
            <float name="extIOR" value="1.0"/>
        </bsdf>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="1"/>
    </emitter>
</scene>
