<scene version="3.0.0">
  <!-- a crop window with a shifted principal point, as Mitsuba users write them -->
  <default name="spp" value="64"/>
  <integrator type="path"><integer name="max_depth" value="3"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="50"/>
    <float name="principal_point_offset_x" value="0.15"/>
    <float name="principal_point_offset_y" value="-0.1"/>
    <transform name="to_world"><lookat origin="0, -4, 2" target="0, 0, 0.4" up="0, 0, 1"/></transform>
    <film type="hdrfilm">
      <integer name="width" value="32"/><integer name="height" value="24"/>
      <integer name="crop_offset_x" value="6"/><integer name="crop_offset_y" value="4"/>
      <integer name="crop_width" value="16"/><integer name="crop_height" value="12"/>
      <rfilter type="box"/>
    </film>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
  </sensor>
  <!-- exact shapes only: a cube is the same triangles in both renderers (a sphere is
       tessellated here and analytic in Mitsuba) -->
  <shape type="cube"><transform name="to_world"><scale value="0.4"/><rotate z="1" angle="30"/>
      <translate value="0.3, 0, 0.4"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.2"/></bsdf></shape>
  <shape type="cube"><transform name="to_world"><scale value="0.3"/><translate value="-0.7, 0.2, 0.3"/></transform></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="3"/></transform></shape>
  <emitter type="constant"><rgb name="radiance" value="0.4"/></emitter>
  <shape type="rectangle"><transform name="to_world"><scale value="0.5"/><lookat origin="1, -1, 3" target="0, 0, 0" up="0, 0, 1"/></transform>
    <emitter type="area"><rgb name="radiance" value="8"/></emitter></shape>
</scene>
