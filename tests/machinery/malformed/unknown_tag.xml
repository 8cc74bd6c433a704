<!-- expect: unknown_tag.xml:8 | <color name="reflectance"> | unknown tag <color> inside <bsdf> | rgb -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <bsdf type="diffuse">
      <color name="reflectance" value="0.5"/>
    </bsdf>
  </shape>
</scene>
