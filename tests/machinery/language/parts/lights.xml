<scene version="3.0.0">
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.4"/>
            <rotate x="1" angle="90"/>
            <translate y="1.4"/>
        </transform>
        <emitter type="area">
            <!-- a constant spectrum on an emitter is a flat emission spectrum, not an rgb gray -->
            <spectrum name="radiance" value="8"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <spectrum name="radiance" value="400:0.1, 500:0.2, 600:0.3, 700:0.2"/>
    </emitter>
</scene>
