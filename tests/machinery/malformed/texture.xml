<!-- expect: texture.xml:8 | <texture type="bitmap" name="reflectance"> | textures ('bitmap') are not supported -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <bsdf type="diffuse">
      <texture type="bitmap" name="reflectance">
        <string name="filename" value="wood.png"/>
      </texture>
    </bsdf>
  </shape>
</scene>
