<!-- expect: two_part_version.xml:2 | <scene version="2.0"> | three parts like 3.0.0 -->
<scene version="2.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
</scene>
