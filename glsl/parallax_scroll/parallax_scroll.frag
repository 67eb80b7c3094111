#version 110
// =====================================================================================
// Parallax scrolling - fragment shader
//
// Thesis: Medic 2009, Sec. 3.1 (Fig. 12: a scene of independent layers, each moving at its
//         own speed; Fig. 13: the speed of a layer, from a ray through the centre of the
//         pivot layer, relative to which all of them move).
// Paper:  none: parallax scrolling is the craft of 2D games since the early 1980s (Moon
//         Patrol, 1982); the geometry is a pinhole camera's.
//
// The viewer moves sideways by x (the clock times `speed`, plus the camera's own offset).
// Seen through a pinhole, a layer at distance z shifts across the picture by x / z; the
// picture follows the *pivot* layer (distance z_p), which therefore stands still, so a
// layer at z moves, relative to the frame, by
//
//     s(z) = x * (1 - z_p / z):
//
// layers nearer than the pivot (z < z_p) run against the motion, the farther ones with it,
// the far sky (z -> infinity) with the whole motion. A layer drawn shifted by s shows at
// the picture's u the layer's own u - s. The layers are drawn back to front;
// each one's opaque part hides what is behind it (Fig. 12). They are procedural, so the
// technique needs no media.
// =====================================================================================

// ---- Output mode (the harness defines one; ARCHITECTURE.md, "Output modes") -------------
// none defined: colour; RELIEFLAB_OUTPUT_HIT: (u, v, depth = the layer's distance /
// the farthest's, 1); RELIEFLAB_OUTPUT_STEPS: (1, 0, 0, 1);
// RELIEFLAB_OUTPUT_NORMAL: (0, 0, 1) packed; RELIEFLAB_OUTPUT_SHADOW: 1.
// Standalone no mode is defined and the file compiles as colour.

uniform float time;          // Time0_X: seconds
uniform float speed;         // the viewer's speed, picture widths per second at the pivot
uniform float eye_gain;      // how much the camera's own sideways offset moves the viewer
uniform float pivot_depth;   // z_p: the distance of the layer that stands still
uniform float mountains_depth;
uniform float hills_depth;
uniform float trees_depth;

varying vec2 tex_coord;
varying vec2 eye_offset;

const float PI = 3.14159265;

// A smooth ridge line, periodic in x with period 1.
float ridge(float x, float a, float b, float c)
{
    return a * sin(2.0 * PI * x + b) + 0.5 * a * sin(6.0 * PI * x + c) + 0.25 * a * sin(14.0 * PI * x + b * 2.0);
}

// The layer at distance z: its horizontal shift relative to the frame (Fig. 13).
float shift(float x, float z)
{
    return x * (1.0 - pivot_depth / z);
}

void main()
{
    float x = time * speed + eye_gain * eye_offset.x;
    vec2 uv = tex_coord;

    // Back to front: sky, mountains, hills, trees. `layer_z` ends as the front layer's.
    vec3 colour = mix(vec3(0.95, 0.78, 0.55), vec3(0.35, 0.55, 0.85), uv.y);  // sky
    float layer_z = 1e4;
    // The sun, infinitely far, moves with the whole motion; its layer repeats every two
    // picture widths, so it wraps where it cannot be seen (a period of one would make it
    // jump from the right edge to the left).
    float sun = length(vec2(mod(uv.x - x - 0.3 + 1.0, 2.0) - 1.0, uv.y - 0.78));
    colour = mix(colour, vec3(1.0, 0.95, 0.8), 1.0 - smoothstep(0.05, 0.06, sun));

    float u1 = uv.x - shift(x, mountains_depth);
    if (uv.y < 0.55 + ridge(u1, 0.08, 1.3, 0.4)) {
        colour = mix(vec3(0.45, 0.48, 0.62), vec3(0.62, 0.64, 0.75), uv.y);
        layer_z = mountains_depth;
    }
    float u2 = uv.x - shift(x, hills_depth);
    if (uv.y < 0.38 + ridge(u2 * 1.5, 0.05, 4.1, 2.2)) {
        colour = mix(vec3(0.25, 0.45, 0.22), vec3(0.40, 0.60, 0.30), uv.y * 2.0);
        layer_z = hills_depth;
    }
    float u3 = uv.x - shift(x, trees_depth);
    float tree_x = fract(u3 * 5.0);           // five trees per picture width
    float trunk = step(abs(tree_x - 0.5), 0.03) * step(uv.y, 0.25);
    float crown = 1.0 - step(0.13, length(vec2((tree_x - 0.5) * 0.45, uv.y - 0.3)));
    float ground = step(uv.y, 0.12 + 0.01 * sin(2.0 * PI * u3 * 3.0));
    if (trunk + crown + ground > 0.0) {
        colour = ground > 0.0 ? vec3(0.30, 0.22, 0.12) : (trunk > 0.0 ? vec3(0.35, 0.22, 0.10) : vec3(0.12, 0.35, 0.12));
        layer_z = trees_depth;
    }

#if defined(RELIEFLAB_OUTPUT_HIT)
    gl_FragColor = vec4(uv, min(layer_z / mountains_depth, 1.0), 1.0);
#elif defined(RELIEFLAB_OUTPUT_STEPS)
    gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0);
#elif defined(RELIEFLAB_OUTPUT_NORMAL)
    gl_FragColor = vec4(0.5, 0.5, 1.0, 1.0);
#elif defined(RELIEFLAB_OUTPUT_SHADOW)
    gl_FragColor = vec4(vec3(1.0), 1.0);
#else
    gl_FragColor = vec4(colour, 1.0);
#endif
}
