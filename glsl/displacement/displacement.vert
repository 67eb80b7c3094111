#version 120
// =====================================================================================
// Displacement mapping - vertex shader
//
// Thesis: A. Medic, "Reljefne tehnike teksturiranja", FER Zagreb 2009, Sec. 2.2
//         (displacement mapping: the surface itself is moved, point by point, along its
//         normal by the height map, so it has real geometry and real silhouettes).
// Paper:  R. L. Cook, "Shade Trees", SIGGRAPH 1984 (displacement maps).
//
// The harness cuts every triangle of the model into n^2 (`subdivide = "grid_resolution"`
// in technique.toml), and this shader moves each vertex down along its normal by the
// depth the relief has there - the same depth the ray tracers intersect (depth 1 lies
// depth_scale texture units below the polygon, Sec. 6.1.2) - read with a vertex texture
// fetch (texture2D in a vertex shader reads the base level: GLSL 1.20 Sec. 8.7). Lighting is bump
// mapping's (Sec. 4.2-4.3) at the moved point, so pictures differ from the tracers only
// in the geometry: this technique is a geometric reference for them (relieflab bench).
// =====================================================================================

attribute vec4 rm_Vertex;     // object-space position
attribute vec3 rm_Normal;     // N, unit
attribute vec2 rm_TexCoord0;  // (u, v)
attribute vec3 rm_Tangent;    // T: direction of increasing u, unit
attribute vec3 rm_Binormal;   // B: direction of increasing v

uniform mat4 world_view_projection;  // WorldViewProjection: object -> clip space
uniform mat4 world_inverse;          // WorldInverse: world -> object space
uniform vec4 view_position;          // ViewPosition: the eye, world space
uniform vec4 light_position;         // LightPosition: the light, world space

uniform sampler2D normal_map;  // A = depth 1 - h (Sec. 5.1)
uniform float depth_scale;     // relief depth in texture units, as in the tracers
uniform float object_per_texture;  // object units per texture unit (the 2x2 plane: 2)

varying vec2 tex_coord;
varying vec3 light_ts;
varying vec3 view_ts;
varying float depth;  // the relief's depth here, for the hit output

void main()
{
    tex_coord = rm_TexCoord0;
    // Vertex texture fetch, at the base level: a vertex has no screen footprint.
    depth = texture2D(normal_map, rm_TexCoord0).a;
    vec3 p = rm_Vertex.xyz - rm_Normal * depth * depth_scale * object_per_texture;
    gl_Position = world_view_projection * vec4(p, 1.0);

    // Eq. 4.3.1 at the moved point: the tangent frame is the polygon's, the normal map
    // supplies the relief's normal.
    vec3 eye_os = (world_inverse * view_position).xyz;
    vec3 light_os = (world_inverse * light_position).xyz;
    vec3 to_light = light_os - p;
    vec3 to_eye = eye_os - p;
    light_ts = vec3(dot(rm_Tangent, to_light), dot(rm_Binormal, to_light), dot(rm_Normal, to_light));
    view_ts = vec3(dot(rm_Tangent, to_eye), dot(rm_Binormal, to_eye), dot(rm_Normal, to_eye));
}
