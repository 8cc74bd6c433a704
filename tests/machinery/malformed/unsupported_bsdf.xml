<!-- expect: roughconductor.xml:7 | <bsdf type="roughconductor"> | bsdf type 'roughconductor' is not supported yet | supported bsdf types: diffuse, twosided -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <bsdf type="roughconductor">
      <float name="alpha" value="0.1"/>
    </bsdf>
  </shape>
</scene>
