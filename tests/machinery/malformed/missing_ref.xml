<!-- expect: missing_ref.xml:10 | <ref id="nothere"> | reference to an unknown id 'nothere' | ids defined: white -->
<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <bsdf type="diffuse" id="white">
    <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
  </bsdf>
  <shape type="rectangle">
    <ref id="nothere"/>
  </shape>
</scene>
