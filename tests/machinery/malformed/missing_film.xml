<!-- expect: missing_film.xml:3 | <sensor type="perspective"> | the sensor has no film | gaussian -->
<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="40"/>
  </sensor>
</scene>
