<?xml version="1.0"?>
<!-- A tube between two points, a directional sun and a sky, seen by an orthographic camera. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>
    <sensor type="orthographic">
        <transform name="to_world">
            <scale x="1.6" y="1.6" z="1"/>
            <lookat origin="3, 2, 4" target="0, 0, 0.5" up="0, 0, 1"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="40"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="cylinder">
        <point name="p0" value="0, 0, 0"/>
        <point name="p1" value="0.2, 0, 1.2"/>
        <float name="radius" value="0.5"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.5, 0.3"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.4"/>
        </bsdf>
    </shape>
    <emitter type="directional">
        <vector name="direction" value="-1, -0.5, -2"/>
        <rgb name="irradiance" value="2"/>
    </emitter>
    <emitter type="constant">
        <rgb name="radiance" value="0.3"/>
    </emitter>
</scene>
