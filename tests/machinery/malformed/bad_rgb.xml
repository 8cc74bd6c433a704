<!-- expect: bad_rgb.xml:8 | <rgb name="radiance"> | radiance needs 1 or 3 numbers, got 2 -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <emitter type="area">
      <rgb name="radiance" value="1, 2"/>
    </emitter>
  </shape>
</scene>
