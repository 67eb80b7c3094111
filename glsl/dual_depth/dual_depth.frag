#version 110
// =====================================================================================
// Dual-depth relief mapping - fragment shader
//
// Thesis: Medic 2009, Sec. 6.1.4.1 (relief mapping of non-height-field details: two depth
//         layers, Fig. 44-45), built on Sec. 6.1.2 (linear + binary search).
// Paper:  F. Policarpo, M. M. Oliveira, "Relief Mapping of Non-Height-Field Surface
//         Details", I3D 2006.
//
// A height field is solid from its surface down: below depth(u, v) everything is inside.
// An object with holes, overhangs or an outline is not. Its relief texture keeps two
// depths per texel (the `dual_depth` baker renders the model orthographically from the
// front and from the back): a point at depth d is inside the object iff
//
//     front(u, v) <= d <= back(u, v).
//
// So the ray can pass *behind* the front layer - under an overhang, through a hole, past
// the outline - where single-layer relief would stop at the first surface above it.
//   1. the ray from depth 0 to depth 1, as in relief mapping (Sec. 6.1.2);
//   2. a linear search for the first sample inside [front, back];
//   3. a binary search between it and the sample before;
//   4. a ray inside at no sample misses the object: the fragment is discarded, and the
//      background shows through the holes and around the outline (Fig. 44);
//   5. the normal of the layer the ray hit (the front one, or the back one seen from
//      below, at the object's sides), from the layer's depth differences, and Phong.
// =====================================================================================

// ---- Output mode (the harness defines one; ARCHITECTURE.md, "Output modes") -------------
// none defined: colour; RELIEFLAB_OUTPUT_HIT: (u, v, depth of the hit, layer
// fetches); RELIEFLAB_OUTPUT_STEPS: (fetches, 0, 0, 1); RELIEFLAB_OUTPUT_NORMAL:
// the shading normal at the hit, packed N/2 + 1/2; RELIEFLAB_OUTPUT_SHADOW:
// the light reaching the hit (1: this technique casts no shadows). Standalone
// (glslangValidator, other hosts) no mode is defined and the file compiles as colour.

// The dual_depth baker's texels: R, G = front depth, B, A = back depth, each split into a
// high and a low byte for 16 bits (8 would quantise the depth into visible terraces). The
// decoding is linear in the texels, so bilinear filtering filters the 16-bit depth.
// ---- The probe (relieflab inspect; src/render/output.rs, "The probe") ---------------------
// RELIEFLAB_PROBE(kind, uv, ray depth, depth read) reports each height-map fetch in the
// harness's probe mode; everywhere else it is empty and its arguments vanish.
#ifndef RELIEFLAB_PROBE
#define RELIEFLAB_PROBE(kind, uv, ray_depth, map_depth)
#endif

uniform sampler2D layers;

uniform vec4 albedo;      // the object's colour (k_a and k_d)
uniform vec4 ambient;     // i_a: ambient light colour
uniform vec4 diffuse;     // i_d: diffuse light colour
uniform vec4 specular;    // k_s*i_s: colour of the highlight
uniform float shininess;  // alpha: Phong exponent

// depth_scale: the object's depth in texture units (depth 1 lies depth_scale below the
// polygon); the baker prints the value that keeps the model's proportions.
uniform float depth_scale;
uniform int linear_steps;       // samples of the linear search
uniform int binary_steps;       // halvings of the binary search
uniform float normal_step;      // texture-space step of the depth differences (normals)
uniform bool depth_correction;  // write the hit's depth to gl_FragDepth

uniform mat4 world_view_projection;

varying vec2 tex_coord;
varying vec3 light_ts;
varying vec3 view_ts;
varying vec3 position_os;
varying vec3 view_os;

const int MAX_LINEAR = 256;
const int MAX_BINARY = 16;
const float MIN_COS = 0.05;  // as in relief mapping: keeps the ray finite at the silhouette

float fetches = 0.0;  // layer reads, for the hit and steps outputs

// (front, back) of a texel: (256 hi + lo) / 65535 of each pair of bytes.
vec2 decode(vec4 t)
{
    const vec2 bytes = vec2(65280.0 / 65535.0, 255.0 / 65535.0);
    return vec2(dot(t.rg, bytes), dot(t.ba, bytes));
}

// (front, back) at uv, counted.
vec2 layers_at(vec2 uv)
{
    fetches += 1.0;
    return decode(texture2D(layers, uv));
}

// Whether depth d is inside the object where the layers are fb = (front, back).
bool within(vec2 fb, float d)
{
    return fb.x <= d && d <= fb.y;
}

// The outward normal, tangent space, of the front (front = true) or back layer at uv.
// The front surface lies at z = -depth_scale * front(u, v) and faces the viewer (+z):
// N ~ (depth_scale * dfront/du, depth_scale * dfront/dv, 1). The back surface faces away:
// N ~ -(depth_scale * dback/du, depth_scale * dback/dv, 1).
vec3 layer_normal(vec2 uv, bool front)
{
    vec2 du = vec2(normal_step, 0.0);
    vec2 dv = vec2(0.0, normal_step);
    vec2 a = decode(texture2D(layers, uv + du)) - decode(texture2D(layers, uv - du));
    vec2 b = decode(texture2D(layers, uv + dv)) - decode(texture2D(layers, uv - dv));
    float ddu = (front ? a.x : a.y) / (2.0 * normal_step);
    float ddv = (front ? b.x : b.y) / (2.0 * normal_step);
    vec3 n = vec3(depth_scale * ddu, depth_scale * ddv, 1.0);
    return normalize(front ? n : -n);
}

// Phong, eq. 4.2.1.5, with the layer's normal.
vec3 shade(vec3 n)
{
    vec3 l = normalize(light_ts);
    vec3 v = normalize(view_ts);
    vec3 r = reflect(-l, n);
    float n_dot_l = max(dot(n, l), 0.0);
    float r_dot_v = max(dot(r, v), 0.0);
    return ambient.rgb * albedo.rgb
         + diffuse.rgb * albedo.rgb * n_dot_l
         + specular.rgb * pow(r_dot_v, shininess) * step(0.0, n_dot_l - 1e-4);
}

void main()
{
    // Derivatives first, in uniform control flow (as in relief mapping).
    vec3 dp_dx = dFdx(position_os);
    vec3 dp_dy = dFdy(position_os);
    vec2 dt_dx = dFdx(tex_coord);
    vec2 dt_dy = dFdy(tex_coord);
    float texture_area = abs(dt_dx.x * dt_dy.y - dt_dx.y * dt_dy.x);
    float object_per_texture = sqrt(length(cross(dp_dx, dp_dy)) / max(texture_area, 1e-20));

    // ---- Step 1: the ray from depth 0 to depth 1 ----------------------------------------
    vec3 v = normalize(view_ts);
    float cos_view = max(v.z, MIN_COS);
    vec2 a_to_b = -v.xy / cos_view * depth_scale;

    // ---- Step 2: linear search for the first sample inside [front, back] -----------------
    float n = float(linear_steps);
    float depth = -1.0;
    for (int i = 1; i <= MAX_LINEAR; i++) {
        if (i > linear_steps) break;
        float d = float(i) / n;
        vec2 p = tex_coord + a_to_b * d;
        vec2 fb = layers_at(p);
        RELIEFLAB_PROBE(RELIEFLAB_LINEAR, p, d, fb.x);  // the front layer's depth
        if (within(fb, d)) {
            depth = d;
            break;
        }
    }
    // ---- Step 4: no sample inside: the ray misses the object ------------------------------
    if (depth < 0.0) {
        discard;
    }

    // ---- Step 3: binary search between the last sample outside and the first inside -----
    float outside_d = depth - 1.0 / n;
    float inside_d = depth;
    for (int i = 0; i < MAX_BINARY; i++) {
        if (i >= binary_steps) break;
        float middle = 0.5 * (outside_d + inside_d);
        vec2 p = tex_coord + a_to_b * middle;
        vec2 fb = layers_at(p);
        RELIEFLAB_PROBE(RELIEFLAB_BINARY, p, middle, fb.x);
        if (within(fb, middle)) {
            inside_d = middle;
        } else {
            outside_d = middle;
        }
    }
    float hit = inside_d;
    vec2 uv = tex_coord + a_to_b * hit;

    // ---- Step 5: which layer was hit, its normal --------------------------------------------
    vec2 fb = decode(texture2D(layers, uv));
    bool front = abs(hit - fb.x) <= abs(fb.y - hit);
    vec3 normal = layer_normal(uv, front);

    if (depth_correction) {
        float behind = hit * depth_scale * object_per_texture / cos_view;
        vec3 p = position_os - normalize(view_os) * behind;
        vec4 clip = world_view_projection * vec4(p, 1.0);
        gl_FragDepth = 0.5 * (gl_DepthRange.diff * clip.z / clip.w + gl_DepthRange.near + gl_DepthRange.far);
    } else {
        gl_FragDepth = gl_FragCoord.z;
    }

#if defined(RELIEFLAB_OUTPUT_HIT)
    gl_FragColor = vec4(uv, hit, fetches);
#elif defined(RELIEFLAB_OUTPUT_STEPS)
    gl_FragColor = vec4(fetches, 0.0, 0.0, 1.0);
#elif defined(RELIEFLAB_OUTPUT_NORMAL)
    gl_FragColor = vec4(normal * 0.5 + 0.5, 1.0);
#elif defined(RELIEFLAB_OUTPUT_SHADOW)
    gl_FragColor = vec4(vec3(1.0), 1.0);
#else
    gl_FragColor = vec4(shade(normal), 1.0);
#endif
}
