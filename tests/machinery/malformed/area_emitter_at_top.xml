<!-- expect: area_emitter_at_top.xml:6 | <emitter type="area"> | must be attached to a shape -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <emitter type="area"/>
</scene>
