<!-- expect: bad_fov_axis.xml:5 | <string name="fov_axis"> | 'z' is not a valid fov_axis | x, y, diagonal, smaller, larger -->
<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <string name="fov_axis" value="z"/>
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
</scene>
