<!-- expect: unsupported_filter.xml:5 | <rfilter type="mitchell"> | rfilter 'mitchell' is not supported | supported: box, gaussian, tent -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm">
      <rfilter type="mitchell"/>
    </film>
  </sensor>
</scene>
