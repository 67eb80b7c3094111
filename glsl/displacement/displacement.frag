#version 120
// =====================================================================================
// Displacement mapping - fragment shader
//
// Thesis: Medic 2009, Sec. 2.2 (displacement mapping); the lighting is Sec. 4.1-4.3's
//         (normal map, eq. 4.1.1-4.1.2; Phong, eq. 4.2.1.5; tangent space, eq. 4.3.1).
// Paper:  R. L. Cook, "Shade Trees", SIGGRAPH 1984.
//
// The vertex shader moved the geometry; here the moved surface is shaded as bump mapping
// shades the flat one. With a flat height map nothing moves and the picture is bump
// mapping's (tests/tracers.rs checks it).
// =====================================================================================

// ---- Output mode (the harness defines one; ARCHITECTURE.md, "Output modes") -------------
// none defined: colour; RELIEFLAB_OUTPUT_HIT: (u, v, depth of the hit, height-map
// fetches); RELIEFLAB_OUTPUT_STEPS: (fetches, 0, 0, 1); RELIEFLAB_OUTPUT_NORMAL:
// the shading normal N' at the hit, packed N'/2 + 1/2; RELIEFLAB_OUTPUT_SHADOW:
// the light reaching the hit (1 lit, 0 shadowed). Standalone (glslangValidator,
// other hosts) no mode is defined and the file compiles as colour.

uniform sampler2D color_map;   // material colour (the k_a and k_d of each texel)
uniform sampler2D normal_map;  // RGB = packed tangent-space normal, A = depth (Sec. 5.1)

uniform vec4 ambient;     // i_a: ambient light colour (times k_a = the texel colour)
uniform vec4 diffuse;     // i_d: diffuse light colour (times k_d = the texel colour)
uniform vec4 specular;    // k_s*i_s: colour of the highlight
uniform float shininess;  // alpha: Phong exponent; larger = smaller, sharper highlight

varying vec2 tex_coord;
varying vec3 light_ts;
varying vec3 view_ts;
varying float depth;  // the relief's depth at this point of the moved surface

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
    // The texture coordinate is the polygon's own: bump mapping looks nothing up in the
    // height field (hit output: depth 0, no height fetches).
#if defined(RELIEFLAB_OUTPUT_HIT)
    gl_FragColor = vec4(tex_coord, depth, 1.0);  // one fetch, in the vertex shader
#elif defined(RELIEFLAB_OUTPUT_STEPS)
    gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0);
#elif defined(RELIEFLAB_OUTPUT_NORMAL)
    gl_FragColor = vec4(normalize(texture2D(normal_map, tex_coord).rgb * 2.0 - 1.0) * 0.5 + 0.5, 1.0);
#elif defined(RELIEFLAB_OUTPUT_SHADOW)
    gl_FragColor = vec4(vec3(1.0), 1.0);
#else
    gl_FragColor = vec4(shade(tex_coord, 1.0), 1.0);
#endif
}
