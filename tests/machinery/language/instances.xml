<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="3"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0, -4, 2" target="0, 0, 0.4" up="0, 0, 1"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/><rfilter type="box"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <shape type="shapegroup" id="thing">
    <shape type="sphere"><point name="center" value="0, 0, 0.3"/><float name="radius" value="0.3"/>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.2"/></bsdf></shape>
    <shape type="rectangle"><transform name="to_world"><scale value="0.4"/><rotate x="1" angle="60"/><translate value="0.5, 0, 0.3"/></transform>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.7, 0.3"/></bsdf></shape>
  </shape>
  <shape type="instance"><ref id="thing"/><transform name="to_world"><translate value="-0.8, 0, 0"/></transform></shape>
  <shape type="instance"><ref id="thing"/><transform name="to_world"><scale value="-1, 1, 1.3"/><rotate z="1" angle="30"/><translate value="0.8, 0.3, 0"/></transform></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="3"/></transform></shape>
  <emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>
  <shape type="rectangle"><transform name="to_world"><scale value="0.5"/><lookat origin="1, -1, 3" target="0, 0, 0" up="0, 0, 1"/></transform>
    <emitter type="area"><rgb name="radiance" value="8"/></emitter></shape>
</scene>
