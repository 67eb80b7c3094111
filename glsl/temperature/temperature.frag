#version 110
// =====================================================================================
// The temperature shader - fragment shader
//
// Thesis: Medic 2009, Sec. 7.2 (a simple GLSL program).
// Paper:  R. J. Rost, "OpenGL Shading Language" (the Orange Book), the temperature example.
//
// The temperature, scaled to [0, 1] by the vertex shader, picks a colour between the
// coolest and the hottest.
// =====================================================================================

uniform vec3 HottestColor;
uniform vec3 CoolestColor;

varying float temp;

void main(){

    vec3 color = mix(CoolestColor, HottestColor, temp);
    gl_FragColor = vec4(color, 1.0);

}
