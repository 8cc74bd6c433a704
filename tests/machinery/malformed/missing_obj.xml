<!-- expect: missing_obj.xml:7 | <string name="filename"> | cannot read obj file 'does-not-exist.obj': file not found -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="obj">
    <string name="filename" value="does-not-exist.obj"/>
  </shape>
</scene>
