<!-- expect: old_version.xml:2 | <scene version="0.6.0"> | only Mitsuba 2.x and 3.x -->
<scene version="0.6.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
</scene>
