<!-- expect: negative_radius.xml:7 | <float name="radius"> | 'radius' must be positive -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="sphere">
    <float name="radius" value="-1"/>
  </shape>
</scene>
