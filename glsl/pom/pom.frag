#version 110
// =====================================================================================
// Parallax occlusion mapping - fragment shader
//
// Thesis: Medic 2009, Sec. 6.2.1 (Fig. 46).
// Paper:  N. Tatarchuk, "Dynamic Parallax Occlusion Mapping with Approximate Soft Shadows",
//         I3D 2006; "Practical Dynamic Parallax Occlusion Mapping", SIGGRAPH 2005.
//
// The ray is traced like relief mapping's, from the top of the relief (depth 0) down,
// but with a linear search only (Fig. 46): at each step of size delta the ray and the
// height profile give two new points; once the ray has passed below the profile, the
// hit C is the intersection of the ray with the last *segment* of the profile - two
// lines crossing - rather than a binary search.
//
// Tatarchuk's additions: the number of steps grows as the view turns toward grazing,
// between min_linear_steps (looking straight on) and max_linear_steps (edge on); and a
// soft self-shadow from how far the profile rises above the light's ray, scaled by
// shadow_softening.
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
// depth_scale: the relief's depth in texture units - the deepest point (depth 1) lies
// depth_scale below the polygon, measured in the units in which the texture tile is 1
// wide. The normal map is baked with the same value (eq. 4.1.1), so a material shows the
// same depth, and the same shading, under every technique.
uniform float depth_scale;
uniform int min_linear_steps;   // steps when looking straight at the surface
uniform int max_linear_steps;   // steps when looking along it
uniform bool self_shadow;       // soft self-shadows (Tatarchuk 2006)
uniform float shadow_softening; // how quickly occlusion darkens: larger = harder shadows

varying vec2 tex_coord;
varying vec3 light_ts;
varying vec3 view_ts;

const int MAX_LINEAR = 256;   // the loops' constant bound (max_linear_steps' maximum)
const int SHADOW_SAMPLES = 8; // samples along the light's ray for the soft shadow
const float MIN_COS = 0.05;   // addition: a floor on V.z keeps the ray finite at the silhouette

float fetches = 0.0;  // height-map reads made, for the hit and steps outputs

float depth_at(vec2 uv)
{
    fetches += 1.0;
    return texture2D(normal_map, uv).a;
}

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
    vec3 v = normalize(view_ts);  // toward the eye, tangent space
    float cos_view = max(v.z, MIN_COS);
    vec2 a_to_b = -v.xy / cos_view * depth_scale;  // texture offset from depth 0 to depth 1

    // ---- The step count from the view angle (an addition: Tatarchuk 2006; Sec. 6.2.1 takes
    // a fixed count) ----------------------------------------------------------------------
    float n = floor(mix(float(max_linear_steps), float(min_linear_steps), v.z) + 0.5);
    n = max(n, 1.0);
    float step_size = 1.0 / n;

    // ---- Linear search: the first step whose ray point is below the profile -----------
    float ray_before = 0.0;                        // previous ray depth ...
    float surface_before = depth_at(tex_coord);    // ... and the profile's depth there
    RELIEFLAB_PROBE(RELIEFLAB_LINEAR, tex_coord, 0.0, surface_before);
    float ray_now = 0.0;
    float surface_now = surface_before;
    for (int i = 1; i <= MAX_LINEAR; i++) {
        if (float(i) > n || ray_now >= surface_now) break;
        ray_before = ray_now;
        surface_before = surface_now;
        ray_now = float(i) * step_size;
        vec2 p = tex_coord + a_to_b * ray_now;
        surface_now = depth_at(p);
        RELIEFLAB_PROBE(RELIEFLAB_LINEAR, p, ray_now, surface_now);
    }

    // ---- The hit: the ray crosses the segment between the two profile samples ------------
    // Ray: r(x) = ray_before + x * (ray_now - ray_before); profile: s(x) likewise, x in
    // [0, 1]. r - s goes from (ray_before - surface_before) < 0 to (ray_now - surface_now)
    // >= 0; it is zero at x = gap_before / (gap_before - gap_now).
    float gap_before = ray_before - surface_before;
    float gap_now = ray_now - surface_now;
    float x = gap_before < 0.0 ? gap_before / (gap_before - gap_now) : 0.0;
    float hit = mix(ray_before, ray_now, x);
    vec2 uv = tex_coord + a_to_b * hit;

    // ---- Soft self-shadow -----------------------------------------------------------------
    // Walk from the hit toward the light; wherever the profile is above the light's ray,
    // by how much - the nearer the sample, the more it counts - is the occlusion.
    float lit = 1.0;
    if (self_shadow) {
        vec3 l = normalize(light_ts);
        vec2 up_light = l.xy / max(l.z, MIN_COS) * depth_scale;  // per unit of rise
        float occlusion = 0.0;
        for (int k = 1; k <= SHADOW_SAMPLES; k++) {
            float rise = hit * float(k) / float(SHADOW_SAMPLES);
            float light_ray = hit - rise;  // the light ray's depth here
            vec2 p = uv + up_light * rise;
            float surface = depth_at(p);
            RELIEFLAB_PROBE(RELIEFLAB_SHADOW, p, light_ray, surface);
            float above = light_ray - surface;
            occlusion = max(occlusion, above * (1.0 - float(k) / float(SHADOW_SAMPLES + 1)));
        }
        lit = 1.0 - clamp(occlusion * shadow_softening, 0.0, 1.0);
    }

#if defined(RELIEFLAB_OUTPUT_HIT)
    gl_FragColor = vec4(uv, hit, fetches);
#elif defined(RELIEFLAB_OUTPUT_STEPS)
    gl_FragColor = vec4(fetches, 0.0, 0.0, 1.0);
#elif defined(RELIEFLAB_OUTPUT_NORMAL)
    gl_FragColor = vec4(normalize(texture2D(normal_map, uv).rgb * 2.0 - 1.0) * 0.5 + 0.5, 1.0);
#elif defined(RELIEFLAB_OUTPUT_SHADOW)
    gl_FragColor = vec4(vec3(lit), 1.0);
#else
    gl_FragColor = vec4(shade(uv, lit), 1.0);
#endif
}
