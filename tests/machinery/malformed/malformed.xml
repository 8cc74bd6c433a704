<!-- expect: malformed.xml:8 | malformed XML | mismatched tag -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <bsdf type="diffuse">
  </shape>
</scene>
