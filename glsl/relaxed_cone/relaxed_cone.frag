#version 110
// =====================================================================================
// Relaxed cone stepping - fragment shader
//
// Thesis: Medic 2009, Sec. 6.4.1 (cone maps: step the ray to the edge of the current
//         texel's cone, a maximum step count, then a binary search) and its reference [9];
//         Sec. 6.1.3 (self-shadowing).
// Paper:  F. Policarpo, M. M. Oliveira, "Relaxed Cone Stepping for Relief Mapping", GPU
//         Gems 3 ch. 18, 2007 (Listing 18-3: cone steps, then binary search; 15 + 6); the
//         cones corrected for bilinear filtering after R. Ban, G. Valasek et al., "Robust
//         Cone Step Mapping", EGSR 2024 (relieflab bake relaxed_cone).
//
// A relaxed cone may enter the relief, but a ray inside it crosses the surface at most
// once. So a step to the cone's edge either stays above the surface or has crossed it
// exactly once - and the binary search between the last two points finds that crossing.
// The cones are far wider than conservative ones: few steps reach the surface. Per fragment:
//   1. the view ray in tangent space, from A (depth 0) toward depth 1, as in relief mapping;
//   2. relaxed cone steps: read (depth D, cone ratio c) where the ray is; if the ray is
//      below D it has crossed the surface; else move down by c (D - d) / (|r| + c);
//   3. a binary search between the last point above the surface and the first below;
//   4. shading, self-shadowing (the light's ray is cone-stepped too), depth correction and
//      the output modes as in relief mapping.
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
uniform sampler2D cone_map;    // R = depth (as normal_map's A), G = sqrt(cone ratio)

uniform vec4 ambient;     // i_a: ambient light colour (times k_a = the texel colour)
uniform vec4 diffuse;     // i_d: diffuse light colour (times k_d = the texel colour)
uniform vec4 specular;    // k_s*i_s: colour of the highlight
uniform float shininess;  // alpha: Phong exponent; larger = smaller, sharper highlight

// depth_scale: the relief's depth in texture units (see relief.frag); the cone ratios are
// horizontal texture units per unit of depth, so they hold at every depth_scale.
uniform float depth_scale;
uniform int cone_steps;        // cone steps before the binary search (GPU Gems 3: 15)
uniform int binary_steps;      // halvings of the binary search after them (GPU Gems 3: 6)
uniform bool self_shadow;      // cone-step from the light to the hit (Sec. 6.1.3)
uniform bool depth_correction; // write the hit's depth to gl_FragDepth
uniform bool clip_tile;        // discard rays whose hit leaves the [0,1]^2 tile

uniform mat4 world_view_projection;  // to project the hit point (depth correction)

varying vec2 tex_coord;
varying vec3 light_ts;
varying vec3 view_ts;
varying vec3 position_os;
varying vec3 view_os;

// Loops in GLSL 1.10 need constant bounds on some drivers: these are the largest counts
// the variables may ask for (their manifest ranges stop here).
const int MAX_CONE = 256;
const int MAX_BINARY = 16;

// Addition, not in the thesis: the ray's slope 1/V.z grows without bound at the
// silhouette; this floor on V.z keeps the ray finite (an 87-degree angle).
const float MIN_COS = 0.05;

float fetches = 0.0;  // cone/height-map reads made, for the hit and steps outputs

// Depth D and cone ratio c at uv, counted as one fetch. The ratio is stored as its
// square root (Dummer 2006), rounded down by the baker so it never widens.
vec2 cone_at(vec2 uv)
{
    fetches += 1.0;
    vec2 t = texture2D(cone_map, uv).rg;
    return vec2(t.r, t.g * t.g);
}

// Relaxed cone steps along the ray start + dir * d (d = depth, dir in texture units per unit
// of depth) from d = 0 down to `stop` at most: returns (last depth above the surface, first
// depth below it). Reaching `stop` counts as below when `floor` is true (depth 1 is below
// every surface), else as no crossing; the second component is -1.0 when there was none
// (or cone_steps ran out first).
vec2 cone_march(vec2 start, vec2 dir, float stop, bool floor)
{
    float ray_ratio = length(dir);
    float d = 0.0;
    float above = 0.0;
    for (int i = 0; i < MAX_CONE; i++) {
        if (i >= cone_steps) break;
        if (d >= stop) {
            return vec2(above, floor ? stop : -1.0);
        }
        vec2 p = start + dir * d;
        vec2 cone = cone_at(p);
        RELIEFLAB_PROBE(floor ? RELIEFLAB_CONE : RELIEFLAB_SHADOW, p, d, cone.x);
        if (d >= cone.x) {
            return vec2(above, d);
        }
        above = d;
        // Where the ray meets the side of the cone standing on the surface below it.
        float advance = cone.y * (cone.x - d) / (ray_ratio + cone.y);
        d = min(d + advance, stop);
    }
    return vec2(above, -1.0);
}

// Halves [above, below] binary_steps times, keeping the half whose ends lie on opposite
// sides of the surface; returns the last depth known below it.
float refine(vec2 start, vec2 dir, float above, float below)
{
    for (int i = 0; i < MAX_BINARY; i++) {
        if (i >= binary_steps) break;
        float middle = 0.5 * (above + below);
        vec2 p = start + dir * middle;
        float surface = cone_at(p).x;
        RELIEFLAB_PROBE(RELIEFLAB_BINARY, p, middle, surface);
        if (middle >= surface) {
            below = middle;
        } else {
            above = middle;
        }
    }
    return below;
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
    // Screen-space derivatives are only defined in uniform control flow: take them first.
    // The object-space length of one texture unit is the square root of the object area
    // a pixel covers over the texture area it covers (used by depth correction).
    vec3 dp_dx = dFdx(position_os);
    vec3 dp_dy = dFdy(position_os);
    vec2 dt_dx = dFdx(tex_coord);
    vec2 dt_dy = dFdy(tex_coord);
    float texture_area = abs(dt_dx.x * dt_dy.y - dt_dx.y * dt_dy.x);
    float object_per_texture = sqrt(length(cross(dp_dx, dp_dy)) / max(texture_area, 1e-20));

    // ---- Step 1: the ray from A (depth 0) toward depth 1 ------------------------------
    vec3 v = normalize(view_ts);  // toward the eye, tangent space
    float cos_view = max(v.z, MIN_COS);
    // Going down by one unit of depth moves the ray -V.xy / V.z (away from the eye) in the
    // texture, times the relief's depth in texture units.
    vec2 a_to_b = -v.xy / cos_view * depth_scale;

    // ---- Step 2-3: cone steps, then the binary search ------------------------------------
    // Depth 1 is below every surface, so a search that reaches it has crossed.
    vec2 bracket = cone_march(tex_coord, a_to_b, 1.0, true);
    float hit = bracket.y < 0.0 ? bracket.x : refine(tex_coord, a_to_b, bracket.x, bracket.y);
    vec2 uv = tex_coord + a_to_b * hit;

    // Rays that leave the tile show the background: the relief has edges (silhouettes).
    // (An addition, `clip_tile`: the silhouettes of Oliveira & Policarpo, "An Efficient
    // Representation for Surface Details", 2005; the thesis shows them in Fig. 11 c.)
    if (clip_tile && (uv.x < 0.0 || uv.x > 1.0 || uv.y < 0.0 || uv.y > 1.0)) {
        discard;
    }

    // ---- Self-shadowing, Sec. 6.1.3 --------------------------------------------------------
    // Cone-step the light's ray from where it enters the relief (depth 0) down to just above
    // the hit: crossing the surface on the way means something blocks the light. (Addition:
    // stopping 1/32 of the depth short keeps a point from shadowing itself.)
    float lit = 1.0;
    if (self_shadow) {
        vec3 l = normalize(light_ts);
        vec2 down_light = -l.xy / max(l.z, MIN_COS) * depth_scale;  // per unit of depth
        vec2 entry = uv - down_light * hit;
        if (cone_march(entry, down_light, hit - 1.0 / 32.0, false).y >= 0.0) {
            lit = 0.0;
        }
    }

    // ---- Depth correction (an addition: Policarpo, Oliveira, Comba, I3D 2005, Sec. 4; not in
    // the thesis's text of Sec. 6.1.2) ---------------------------------------------------------
    // The hit lies hit * depth_scale texture units below the polygon, that is
    // hit * depth_scale * object_per_texture / cos(view) object units along the ray behind
    // it. Project that point and write its depth instead of the polygon's.
    if (depth_correction) {
        float behind = hit * depth_scale * object_per_texture / cos_view;
        vec3 p = position_os - normalize(view_os) * behind;
        vec4 clip = world_view_projection * vec4(p, 1.0);
        gl_FragDepth = 0.5 * (gl_DepthRange.diff * clip.z / clip.w + gl_DepthRange.near + gl_DepthRange.far);
    } else {
        gl_FragDepth = gl_FragCoord.z;
    }

    // ---- Step 5: shade at the hit -------------------------------------------------------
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
