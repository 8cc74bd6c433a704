<!-- expect: unsupported_bsdf.xml:7 | <bsdf type="hair"> | bsdf type 'hair' is not supported yet | supported bsdf types: blendbsdf, bumpmap, conductor, dielectric, diffuse, -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <bsdf type="hair">
      <float name="eumelanin" value="1.3"/>
    </bsdf>
  </shape>
</scene>
