//! `glsl/<id>/technique.toml`: one technique, no Rust needed to add one.
//!
//! ```toml
//! name = "Bump mapping"
//! section = "4.2–4.3"
//! paper = "J. F. Blinn, Simulation of Wrinkled Surfaces, SIGGRAPH 1978"
//! summary = "Per-fragment Phong with normals from a normal map, in tangent space."
//! material = "bricks"            # default material (optional)
//! model = "plane"                # default model (optional)
//! # vertex = "bump.vert"         # default: <id>.vert and <id>.frag
//!
//! [states]                       # optional; each takes OpenGL's default when left out:
//! cull = "back"                  # none | back | front | both;  front_face = ccw | cw
//! # depth_test, depth_write (bools), depth_func = less | lequal | equal | greater | …
//! # blend = none | alpha | additive, or blend_factors = ["src_alpha", "one"] (and
//! # blend_alpha_factors, blend_equation = add | subtract | reverse_subtract | min | max,
//! # blend_color); color_write = [true, true, true, false]; alpha_func = "greater" with
//! # alpha_ref = 0.5 (the fixed-function alpha test); polygon_mode = fill | line | point;
//! # line_width, polygon_offset = [factor, units]; stencil = { func = "equal",
//! # reference = 1, pass = "replace", … }; depth_range = [0, 1]; clear_color = [r, g, b, a]
//!
//! [variables.world_view_projection]
//! semantic = "WorldViewProjection"
//!
//! [variables.shininess]
//! type = "float"                 # float int bool vec2 vec3 vec4 color
//! default = 32.0
//! min = 1.0
//! max = 128.0
//! doc = "α of eq. 4.2.1.5"
//!
//! [textures.normal_map]
//! map = "normal"                 # color | height | depth (1 - h) | normal (baked), or file = "x.png"
//! depth_scale = 0.06             # bake parameter: a number or a variable's name
//! filter = "trilinear"           # nearest | linear | trilinear
//! wrap = "repeat"                # repeat | clamp | mirror
//!
//! [table1]                       # optional: the technique's row of the thesis's Table 1
//! lighting = true                # per-fragment lighting
//! speed = 4                      # 1-5
//! single_pass = true
//! quality = 2                    # 1-5
//! parallax = false               # correct parallax
//!
//! [check]                        # optional: its golden pictures (tests/golden.rs)
//! models = ["plane"]             # built-in models (default: plane and sphere)
//! flip = [0.004, 0.08]           # FLIP mean and 99th percentile bounds (default 0.01, 0.15)
//! fuzzy = [48, 64]               # and at most 64 pixels off, by at most 48 (default: none)
//! min_spread = 3.0               # luminance σ below which a picture is blank (default 10)
//! reason = "why the bounds are not the defaults"
//!
//! subdivide = "grid_resolution"  # optional: each triangle of the model cut into n² (a count
//!                                # or an int variable): geometry for displacement mapping
//!
//! [lights.0]                     # optional: gl_LightSource[0] for legacy shaders (ambient,
//! diffuse = [1, 0.9, 0.8, 1]     # diffuse, specular, position (world; w = 0 a direction),
//! position = [2, 3, 4, 1]        # spot_direction, spot_exponent, spot_cutoff, attenuation)
//! [front_material]               # optional: gl_FrontMaterial (ambient, diffuse, specular,
//! shininess = 32.0               # emission, shininess)
//!
//! [camera]                       # optional: the direction it is first seen from, degrees
//! yaw = 20.0                     # about the vertical axis
//! pitch = 10.0                   # over the surface, -90 to 90
//!
//! [textures.layers]              # a map baked from a model instead of the material:
//! map = "dual_depth"             # front and back depth of the model (§6.1.4.1)
//! model = "teapot"               # a built-in model or an OBJ beside the manifest
//!
//! [textures.warped_color]        # the material pre-warped on the CPU each frame for the
//! map = "prewarp"                # camera (relief texture mapping, §6.1.1): layer = color,
//! layer = "color"                # normal, or source (u, v, depth per texel, RGBA32F)
//! depth_scale = "depth_scale"
//!
//! [streams]                      # optional: attribute name -> mesh stream, for shaders
//! aPos = "position"              # written elsewhere (position normal texcoord0 tangent
//! aTexCoords = "texcoord0"       # binormal, color = white, constant = (0, 0, 0, 1));
//!                                # unlisted attributes read the stream of their name
//!
//! [targets.scene]                # optional: a texture passes draw into and later ones
//! width = 512                    # sample (`target = "scene"` in a [textures.*]); or
//! height = 512                   # viewport = true (the frame's size); format = "rgba8" |
//! clear_color = [0, 0, 0, 1]     # "rgba32f"; viewport_scale = [0.5, 0.5] (a share of it)
//!
//! # [[passes]] instead of the one pass above: each with name, vertex, fragment, states,
//! # textures, streams, and optionally target = "scene", target_clear = all | color |
//! # depth | none, model = "teapot" (its own model instead of the scene's), enabled.
//! ```

use std::path::Path;

use super::{Effect, EffectError};

mod parse;
pub mod schema;

pub use parse::parse;
pub use schema::Manifest;

pub const MANIFEST: &str = "technique.toml";

/// The stream names a `[streams]` table may use, and the mesh streams they are.
pub const STREAM_NAMES: [(&str, &str); 7] = [
    ("position", "rm_Vertex"),
    ("normal", "rm_Normal"),
    ("texcoord0", "rm_TexCoord0"),
    ("tangent", "rm_Tangent"),
    ("binormal", "rm_Binormal"),
    // Vertex colours: no model has them, so opaque white.
    ("color", crate::gl::buffer::COLOR_STREAM),
    // No data: the attribute reads (0, 0, 0, 1) (imported custom per-vertex values).
    ("constant", crate::gl::buffer::CONSTANT_STREAM),
];

/// Loads the technique in folder `dir` (its name is the technique's id).
pub fn load(dir: &Path) -> Result<Effect, EffectError> {
    let path = dir.join(MANIFEST);
    // `.` and `./` have no file name of their own: name the technique after the real folder.
    let id = folder_name(&std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_owned()));
    let text = crate::files::read_text(&path).map_err(|e| {
        let what = match e.kind {
            std::io::ErrorKind::NotFound => format!("missing: the folder has no {MANIFEST}"),
            _ => e.message,
        };
        EffectError::manifest(&path, what)
    })?;
    parse(&id, &path, &text)
}

pub(crate) fn folder_name(dir: &Path) -> String {
    dir.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}
