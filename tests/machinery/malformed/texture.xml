<!-- expect: texture.xml:9 | <string name="filename"> | wood.png: no such image file -->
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
