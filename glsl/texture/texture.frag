#version 110
// =====================================================================================
// Texture mapping - fragment shader
//
// Thesis: Medic 2009, Sec. 2 and Table 1 (Sec. 8). Paper: Catmull 1974.
//
// The colour is the texel at the interpolated coordinate, nothing more: no light, so the
// surface looks painted on. Compare it with bump mapping (Sec. 4.2), which keeps these very
// texture coordinates but lights every fragment with a normal from the normal map.
// =====================================================================================

// ---- Output mode (the harness defines one; ARCHITECTURE.md, "Output modes") -------------
// none defined: colour; RELIEFLAB_OUTPUT_HIT: (u, v, depth of the hit, height-map
// fetches); RELIEFLAB_OUTPUT_STEPS: (fetches, 0, 0, 1); RELIEFLAB_OUTPUT_NORMAL:
// the shading normal N' at the hit, packed N'/2 + 1/2; RELIEFLAB_OUTPUT_SHADOW:
// the light reaching the hit (1 lit, 0 shadowed). Standalone (glslangValidator,
// other hosts) no mode is defined and the file compiles as colour.

uniform sampler2D color_map;  // the material's colour texture (color.png)

varying vec2 tex_coord;

void main()
{
    // Hit output: the polygon's own coordinate, depth 0, no height-map fetches.
#if defined(RELIEFLAB_OUTPUT_HIT)
    gl_FragColor = vec4(tex_coord, 0.0, 0.0);
#elif defined(RELIEFLAB_OUTPUT_STEPS)
    gl_FragColor = vec4(0.0, 0.0, 0.0, 1.0);
#elif defined(RELIEFLAB_OUTPUT_NORMAL)
    gl_FragColor = vec4(vec3(0.5, 0.5, 1.0)  /* no normal map: the polygon's own normal */, 1.0);
#elif defined(RELIEFLAB_OUTPUT_SHADOW)
    gl_FragColor = vec4(vec3(1.0), 1.0);
#else
    gl_FragColor = vec4(texture2D(color_map, tex_coord).rgb, 1.0);
#endif
}
