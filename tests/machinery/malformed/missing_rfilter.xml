<!-- expect: missing_rfilter.xml:4 | <film type="hdrfilm"> | the film has no rfilter | default is gaussian | <rfilter type="box"/> -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm">
      <integer name="width" value="64"/>
    </film>
  </sensor>
</scene>
