<!-- expect: missing_include.xml:6 | <include> | cannot read the included file | nowhere.xml -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <include filename="nowhere.xml"/>
</scene>
