<?xml version="1.0" encoding="utf-8"?>
<!-- The Mitsuba 3 counterpart of living-room.pbrt. -->
<scene version="3.0.0">
    <default name="spp" value="16"/>
    <integrator type="volpath"/>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, -10, 2" target="0, 0, 1" up="0, 0, 1"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
    </sensor>

    <emitter type="envmap">
        <string name="filename" value="textures/sky.exr"/>
    </emitter>
    <emitter type="spot">
        <float name="cutoff_angle" value="15"/>
    </emitter>

    <bsdf type="roughconductor" id="steel">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.25"/>
    </bsdf>
    <bsdf type="twosided" id="wall">
        <bsdf type="diffuse"/>
    </bsdf>
    <bsdf type="roughplastic" id="plastic">
        <float name="alpha" value="0.1"/>
    </bsdf>

    <shape type="sphere">
        <float name="radius" value="0.25"/>
        <transform name="to_world">
            <translate x="3" y="40" z="5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="100"/>
        </emitter>
    </shape>

    <shape type="sphere">
        <ref id="steel"/>
        <medium type="homogeneous" name="interior">
            <phase type="hg">
                <float name="g" value="0.7"/>
            </phase>
        </medium>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/>
        </transform>
        <ref id="wall"/>
    </shape>
</scene>
