<!-- expect: bad_boolean.xml:7 | <boolean name="flip_normals"> | could not parse 'yes' as a boolean -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <boolean name="flip_normals" value="yes"/>
  </shape>
</scene>
