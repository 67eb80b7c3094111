#version 110
// =====================================================================================
// Texture mapping - vertex shader
//
// Thesis: A. Medic, "Reljefne tehnike teksturiranja", FER Zagreb 2009, Sec. 2 and Sec. 8
//         (Table 1: "Preslikavanje teksture", the baseline every other technique is
//         compared against: no per-fragment lighting, speed 5, quality 1, no parallax).
// Paper:  E. Catmull, "A Subdivision Algorithm for Computer Display of Curved
//         Surfaces", PhD thesis, University of Utah, 1974 (texture mapping).
//
// The vertex shader only projects the vertex and hands the texture coordinate on; the
// rasteriser interpolates it (perspective-correctly) for every fragment.
// =====================================================================================

// RenderMonkey's default stream names.
attribute vec4 rm_Vertex;     // object-space position
attribute vec2 rm_TexCoord0;  // (u, v) of the colour texture

// Predefined (RenderMonkey semantic WorldViewProjection): object space -> clip space.
uniform mat4 world_view_projection;

varying vec2 tex_coord;

void main()
{
    gl_Position = world_view_projection * rm_Vertex;
    tex_coord = rm_TexCoord0;
}
