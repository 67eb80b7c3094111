#version 110
// =====================================================================================
// Ground-truth shading - fragment shader (relieflab bench)
//
// Thesis: Medic 2009, Sec. 8 (Table 1: the comparison this measures). Paper: Policarpo,
//         Oliveira, Comba 2005 (the shading at the hit), computed exactly.
//
// The "perfect relief mapping" picture every technique is judged by: each pixel is shaded
// with the same Phong model as every technique (eq. 4.2.1.5), at the hit the CPU found
// exactly (src/truth.rs), lit or in shadow as the exact light ray says. Drawn on the
// same plane with bump mapping's vertex shader, so the vectors and the texture filtering
// are the techniques' own.
// =====================================================================================

uniform sampler2D color_map;   // material colour
uniform sampler2D normal_map;  // RGB = packed tangent-space normal, A = depth (Sec. 5.1)
uniform sampler2D hit_map;     // per pixel (u, v, lit, 1) of the exact hit; -1 = none

uniform vec4 ambient;     // i_a: ambient light colour (times k_a = the texel colour)
uniform vec4 diffuse;     // i_d: diffuse light colour (times k_d = the texel colour)
uniform vec4 specular;    // k_s*i_s: colour of the highlight
uniform float shininess;  // alpha: Phong exponent; larger = smaller, sharper highlight
uniform vec2 viewport;    // ViewportDimensions: pixel -> hit_map coordinate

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
    return ambient.rgb * albedo
         + horizon * diffuse.rgb * albedo * n_dot_l
         + horizon * specular.rgb * pow(r_dot_v, shininess) * step(0.0, n_dot_l - 1e-4);
}

void main()
{
    vec4 hit = texture2D(hit_map, gl_FragCoord.xy / viewport);
    if (hit.a < 0.0) {
        discard;  // the CPU's ray missed the plane here
    }
    gl_FragColor = vec4(shade(hit.xy, hit.z), 1.0);
}
