<!-- expect: unexpected_attribute.xml:4 | <float name="fov"> | unexpected attribute 'units' on <float> -->
<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="40" units="degrees"/>
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
</scene>
