<!-- expect: bad_number.xml:4 | <float name="fov"> | could not parse fov '1.0.0' as a number -->
<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="1.0.0"/>
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
</scene>
