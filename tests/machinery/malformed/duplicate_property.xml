<!-- expect: duplicate_property.xml:5 | <float name="fov"> | the property 'fov' is given twice -->
<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <float name="fov" value="50"/>
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
</scene>
