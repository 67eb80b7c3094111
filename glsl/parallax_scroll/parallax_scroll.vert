#version 110
// =====================================================================================
// Parallax scrolling - vertex shader
//
// Thesis: A. Medic, "Reljefne tehnike teksturiranja", FER Zagreb 2009, Sec. 3.1
//         (parallax from motion: independent layers moving at speeds set by their depth,
//         Fig. 12-13).
// Paper:  the technique of 2D games since the early 1980s (Moon Patrol, 1982); the
//         geometry is that of any pinhole camera.
//
// The polygon is a window onto a scene of flat layers behind it. The vertex shader only
// passes the texture coordinate, and the eye's position in the polygon's plane (object
// space: the 2x2 plane facing +Z), so that moving the camera moves the layers too.
// =====================================================================================

attribute vec4 rm_Vertex;
attribute vec2 rm_TexCoord0;

uniform mat4 world_view_projection;  // WorldViewProjection: object -> clip space
uniform mat4 world_inverse;          // WorldInverse: world -> object space
uniform vec4 view_position;          // ViewPosition: the eye, world space

varying vec2 tex_coord;
varying vec2 eye_offset;  // the eye's position across the polygon, object units

void main()
{
    gl_Position = world_view_projection * rm_Vertex;
    tex_coord = rm_TexCoord0;
    eye_offset = (world_inverse * view_position).xy;
}
