<!-- expect: integer_not_int.xml:5 | <integer name="sample_count"> | could not parse '1.5' as an integer -->
<scene version="3.0.0">
  <sensor type="perspective">
    <sampler type="independent">
      <integer name="sample_count" value="1.5"/>
    </sampler>
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
</scene>
