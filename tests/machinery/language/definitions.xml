<?xml version="1.0" encoding="utf-8"?>
<!-- Objects defined once at the top level and used by reference, the way exporters and
     Mitsuba's own example scenes write them: a checkerboard texture shared by two materials,
     an area emitter defined apart from the shape that refs it, and a material defined here
     but used by the included stage (parts/stage.xml). -->
<scene version="3.0.0">
    <texture type="checkerboard" id="checks">
        <rgb name="color0" value="0.2, 0.3, 0.6"/>
        <rgb name="color1" value="0.8, 0.7, 0.4"/>
        <transform name="to_uv">
            <scale x="4" y="4"/>
        </transform>
    </texture>

    <bsdf type="diffuse" id="object_bsdf">
        <ref name="reflectance" id="checks"/>
    </bsdf>

    <emitter type="area" id="lamp">
        <rgb name="radiance" value="6, 5, 4"/>
    </emitter>

    <shape type="rectangle" id="ceiling_lamp">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate x="1" angle="180"/>
            <translate z="2.5"/>
        </transform>
        <ref id="lamp"/>
    </shape>

    <include filename="parts/stage.xml"/>
</scene>
