<!-- expect: unknown_plugin.xml:6 | <shape type="teapot"> | unknown shape type 'teapot' | cube, cylinder, disk, instance, obj, ply, rectangle, serialized, shapegroup, sphere -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="teapot"/>
</scene>
