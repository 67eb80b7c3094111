#version 110
// =====================================================================================
// The temperature shader - vertex shader
//
// Thesis: A. Medic, "Reljefne tehnike teksturiranja", FER Zagreb 2009, Sec. 7.2 (a simple
//         GLSL program: the example the thesis introduces the language with).
// Paper:  R. J. Rost, "OpenGL Shading Language" (the Orange Book), Addison-Wesley 2004,
//         the temperature example.
//
// The thesis's code as printed, with one correction: it writes `glTransform()`, which no
// GLSL has; the built-in that transforms gl_Vertex exactly as the fixed-function pipeline
// would is `ftransform()`. Like every RenderMonkey workspace without semantics, it relies
// on the legacy built-ins, which relieflab feeds from the scene (src/gl/legacy.rs).
// In the thesis VertexTemp is a uniform, so the whole object has one temperature (in the
// Orange Book it is a per-vertex attribute).
// =====================================================================================

uniform float CoolestTemp;
uniform float TempRange;
uniform float VertexTemp;

varying float temp;

void main(){

    temp = (VertexTemp - CoolestTemp);
    temp /= TempRange;
    gl_Position = ftransform();  // the thesis: glTransform()

}
