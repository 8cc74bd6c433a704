<!-- expect: missing_include.xml:6 | <include> | cannot read the scene file | nowhere.xml -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <include filename="nowhere.xml"/>
</scene>
