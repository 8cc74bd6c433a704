<!-- expect: unknown_property.xml:8 | <float name="roughness"> | unknown property 'roughness' for the bsdf 'diffuse' | it takes: reflectance -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <bsdf type="diffuse">
      <float name="roughness" value="0.1"/>
    </bsdf>
  </shape>
</scene>
