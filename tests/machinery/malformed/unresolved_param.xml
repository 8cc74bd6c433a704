<!-- expect: unresolved_param.xml:5 | <integer name="sample_count"> | undefined parameter $spp | <default name="spp" -->
<scene version="3.0.0">
  <sensor type="perspective">
    <sampler type="independent">
      <integer name="sample_count" value="$spp"/>
    </sampler>
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
</scene>
