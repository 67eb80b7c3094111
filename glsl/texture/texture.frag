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

// ---- Output mode (inserted by the harness; DESIGN.md Sec. 3) -----------------------------
// 0 = colour; 1 = hit: (u, v, depth of the hit, height-map fetches); 2 = steps: (fetches,
// 0, 0, 1); 3 = normal: the shading normal N' at the hit, packed N'/2 + 1/2; 4 = shadow:
// the light reaching the hit (1 lit, 0 shadowed). Standalone (glslangValidator, other
// hosts) the file compiles as colour.
#ifndef RELIEFLAB_OUTPUT
#define RELIEFLAB_OUTPUT 0
#endif

uniform sampler2D color_map;  // the material's colour texture (color.png)

varying vec2 tex_coord;

void main()
{
    // Hit output: the polygon's own coordinate, depth 0, no height-map fetches.
#if RELIEFLAB_OUTPUT == 1
    gl_FragColor = vec4(tex_coord, 0.0, 0.0);
#elif RELIEFLAB_OUTPUT == 2
    gl_FragColor = vec4(0.0, 0.0, 0.0, 1.0);
#elif RELIEFLAB_OUTPUT == 3
    gl_FragColor = vec4(vec3(0.5, 0.5, 1.0)  /* no normal map: the polygon's own normal */, 1.0);
#elif RELIEFLAB_OUTPUT == 4
    gl_FragColor = vec4(vec3(1.0), 1.0);
#else
    gl_FragColor = vec4(texture2D(color_map, tex_coord).rgb, 1.0);
#endif
}
