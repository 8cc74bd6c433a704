<!-- expect: second_sensor.xml:6 | <sensor type="perspective" id="other"> | a second sensor | second_sensor.xml:3 -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <sensor type="perspective" id="other">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
</scene>
