#version 110
// =====================================================================================
// Texture mapping - fragment shader
//
// Thesis: Medic 2009, Sec. 2 and Table 1 (Sec. 8). Paper: Catmull 1974.
//
// The colour is the texel at the interpolated coordinate, nothing more: no light, so the
// surface looks painted on. Compare it with bump mapping (Sec. 4.2), which keeps these very
// texture coordinates but lights every fragment with a normal from the normal map.
// =====================================================================================

uniform sampler2D color_map;  // the material's colour texture (color.png)

varying vec2 tex_coord;

void main()
{
    gl_FragColor = vec4(texture2D(color_map, tex_coord).rgb, 1.0);
}
