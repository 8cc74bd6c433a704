<!-- expect: stretched_sphere.xml:7 | <transform name="to_world"> | non-uniform scaling or shear | use an obj or ply mesh -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="sphere">
    <transform name="to_world">
      <scale x="1" y="2" z="1"/>
    </transform>
  </shape>
</scene>
