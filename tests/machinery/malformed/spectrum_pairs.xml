<!-- expect: spectrum_pairs.xml:8 | <spectrum name="reflectance"> | wavelengths of a spectrum must be strictly increasing -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <bsdf type="diffuse">
      <spectrum name="reflectance" value="400:0.1, 700:0.4, 500:0.8"/>
    </bsdf>
  </shape>
</scene>
