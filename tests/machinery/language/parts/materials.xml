<scene version="3.0.0">
    <!-- spectra: reflectance as wavelength:value pairs -->
    <bsdf type="diffuse" id="gray">
        <spectrum name="reflectance" value="400:0.5, 500:0.5, 600:0.5, 700:0.5"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <spectrum name="reflectance" value="400:0.05, 550:0.1, 600:0.6, 700:0.7"/>
    </bsdf>
    <!-- inside an included file, a spectrum file is looked up from the including file's folder
         (here: main.xml's), as Mitsuba does; not from this file's own folder -->
    <bsdf type="twosided" id="blueish">
        <bsdf type="diffuse">
            <spectrum name="reflectance" filename="parts/spectra/blue.spd"/>
        </bsdf>
    </bsdf>
</scene>
