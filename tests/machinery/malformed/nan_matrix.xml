<!-- expect: nan_matrix.xml:8 | <matrix> | 'nan' is not finite -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world">
      <matrix value="1 0 0 0  0 1 0 0  0 0 1 nan  0 0 0 1"/>
    </transform>
  </shape>
</scene>
