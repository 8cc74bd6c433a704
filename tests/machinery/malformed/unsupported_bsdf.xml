<!-- expect: unsupported_bsdf.xml:7 | <bsdf type="roughplastic"> | bsdf type 'roughplastic' is not supported yet | supported bsdf types: conductor, dielectric, diffuse, roughconductor, twosided -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <bsdf type="roughplastic">
      <float name="alpha" value="0.1"/>
    </bsdf>
  </shape>
</scene>
