#version 110
// =====================================================================================
// Parallax mapping with offset limiting - fragment shader
//
// Thesis: Medic 2009, Sec. 5.3 (eq. 5.3.1).
// Paper:  T. Welsh, "Parallax Mapping with Offset Limiting: A Per-Pixel Approximation of Uneven
//         Surfaces", Infiscape Corporation, 2004.
//
// Parallax mapping's offset h' * V.xy / V.z grows without bound as V.z -> 0: at low
// angles texels run together. Welsh drops the division by V.z:
//
//     T_n = T_v + h' * V.xy            (eq. 5.3.1),     h' = h * s + b   (eq. 5.2.2)
//
// With V normalised, |V.xy| <= 1, so the offset never exceeds h' in either texture
// direction: less depth at grazing angles, but no swimming.
//
// Sign convention: V points from the surface toward the eye (tangent space, z out of the
// surface), as in Welsh's paper and the thesis's eq. 5.2.1 ("in the direction of the view
// vector"): a raised texel (h' > 0) takes its colour from nearer the eye. The tracers of
// chapter 6 write the same ray as going *down*, -V.xy / V.z per unit of depth: the
// opposite sign of the same vector, because they move into the relief instead of out.
// =====================================================================================

// ---- Output mode (the harness defines one; ARCHITECTURE.md, "Output modes") -------------
// none defined: colour; RELIEFLAB_OUTPUT_HIT: (u, v, depth of the hit, height-map
// fetches); RELIEFLAB_OUTPUT_STEPS: (fetches, 0, 0, 1); RELIEFLAB_OUTPUT_NORMAL:
// the shading normal N' at the hit, packed N'/2 + 1/2; RELIEFLAB_OUTPUT_SHADOW:
// the light reaching the hit (1 lit, 0 shadowed). Standalone (glslangValidator,
// other hosts) no mode is defined and the file compiles as colour.

// ---- The probe (relieflab inspect; src/render/output.rs, "The probe") ---------------------
// RELIEFLAB_PROBE(kind, uv, ray depth, depth read) reports each height-map fetch in the
// harness's probe mode; everywhere else it is empty and its arguments vanish.
#ifndef RELIEFLAB_PROBE
#define RELIEFLAB_PROBE(kind, uv, ray_depth, map_depth)
#endif

uniform sampler2D color_map;   // material colour
uniform sampler2D normal_map;  // RGB = packed tangent-space normal, A = depth (Sec. 5.1)

uniform vec4 ambient;     // i_a: ambient light colour (times k_a = the texel colour)
uniform vec4 diffuse;     // i_d: diffuse light colour (times k_d = the texel colour)
uniform vec4 specular;    // k_s*i_s: colour of the highlight
uniform float shininess;  // alpha: Phong exponent; larger = smaller, sharper highlight
uniform float scale;      // s of eq. 5.2.2
uniform float bias;       // b of eq. 5.2.2

varying vec2 tex_coord;
varying vec3 light_ts;
varying vec3 view_ts;

// ---- Shading: Phong, eq. 4.2.1.5, the same in every technique -------------------------
// I = k_a*i_a + k_d*dot(L, N')*i_d + k_s*dot(R, V)^alpha*i_s with N' from the normal map at
// the texture coordinate the technique found, so pictures differ only in *where* they
// shade. `lit` scales the direct light: 1 in the open, 0 in a hard shadow (Sec. 6.1.3),
// in between for a soft one.
vec3 shade(vec2 uv, float lit)
{
    // The perturbed normal N': unpack eq. 4.1.2 (x = 2R - 1, ...) and renormalise.
    vec3 n = normalize(texture2D(normal_map, uv).rgb * 2.0 - 1.0);
    vec3 l = normalize(light_ts);  // L: toward the light
    vec3 v = normalize(view_ts);   // V: toward the eye
    vec3 r = reflect(-l, n);       // R: L mirrored about N'
    vec3 albedo = texture2D(color_map, uv).rgb;
    float n_dot_l = max(dot(n, l), 0.0);
    float r_dot_v = max(dot(r, v), 0.0);
    // Addition, not in the thesis: a perturbed normal can face a light that is behind the
    // real surface (l.z < 0); fade the direct light out as the light sets below the
    // geometric horizon.
    float horizon = clamp(4.0 * l.z, 0.0, 1.0) * lit;
    // Addition, not in the thesis: the specular gate step(0, N'.L) - no highlight where the
    // light is behind the perturbed surface (eq. 4.2.1.5 would add one from R.V alone).
    return ambient.rgb * albedo
         + horizon * diffuse.rgb * albedo * n_dot_l
         + horizon * specular.rgb * pow(r_dot_v, shininess) * step(0.0, n_dot_l - 1e-4);
}

void main()
{
    vec3 v = normalize(view_ts);  // V: toward the eye, tangent space, normalised (Sec. 5.3)

    // ---- Eq. 5.2.2: the scaled height at T (height = 1 - the stored depth) -------------
    float depth = texture2D(normal_map, tex_coord).a;
    RELIEFLAB_PROBE(RELIEFLAB_LINEAR, tex_coord, 0.0, depth);  // its one read, at the polygon
    float h = (1.0 - depth) * scale + bias;

    // ---- Eq. 5.3.1: the offset, limited to h' ------------------------------------------
    vec2 uv = tex_coord + h * v.xy;

#if defined(RELIEFLAB_OUTPUT_HIT)
    gl_FragColor = vec4(uv, depth, 1.0);
#elif defined(RELIEFLAB_OUTPUT_STEPS)
    gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0);
#elif defined(RELIEFLAB_OUTPUT_NORMAL)
    gl_FragColor = vec4(normalize(texture2D(normal_map, uv).rgb * 2.0 - 1.0) * 0.5 + 0.5, 1.0);
#elif defined(RELIEFLAB_OUTPUT_SHADOW)
    gl_FragColor = vec4(vec3(1.0), 1.0);
#else
    gl_FragColor = vec4(shade(uv, 1.0), 1.0);
#endif
}
