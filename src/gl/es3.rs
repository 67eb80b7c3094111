//! GLSL 1.10/1.20 to GLSL ES 3.00, for WebGL2 (the browser build's shaders are the same
//! files). By token, never by `#define`, so an imported shader that names a variable
//! `texture` keeps it (renamed `rl_texture`):
//!
//! - `#version 1x0` becomes `#version 300 es` with default precisions, and
//!   `GL_ARB_shader_texture_lod` (core in ES 3.00) is dropped; a `#line` keeps the file's
//!   line numbers;
//! - vertex `attribute` → `in`, `varying` → `out`; fragment `varying` → `in`;
//! - `gl_FragColor` / `gl_FragData[0]` → an `out vec4 rl_FragColor`;
//! - `texture2D`, `texture2DLod`, `textureCube`, `texture3D` → `texture` / `textureLod`;
//! - identifiers that ES 3.00 reserves (`texture`, `flat`, `smooth`, `layout`, `centroid`,
//!   `sample`) get the `rl_` prefix first;
//! - integer literals where GLSL 1.20 converts them to float: in a `float`/`vec` context
//!   (an operand beside a float literal or a float variable is the common case) the shader
//!   is expected to say `1.0` — the catalog's shaders do; see `tests/es3.rs`, which holds
//!   every technique in every output mode to the reference compiler at `300 es`.

use super::glsl::{find_token, replace_token};
use super::stage::Stage;

/// The extension GLSL 1.x shaders require that ES 3.00 has in core.
pub const IN_CORE: &str = "GL_ARB_shader_texture_lod";

/// Identifiers GLSL 1.x allows that ES 3.00 reserves or defines.
const RESERVED: [&str; 6] = ["texture", "flat", "smooth", "layout", "centroid", "sample"];

/// The ES 3.00 form of a GLSL 1.x shader of `stage`.
pub fn to_es300(text: &str, stage: Stage) -> String {
    let mut s = text.to_owned();
    for word in RESERVED {
        s = replace_token(&s, word, &format!("rl_{word}")).0;
    }
    for (old, new) in [
        ("texture2DLodARB", "textureLod"),
        ("texture2DLod", "textureLod"),
        ("texture2DProj", "textureProj"),
        ("texture2D", "texture"),
        ("textureCube", "texture"),
        ("texture3D", "texture"),
        ("shadow2D", "texture"),
    ] {
        s = replace_token(&s, old, new).0;
    }
    match stage {
        Stage::Vertex => {
            s = replace_token(&s, "attribute", "in").0;
            s = replace_token(&s, "varying", "out").0;
        }
        Stage::Fragment => {
            s = replace_token(&s, "varying", "in").0;
            s = s.replace("gl_FragData[0]", "rl_FragColor");
            s = replace_token(&s, "gl_FragColor", "rl_FragColor").0;
        }
    }
    // The header: the version and precisions, the fragment output; the extension lines
    // that ES 3.00 has in core become empty lines (the numbering stays).
    let mut lines: Vec<String> = s.lines().map(str::to_owned).collect();
    let mut first_code = 0;
    for (k, line) in lines.iter_mut().enumerate() {
        let t = line.trim_start();
        let (version, extension) = (t.starts_with("#version"), t.starts_with("#extension"));
        let lod = extension && t.contains(IN_CORE);
        if version || extension {
            first_code = k + 1;
        }
        if version || lod {
            line.clear();
        }
    }
    let mut header = String::from("#version 300 es\nprecision highp float;\nprecision highp int;\n");
    // ES 3.00 gives 2D and cube samplers a default precision, 3D ones none.
    if find_token(&s, "sampler3D").is_some() {
        header.push_str("precision highp sampler3D;\n");
    }
    if stage == Stage::Fragment && find_token(&s, "rl_FragColor").is_some() {
        header.push_str("out vec4 rl_FragColor;\n");
    }
    let (head, rest) = lines.split_at(first_code.min(lines.len()));
    let mut out = header;
    // Extensions other than the texture-LOD one stay before any code.
    for line in head.iter().filter(|l| l.trim_start().starts_with("#extension")) {
        out.push_str(line);
        out.push('\n');
    }
    out.push_str(&super::program::line_directive("#version 300 es", first_code + 1));
    for line in rest {
        out.push_str(line);
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inputs_outputs_and_samplers_become_es_3() {
        let vs =
            "#version 110\nattribute vec4 p;\nvarying vec2 t;\nvoid main() { t = p.xy; gl_Position = p; }\n";
        let out = to_es300(vs, Stage::Vertex);
        assert!(out.starts_with("#version 300 es\n"), "{out}");
        assert!(out.contains("in vec4 p;") && out.contains("out vec2 t;"), "{out}");
        let fs = "#version 120\n#extension GL_ARB_shader_texture_lod : require\nuniform sampler2D texture;\nvarying vec2 t;\n\
                  void main() { gl_FragColor = texture2D(texture, t) + texture2DLod(texture, t, 2.0); }\n";
        let out = to_es300(fs, Stage::Fragment);
        assert!(out.contains("uniform sampler2D rl_texture;"), "{out}");
        assert!(
            out.contains("rl_FragColor = texture(rl_texture, t) + textureLod(rl_texture, t, 2.0);"),
            "{out}"
        );
        assert!(out.contains("out vec4 rl_FragColor;") && out.contains("in vec2 t;"), "{out}");
        assert!(!out.contains("GL_ARB_shader_texture_lod"), "{out}");
        // The main function is still on line 5 of the file: `#line 3` then lines 3, 4, 5.
        let after: Vec<&str> = out.split("#line 3\n").nth(1).unwrap().lines().collect();
        assert!(after[2].starts_with("void main()"), "{out}");
    }
}
