<!-- expect: zero_area_rectangle.xml:7 | <transform name="to_world"> | 'to_world' of the shape 'rectangle' | singular -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle" id="flat">
    <transform name="to_world">
      <scale value="0"/>
    </transform>
  </shape>
</scene>
