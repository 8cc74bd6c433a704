<!-- expect: unsupported_bsdf.xml:7 | <bsdf type="principled"> | bsdf type 'principled' is not supported yet | supported bsdf types: blendbsdf, bumpmap, conductor, dielectric, diffuse, -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <bsdf type="principled">
      <float name="alpha" value="0.1"/>
    </bsdf>
  </shape>
</scene>
