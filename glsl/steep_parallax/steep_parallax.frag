#version 110
// =====================================================================================
// Steep parallax mapping - fragment shader
//
// Thesis: Medic 2009, Sec. 6.3 (the pseudocode, Fig. 47).
// Paper:  M. McGuire, M. McGuire, "Steep Parallax Mapping", I3D 2005 poster.
//
// A linear search like relief mapping's, without the binary refinement, that reads every
// texel at an explicit level of detail - texture2DLod - as the thesis's pseudocode does:
//
//     float step = 1.0 / n;   vec2 dt = E.xy * bumpScale / (n * E.z);
//     float height = 1.0;     vec2 t = texCoord.xy;   vec4 nb = texture2DLod(NB, t, LOD);
//     while (nb.a < height) { height -= step; t += dt; nb = texture2DLod(NB, t, LOD); }
//     // shade using N = nb.rgb
//
// (Here n = linear_steps, bumpScale = depth_scale, and nb.a is height, 1 - the stored
// depth.) Sign convention: the pseudocode's E is the direction of the line of sight from
// the eye into the surface, in a tangent frame whose z also grows into the surface (the
// poster's), so E.xy / E.z is the texture offset per unit of depth going down. Here V
// points from the surface to the eye with z out of the surface, as in every other shader
// of the catalog; the same offset is then -V.xy / V.z (dt below). Both move t away from
// the eye as the ray descends, so the search is the same.
//
// The normal map is mipmapped (technique.toml) and `lod` picks the level: 0 is the full
// height field, each level up averages 2 x 2 texels of the one below, so the search meets
// a smoother relief and its fetches cover 2^lod texels. The explicit LOD is the point: inside a loop whose trip count differs between
// neighbouring pixels, the screen-space derivatives texture2D needs are undefined.
// texture2DLod in a fragment shader needs GL_ARB_shader_texture_lod (GLSL 1.10/1.20 have
// it only in vertex shaders); the harness says plainly when a driver lacks it.
// =====================================================================================

#extension GL_ARB_shader_texture_lod : require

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
// depth_scale: the relief's depth in texture units - the deepest point (depth 1) lies
// depth_scale below the polygon, measured in the units in which the texture tile is 1
// wide. The normal map is baked with the same value (eq. 4.1.1), so a material shows the
// same depth, and the same shading, under every technique.
uniform float depth_scale;
uniform int linear_steps;  // n: steps from the top (height 1) to the bottom (height 0)
uniform float lod;         // LOD: the mipmap level every fetch of the search reads

varying vec2 tex_coord;
varying vec3 light_ts;
varying vec3 view_ts;

const int MAX_LINEAR = 256;       // the loop's constant bound (linear_steps' maximum)
const float MIN_COS = 0.05;       // addition: a floor on V.z keeps the ray finite at the silhouette

// ---- Shading: Phong, eq. 4.2.1.5, the same in every technique -------------------------
// I = k_a*i_a + k_d*dot(L, N')*i_d + k_s*dot(R, V)^alpha*i_s with N' from the normal map at
// the texture coordinate the technique found, so pictures differ only in *where* they
// shade. `lit` scales the direct light: 1 in the open, 0 in a hard shadow (Sec. 6.1.3),
// in between for a soft one.
// Here N' is the pseudocode's nb.rgb ("Shade using N = nb.rgb", Sec. 6.3): the search's
// last read, at the level of detail `lod`, not a fresh read at the screen's own level.
vec3 shade(vec2 uv, vec4 nb, float lit)
{
    // The perturbed normal N': unpack eq. 4.1.2 (x = 2R - 1, ...) and renormalise.
    vec3 n = normalize(nb.rgb * 2.0 - 1.0);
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
    vec3 v = normalize(view_ts);  // toward the eye; the ray E goes the other way
    float n = float(linear_steps);
    float step_size = 1.0 / n;
    vec2 dt = -v.xy / max(v.z, MIN_COS) * depth_scale / n;  // texture offset per step

    // ---- The search: descend until the ray is below the surface -------------------------
    float height = 1.0;                               // the ray's height, 1 = the polygon
    vec2 t = tex_coord;
    vec4 nb = texture2DLod(normal_map, t, lod);       // RGB normal, A depth
    RELIEFLAB_PROBE(RELIEFLAB_LINEAR, t, 0.0, nb.a);
    float fetches = 1.0;
    for (int i = 0; i < MAX_LINEAR; i++) {
        if (i >= linear_steps || 1.0 - nb.a >= height) break;  // surface height >= ray height
        height -= step_size;
        t += dt;
        nb = texture2DLod(normal_map, t, lod);
        RELIEFLAB_PROBE(RELIEFLAB_LINEAR, t, 1.0 - height, nb.a);
        fetches += 1.0;
    }

#if defined(RELIEFLAB_OUTPUT_HIT)
    gl_FragColor = vec4(t, 1.0 - height, fetches);
#elif defined(RELIEFLAB_OUTPUT_STEPS)
    gl_FragColor = vec4(fetches, 0.0, 0.0, 1.0);
#elif defined(RELIEFLAB_OUTPUT_NORMAL)
    gl_FragColor = vec4(normalize(nb.rgb * 2.0 - 1.0) * 0.5 + 0.5, 1.0);
#elif defined(RELIEFLAB_OUTPUT_SHADOW)
    gl_FragColor = vec4(vec3(1.0), 1.0);
#else
    gl_FragColor = vec4(shade(t, nb, 1.0), 1.0);
#endif
}
