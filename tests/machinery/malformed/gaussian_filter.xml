<!-- expect: gaussian_filter.xml:5 | <rfilter type="gaussian"> | only the box filter is | use rfilter type 'box' -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm">
      <rfilter type="gaussian"/>
    </film>
  </sensor>
</scene>
