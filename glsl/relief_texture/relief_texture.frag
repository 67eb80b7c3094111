#version 110
// =====================================================================================
// Relief texture mapping (the original, pre-warping) - fragment shader
//
// Thesis: Medic 2009, Sec. 6.1.1 (Fig. 26: pre-warp, then texture mapping; Fig. 37 the
//         stages); the lighting is Sec. 4.2's Phong (eq. 4.2.1.5).
// Paper:  Oliveira, Bishop, McAllister, "Relief Texture Mapping", SIGGRAPH 2000.
//
// The textures arrive already pre-warped for this frame's camera: looking them up at the
// polygon's own texture coordinate shows each texel where the relief would be seen. The
// paper maps colours only; relieflab warps the normal map with them, so the relief is lit
// like the other techniques. Texels the warp left empty (past the relief's edges) are
// discarded.
// =====================================================================================

// ---- Output mode (the harness defines one; ARCHITECTURE.md, "Output modes") -------------
// none defined: colour; RELIEFLAB_OUTPUT_HIT: (u, v, depth of the source texel shown,
// fetches = 1); RELIEFLAB_OUTPUT_STEPS: (1, 0, 0, 1); RELIEFLAB_OUTPUT_NORMAL:
// the pre-warped normal, packed N/2 + 1/2; RELIEFLAB_OUTPUT_SHADOW: 1 (no
// shadows). Standalone (glslangValidator, other hosts) no mode is defined and the file
// compiles as colour.

uniform sampler2D warped_color;   // the material's colour, pre-warped
uniform sampler2D warped_normal;  // its normal map (eq. 4.1.1-4.1.2), pre-warped
uniform sampler2D warped_source;  // (u_s, v_s, depth, 1) of each pre-warped texel; -1: none

uniform vec4 ambient;     // i_a: ambient light colour
uniform vec4 diffuse;     // i_d: diffuse light colour
uniform vec4 specular;    // k_s*i_s: colour of the highlight
uniform float shininess;  // alpha: Phong exponent

varying vec2 tex_coord;
varying vec3 light_ts;
varying vec3 view_ts;

void main()
{
    vec4 texel = texture2D(warped_color, tex_coord);
    // An empty texel (alpha 0), or the edge between it and a full one.
    if (texel.a < 0.5) {
        discard;
    }
    vec3 n = normalize(texture2D(warped_normal, tex_coord).rgb * 2.0 - 1.0);
    vec3 l = normalize(light_ts);
    vec3 v = normalize(view_ts);
    vec3 r = reflect(-l, n);
    float n_dot_l = max(dot(n, l), 0.0);
    float r_dot_v = max(dot(r, v), 0.0);
    // Addition, as in the other techniques: fade the light out below the horizon.
    float horizon = clamp(4.0 * l.z, 0.0, 1.0);
    vec3 colour = ambient.rgb * texel.rgb
                + horizon * diffuse.rgb * texel.rgb * n_dot_l
                + horizon * specular.rgb * pow(r_dot_v, shininess) * step(0.0, n_dot_l - 1e-4);
#if defined(RELIEFLAB_OUTPUT_HIT)
    vec4 source = texture2D(warped_source, tex_coord);
    gl_FragColor = vec4(source.xyz, 1.0);
#elif defined(RELIEFLAB_OUTPUT_STEPS)
    gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0);
#elif defined(RELIEFLAB_OUTPUT_NORMAL)
    gl_FragColor = vec4(n * 0.5 + 0.5, 1.0);
#elif defined(RELIEFLAB_OUTPUT_SHADOW)
    gl_FragColor = vec4(vec3(1.0), 1.0);
#else
    gl_FragColor = vec4(colour, 1.0);
#endif
}
