#version 110
// =====================================================================================
// The view ray of a pixel as the tracers compute it (relieflab inspect): drawn with the
// technique's own vertex shader, so the ray is the one its fragment shader starts from.
//
// Thesis: Medic 2009, Sec. 6.1.2, steps 1-2 (the ray enters the relief at A = the
//         fragment's texture coordinate, depth 0, and moves -V.xy / V.z * depth_scale in
//         the texture per unit of depth). Paper: Policarpo, Oliveira, Comba, I3D 2005.
//
// Without RELIEFLAB_RAY_LIGHT: (A.u, A.v, r.x, r.y), r the texture offset per unit of
// depth. With it: (L.x, L.y, L.z, V.z), L the unit vector toward the light and V.z the
// cosine of the view angle, tangent space.
// =====================================================================================

uniform float depth_scale;  // the technique's: the relief's depth in texture units

varying vec2 tex_coord;
varying vec3 light_ts;
varying vec3 view_ts;

const float MIN_COS = 0.05;  // as in every tracer: a floor on V.z keeps the ray finite

void main()
{
    vec3 v = normalize(view_ts);
#if defined(RELIEFLAB_RAY_LIGHT)
    gl_FragColor = vec4(normalize(light_ts), v.z);
#else
    gl_FragColor = vec4(tex_coord, -v.xy / max(v.z, MIN_COS) * depth_scale);
#endif
}
