<!-- expect: missing_version.xml:2 | <scene> is missing the version attribute | <scene version="3.0.0"> -->
<scene>
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle"/>
</scene>
