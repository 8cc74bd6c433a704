<?xml version="1.0" encoding="utf-8"?>
<!-- Two lamps given as black bodies (the form Mitsuba's documentation and exporters write),
     one limited to part of the visible range. -->
<scene version="3.0.0">
    <sensor type="perspective">
        <film type="hdrfilm">
            <integer name="width" value="8"/>
            <integer name="height" value="8"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="rectangle" id="warm">
        <emitter type="area">
            <spectrum type="blackbody" name="radiance">
                <float name="temperature" value="3000"/>
            </spectrum>
        </emitter>
    </shape>
    <shape type="disk" id="cool">
        <emitter type="area">
            <spectrum name="radiance" type="blackbody">
                <float name="temperature" value="6500"/>
                <float name="wavelength_min" value="450"/>
                <float name="wavelength_max" value="700"/>
            </spectrum>
        </emitter>
    </shape>
</scene>
