#version 110
// =====================================================================================
// Relief mapping - fragment shader
//
// Thesis: Medic 2009, Sec. 6.1.2 (real-time relief mapping: linear search, then binary
//         search, Fig. 38-40), Sec. 6.1.3 (self-shadowing, Fig. 41-42), Sec. 8.1 (the
//         step counts: 6 + 2 give stair steps, Fig. 52; about 11 + 5 are enough).
// Paper:  F. Policarpo, M. M. Oliveira, J. Comba, "Real-Time Relief Mapping on Arbitrary
//         Polygonal Surfaces", I3D 2005.
//
// Per fragment (Sec. 6.1.2):
//   1. the view direction, in tangent space (the vertex shader did the transform);
//   2. the ray enters the relief at A = the fragment's texture coordinate, depth 0, and
//      would leave it at B, where it reaches depth 1;
//   3. a linear search from A toward B finds the first sample inside the relief (a
//      binary search alone could skip thin features, Fig. 39);
//   4. a binary search between that sample and the one before it refines the hit;
//   5. the fragment is shaded with the normal and colour at the hit's coordinate.
// Optional: a shadow ray toward the light (Sec. 6.1.3), the hit's depth written to the
// depth buffer (so relief and real geometry hide each other correctly), and discarding
// rays that leave the texture tile (silhouettes on the plane and the cube).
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
uniform int linear_steps;      // samples of the linear search (thesis: 11; 6 for Fig. 52)
uniform int binary_steps;      // halvings of the binary search (thesis: 5; 2 for Fig. 52)
uniform bool self_shadow;      // trace toward the light from the hit (Sec. 6.1.3)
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
const int MAX_LINEAR = 256;
const int MAX_BINARY = 16;

// Addition, not in the thesis: the ray's slope 1/V.z grows without bound at the
// silhouette; this floor on V.z keeps the ray finite (an 87-degree angle).
const float MIN_COS = 0.05;

float fetches = 0.0;  // height-map reads made, for the hit and steps outputs

// Depth of the relief at uv (the normal map's alpha), counted.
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
    // Screen-space derivatives are only defined in uniform control flow: take them first.
    // The object-space length of one texture unit is the square root of the object area
    // a pixel covers over the texture area it covers (used by depth correction).
    vec3 dp_dx = dFdx(position_os);
    vec3 dp_dy = dFdy(position_os);
    vec2 dt_dx = dFdx(tex_coord);
    vec2 dt_dy = dFdy(tex_coord);
    float texture_area = abs(dt_dx.x * dt_dy.y - dt_dx.y * dt_dy.x);
    float object_per_texture = sqrt(length(cross(dp_dx, dp_dy)) / max(texture_area, 1e-20));

    // ---- Step 1-2: the ray from A (depth 0) to B (depth 1) -------------------------------
    vec3 v = normalize(view_ts);  // toward the eye, tangent space
    float cos_view = max(v.z, MIN_COS);
    // Going down by one unit of depth moves the ray -V.xy / V.z (away from the eye) in the
    // texture, times the relief's depth in texture units.
    vec2 a_to_b = -v.xy / cos_view * depth_scale;

    // ---- Step 3: linear search -----------------------------------------------------------
    // Sample at depths 1/n, 2/n, ..., 1 and stop at the first one inside the relief (ray
    // depth >= the relief's depth there). The last sample, at depth 1, is always inside.
    float n = float(linear_steps);
    float depth = 1.0;
    for (int i = 1; i <= MAX_LINEAR; i++) {
        if (i > linear_steps) break;
        float d = float(i) / n;
        vec2 p = tex_coord + a_to_b * d;
        float h = depth_at(p);
        RELIEFLAB_PROBE(RELIEFLAB_LINEAR, p, d, h);
        if (d >= h) {
            depth = d;
            break;
        }
    }

    // ---- Step 4: binary search -----------------------------------------------------------
    // The hit lies between the last sample outside (depth - 1/n) and the first inside.
    // Each halving keeps the half whose ends are on opposite sides of the surface. Sec.
    // 6.1.2's "8 halvings split the depth into 256 parts" holds for the bracket the search
    // starts from, which is 1/n deep here (the linear step): k halvings leave 1/(n 2^k).
    float outside = depth - 1.0 / n;
    float inside = depth;
    for (int i = 0; i < MAX_BINARY; i++) {
        if (i >= binary_steps) break;
        float middle = 0.5 * (outside + inside);
        vec2 p = tex_coord + a_to_b * middle;
        float h = depth_at(p);
        RELIEFLAB_PROBE(RELIEFLAB_BINARY, p, middle, h);
        if (middle >= h) {
            inside = middle;
        } else {
            outside = middle;
        }
    }
    float hit = inside;  // the last point known to be inside the relief
    vec2 uv = tex_coord + a_to_b * hit;

    // Rays that leave the tile show the background: the relief has edges (silhouettes).
    // (An addition, `clip_tile`: the silhouettes of Oliveira & Policarpo, "An Efficient
    // Representation for Surface Details", 2005; the thesis shows them in Fig. 11 c.)
    if (clip_tile && (uv.x < 0.0 || uv.x > 1.0 || uv.y < 0.0 || uv.y > 1.0)) {
        discard;
    }

    // ---- Self-shadowing, Sec. 6.1.3 --------------------------------------------------------
    // Follow the light's ray to the hit point: it enters the relief (depth 0) at
    // `entry`; if it meets the surface on the way down, the hit point is in shadow.
    float lit = 1.0;
    if (self_shadow) {
        vec3 l = normalize(light_ts);
        vec2 down_light = -l.xy / max(l.z, MIN_COS) * depth_scale;  // per unit of depth
        vec2 entry = uv - down_light * hit;
        for (int i = 1; i < MAX_LINEAR; i++) {
            if (i >= linear_steps) break;
            float d = hit * float(i) / n;  // the light ray's depth at this sample
            vec2 p = entry + down_light * d;
            float h = depth_at(p);
            RELIEFLAB_PROBE(RELIEFLAB_SHADOW, p, d, h);
            // The surface is above the light ray here: blocked. (Addition: a margin of half
            // a linear step keeps a point from shadowing itself.)
            if (d > h + 0.5 / n) {
                lit = 0.0;
                break;
            }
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
