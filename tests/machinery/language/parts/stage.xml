<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, -3.5, 2.2" target="0, 0, 0.5" up="0, 0, 1"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="24"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant">
        <rgb name="radiance" value="0.2"/>
    </emitter>
    <!-- the material comes from the including file -->
    <shape type="sphere">
        <point name="center" x="0" y="0" z="0.7"/>
        <float name="radius" value="0.7"/>
        <ref id="object_bsdf"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
        </transform>
        <bsdf type="diffuse">
            <ref name="reflectance" id="checks"/>
        </bsdf>
    </shape>
</scene>
