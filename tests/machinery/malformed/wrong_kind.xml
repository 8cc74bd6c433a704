<!-- expect: wrong_kind.xml:6 | <bsdf type="rectangle" id="r"> | 'rectangle' is a shape type, not a bsdf type -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <bsdf type="rectangle" id="r"/>
</scene>
