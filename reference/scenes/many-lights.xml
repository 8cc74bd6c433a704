<?xml version="1.0" encoding="utf-8"?>
<!--
    Bench scene (issue 12): a room floor with two boxes and a sphere, lit only by 120 small
    square area lights (side 0.08) hanging in a 12 x 10 grid 1.6 above the floor, each facing
    down with its own colour (hues around the circle) and power (radiance 8 to 24). Every light
    is its own emitter, so choosing which light to sample matters; each is small, so the noise
    comes from the many sharp shadows. The lights are listed row by row (x from -1.65 to 1.65,
    z from -1.35 to 1.35 in steps of 0.3).
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="128"/>
    <default name="height" value="128"/>
    <default name="max_depth" value="6"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 1.1, 3.6" target="0, 0.2, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="grey">
        <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
    </bsdf>
    <bsdf type="diffuse" id="warm">
        <rgb name="reflectance" value="0.7, 0.5, 0.3"/>
    </bsdf>
    <bsdf type="diffuse" id="black">
        <rgb name="reflectance" value="0, 0, 0"/>
    </bsdf>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="2.5"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle" id="back-wall">
        <transform name="to_world">
            <scale value="2.5"/>
            <translate value="0, 2.5, -2.5"/>
        </transform>
        <ref id="grey"/>
    </shape>
    <shape type="cube" id="tall-box">
        <transform name="to_world">
            <scale value="0.3, 0.6, 0.3"/>
            <rotate y="1" angle="25"/>
            <translate value="-0.8, 0.6, -0.4"/>
        </transform>
        <ref id="warm"/>
    </shape>
    <shape type="cube" id="low-box">
        <transform name="to_world">
            <scale value="0.35, 0.2, 0.35"/>
            <rotate y="1" angle="-15"/>
            <translate value="0.9, 0.2, 0.2"/>
        </transform>
        <ref id="grey"/>
    </shape>
    <shape type="sphere" id="ball">
        <point name="center" x="0.05" y="0.35" z="0.6"/>
        <float name="radius" value="0.35"/>
        <ref id="warm"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.65, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="8.000, 3.200, 3.200"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.35, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.680, 11.042, 19.200"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.05, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.602, 12.800, 5.120"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.75, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="24.000, 9.600, 22.206"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.45, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.040, 17.600, 15.834"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.15, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.200, 8.116, 4.480"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.15, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="12.310, 8.960, 22.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.45, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="6.809, 16.000, 6.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.75, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.600, 3.840, 5.766"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.05, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="8.320, 16.134, 20.800"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.35, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="13.691, 14.400, 5.760"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.65, 1.6, -1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="6.993, 3.200, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.65, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.680, 19.200, 13.422"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.35, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="12.800, 6.707, 5.120"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.05, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.600, 10.826, 24.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.75, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.020, 17.600, 7.040"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.45, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.200, 4.480, 8.974"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.15, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="8.960, 21.870, 22.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.15, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="16.000, 13.578, 6.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.45, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="6.466, 3.840, 9.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.75, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="8.320, 20.800, 10.368"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.05, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="14.400, 5.760, 6.864"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.35, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="3.200, 5.214, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.65, 1.6, -1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="15.874, 19.200, 7.680"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.65, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="12.776, 5.120, 12.800"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.35, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.600, 24.000, 19.754"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.05, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="17.600, 11.404, 7.040"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.75, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="5.296, 4.480, 11.200"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.45, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.249, 22.400, 8.960"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.15, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="16.000, 6.400, 10.836"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.15, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="3.840, 8.182, 9.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.45, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="20.800, 20.230, 8.320"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.75, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.484, 5.760, 14.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.05, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="3.200, 8.000, 4.980"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.35, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="19.200, 8.589, 7.680"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.65, 1.6, -0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="5.120, 6.755, 12.800"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.65, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="16.867, 24.000, 9.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.35, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="17.600, 7.040, 15.450"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.05, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="4.480, 11.200, 10.607"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.75, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="22.400, 17.292, 8.960"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.45, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.550, 6.400, 16.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.15, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="3.840, 9.600, 4.050"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.15, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="20.800, 8.320, 11.508"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.45, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="5.760, 10.488, 14.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.75, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.227, 8.000, 3.200"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.05, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="17.693, 7.680, 19.200"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.35, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="5.120, 12.800, 9.554"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.65, 1.6, -0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="24.000, 13.712, 9.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.65, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.040, 7.106, 17.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.35, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="6.482, 11.200, 4.480"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.05, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="22.400, 8.960, 16.887"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.75, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="6.400, 14.863, 16.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.45, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.600, 8.601, 3.840"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.15, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="14.994, 8.320, 20.800"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.15, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="5.760, 14.400, 7.860"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.45, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="8.000, 3.200, 3.434"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.75, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.680, 11.604, 19.200"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.05, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.977, 12.800, 5.120"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.35, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="24.000, 9.600, 22.908"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.65, 1.6, -0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.040, 17.600, 15.320"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.65, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.200, 7.788, 4.480"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.35, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.654, 8.960, 22.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.05, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.277, 16.000, 6.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.75, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.600, 3.840, 6.047"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.45, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="8.320, 16.743, 20.800"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.15, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="14.113, 14.400, 5.760"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.15, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="6.759, 3.200, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.45, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.680, 19.200, 12.860"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.75, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="12.800, 6.332, 5.120"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.05, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.600, 11.528, 24.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.35, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.536, 17.600, 7.040"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.65, 1.6, 0.15"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.200, 4.480, 9.302"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.65, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="8.960, 22.400, 22.275"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.35, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="16.000, 13.109, 6.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.05, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="6.185, 3.840, 9.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.75, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="8.320, 20.800, 9.759"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.45, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="14.400, 5.760, 7.285"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.15, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="3.200, 5.448, 8.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.15, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="16.436, 19.200, 7.680"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.45, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="12.402, 5.120, 12.800"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.75, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.600, 24.000, 19.051"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.05, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="17.600, 10.889, 7.040"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.35, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="4.969, 4.480, 11.200"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.65, 1.6, 0.45"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.904, 22.400, 8.960"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.65, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="16.000, 6.400, 11.304"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.35, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="3.840, 8.463, 9.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.05, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="20.800, 19.621, 8.320"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.75, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.063, 5.760, 14.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.45, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="3.200, 8.000, 4.745"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.15, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="19.200, 8.027, 7.680"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.15, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="5.120, 7.129, 12.800"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.45, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="17.570, 24.000, 9.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.75, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="17.600, 7.040, 15.966"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.05, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="4.480, 11.200, 10.279"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.35, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="22.400, 16.637, 8.960"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.65, 1.6, 0.75"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.082, 6.400, 16.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.65, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="3.912, 9.600, 3.840"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.35, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="20.800, 8.320, 12.116"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.05, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="5.760, 10.910, 14.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.75, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.462, 8.000, 3.200"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.45, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="17.131, 7.680, 19.200"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.15, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="5.120, 12.800, 9.180"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.15, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="24.000, 13.010, 9.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.45, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.040, 7.621, 17.600"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.75, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="6.810, 11.200, 4.480"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.05, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="22.400, 8.960, 17.542"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.35, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="6.400, 15.332, 16.000"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.65, 1.6, 1.05"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.600, 8.320, 3.840"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.65, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="14.386, 8.320, 20.800"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.35, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="5.760, 14.400, 7.438"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-1.05, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="8.000, 3.200, 3.668"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.75, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.680, 12.165, 19.200"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.45, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="10.351, 12.800, 5.120"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="-0.15, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="24.000, 9.600, 23.610"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.15, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.040, 17.600, 14.804"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.45, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="11.200, 7.460, 4.480"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="0.75, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="10.998, 8.960, 22.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.05, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="7.745, 16.000, 6.400"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.35, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="9.600, 3.840, 6.328"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.04"/>
            <rotate x="1" angle="90"/>
            <translate value="1.65, 1.6, 1.35"/>
        </transform>
        <ref id="black"/>
        <emitter type="area"><rgb name="radiance" value="8.320, 17.352, 20.800"/></emitter>
    </shape>
</scene>
