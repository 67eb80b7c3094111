//! The fixed-function state of legacy GLSL (1.10/1.20 compatibility) as ordinary uniforms
//! and attributes, and GLSL ES 1.00 on desktop GL: what RenderMonkey workspaces without
//! semantics rely on (`ftransform()`, `gl_ModelViewMatrix`, `gl_Vertex`, `gl_LightSource[0]`,
//! …). glow exposes no fixed-function calls (`glLoadMatrix`, `glNormalPointer`), and a core
//! context has none, so the harness rewrites the source instead: each built-in a shader uses
//! becomes an `rl_` name declared in a prelude after `#version` (followed by a `#line`, so
//! the driver's messages keep the file's line numbers), which the renderer feeds from the
//! scene — the camera's matrices, the light, the model's streams.
//!
//! Built-in *varyings* (`gl_TexCoord[]`, `gl_FrontColor`, `gl_Color` in a fragment shader)
//! stay: every compatibility context has them.

use super::glsl::{find_token, replace_token};
use super::stage::Stage;

/// A built-in the prelude declares: its GLSL name, its declaration (using `rl_` + the name
/// without `gl_`) and the stage(s) it is rewritten in.
struct Builtin {
    name: &'static str,
    declaration: &'static str,
    vertex_only: bool,
}

const fn uniform(name: &'static str, declaration: &'static str) -> Builtin {
    Builtin { name, declaration, vertex_only: false }
}

const fn attribute(name: &'static str, declaration: &'static str) -> Builtin {
    Builtin { name, declaration, vertex_only: true }
}

/// The struct types the light and material built-ins use.
const LIGHT_STRUCT: &str = "struct rl_LightSourceParameters { vec4 ambient; vec4 diffuse; vec4 specular; \
     vec4 position; vec4 halfVector; vec3 spotDirection; float spotExponent; float spotCutoff; \
     float spotCosCutoff; float constantAttenuation; float linearAttenuation; float quadraticAttenuation; };";
const MATERIAL_STRUCT: &str =
    "struct rl_MaterialParameters { vec4 emission; vec4 ambient; vec4 diffuse; vec4 specular; float shininess; };";
const LIGHT_MODEL_STRUCT: &str = "struct rl_LightModelParameters { vec4 ambient; };";

/// Longest names first, so that `gl_ModelViewMatrixInverse` is not taken for
/// `gl_ModelViewMatrix` followed by `Inverse` (the replacement is by whole token anyway).
const BUILTINS: &[Builtin] = &[
    uniform(
        "gl_ModelViewProjectionMatrixInverseTranspose",
        "uniform mat4 rl_ModelViewProjectionMatrixInverseTranspose;",
    ),
    uniform("gl_ModelViewProjectionMatrixInverse", "uniform mat4 rl_ModelViewProjectionMatrixInverse;"),
    uniform("gl_ModelViewProjectionMatrixTranspose", "uniform mat4 rl_ModelViewProjectionMatrixTranspose;"),
    uniform("gl_ModelViewProjectionMatrix", "uniform mat4 rl_ModelViewProjectionMatrix;"),
    uniform("gl_ModelViewMatrixInverseTranspose", "uniform mat4 rl_ModelViewMatrixInverseTranspose;"),
    uniform("gl_ModelViewMatrixInverse", "uniform mat4 rl_ModelViewMatrixInverse;"),
    uniform("gl_ModelViewMatrixTranspose", "uniform mat4 rl_ModelViewMatrixTranspose;"),
    uniform("gl_ModelViewMatrix", "uniform mat4 rl_ModelViewMatrix;"),
    uniform("gl_ProjectionMatrixInverse", "uniform mat4 rl_ProjectionMatrixInverse;"),
    uniform("gl_ProjectionMatrixTranspose", "uniform mat4 rl_ProjectionMatrixTranspose;"),
    uniform("gl_ProjectionMatrix", "uniform mat4 rl_ProjectionMatrix;"),
    uniform("gl_TextureMatrix", "uniform mat4 rl_TextureMatrix[8];"),
    uniform("gl_NormalMatrix", "uniform mat3 rl_NormalMatrix;"),
    uniform("gl_NormalScale", "uniform float rl_NormalScale;"),
    uniform("gl_LightSource", "uniform rl_LightSourceParameters rl_LightSource[8];"),
    uniform("gl_FrontMaterial", "uniform rl_MaterialParameters rl_FrontMaterial;"),
    uniform("gl_BackMaterial", "uniform rl_MaterialParameters rl_BackMaterial;"),
    uniform("gl_LightModel", "uniform rl_LightModelParameters rl_LightModel;"),
    attribute("gl_Vertex", "attribute vec4 rl_Vertex;"),
    attribute("gl_Normal", "attribute vec3 rl_Normal;"),
    attribute("gl_Color", "attribute vec4 rl_Color;"),
    attribute("gl_SecondaryColor", "attribute vec4 rl_SecondaryColor;"),
    attribute("gl_MultiTexCoord0", "attribute vec4 rl_MultiTexCoord0;"),
    attribute("gl_MultiTexCoord1", "attribute vec4 rl_MultiTexCoord1;"),
    attribute("gl_MultiTexCoord2", "attribute vec4 rl_MultiTexCoord2;"),
    attribute("gl_MultiTexCoord3", "attribute vec4 rl_MultiTexCoord3;"),
    attribute("gl_MultiTexCoord4", "attribute vec4 rl_MultiTexCoord4;"),
    attribute("gl_MultiTexCoord5", "attribute vec4 rl_MultiTexCoord5;"),
    attribute("gl_MultiTexCoord6", "attribute vec4 rl_MultiTexCoord6;"),
    attribute("gl_MultiTexCoord7", "attribute vec4 rl_MultiTexCoord7;"),
];

/// The mesh stream a legacy attribute reads (RenderMonkey models have one set of texture
/// coordinates: every `gl_MultiTexCoordN` reads it).
pub fn stream_of(attribute: &str) -> Option<&'static str> {
    match attribute {
        "rl_Vertex" => Some("rm_Vertex"),
        "rl_Normal" => Some("rm_Normal"),
        a if a.starts_with("rl_MultiTexCoord") => Some("rm_TexCoord0"),
        _ => None,
    }
}

/// The constant value of a legacy attribute no mesh stream provides (the vertex colour: white).
pub fn constant_attribute(attribute: &str) -> Option<[f32; 4]> {
    match attribute {
        "rl_Color" | "rl_SecondaryColor" => Some([1.0, 1.0, 1.0, 1.0]),
        _ => None,
    }
}

/// A matrix the fixed-function state holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegacyMatrix {
    ModelViewProjection,
    ModelView,
    Projection,
}

/// How a legacy matrix is given: as it is, inverted, transposed, or both.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatrixForm {
    Plain,
    Inverse,
    Transpose,
    InverseTranspose,
}

/// A legacy uniform the rewritten shaders read, decoded from the name the driver lists
/// (`rl_LightSource[0].diffuse`): the one place that knows those names, so the renderer
/// matches on what it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LegacyUniform {
    Matrix(LegacyMatrix, MatrixForm),
    NormalMatrix,
    NormalScale,
    /// All eight texture matrices.
    TextureMatrix,
    LightModelAmbient,
    /// A field of `gl_LightSource[index]` (`diffuse`, `position`, `spotCutoff`, …).
    Light {
        index: usize,
        field: String,
    },
    /// A field of `gl_FrontMaterial` or `gl_BackMaterial` (`emission`, `shininess`, …).
    Material {
        field: String,
    },
}

impl LegacyUniform {
    /// What the active uniform `name` is, or None when it is no legacy uniform.
    pub fn parse(name: &str) -> Option<LegacyUniform> {
        let form = |suffix: &str| match suffix {
            "" => Some(MatrixForm::Plain),
            "Inverse" => Some(MatrixForm::Inverse),
            "Transpose" => Some(MatrixForm::Transpose),
            "InverseTranspose" => Some(MatrixForm::InverseTranspose),
            _ => None,
        };
        let matrices = [
            ("rl_ModelViewProjectionMatrix", LegacyMatrix::ModelViewProjection),
            ("rl_ModelViewMatrix", LegacyMatrix::ModelView),
            ("rl_ProjectionMatrix", LegacyMatrix::Projection),
        ];
        for (prefix, matrix) in matrices {
            if let Some(rest) = name.strip_prefix(prefix) {
                return form(rest).map(|f| LegacyUniform::Matrix(matrix, f));
            }
        }
        Some(match name {
            "rl_NormalMatrix" => LegacyUniform::NormalMatrix,
            "rl_NormalScale" => LegacyUniform::NormalScale,
            "rl_TextureMatrix" => LegacyUniform::TextureMatrix,
            "rl_LightModel.ambient" => LegacyUniform::LightModelAmbient,
            _ => {
                if let Some(rest) = name.strip_prefix("rl_LightSource[") {
                    let (k, field) = rest.split_once("].")?;
                    return Some(LegacyUniform::Light { index: k.parse().ok()?, field: field.to_owned() });
                }
                let field = name
                    .strip_prefix("rl_FrontMaterial.")
                    .or_else(|| name.strip_prefix("rl_BackMaterial."))?;
                LegacyUniform::Material { field: field.to_owned() }
            }
        })
    }
}

/// Whether a uniform or attribute name is legacy state the harness feeds.
pub fn is_legacy(name: &str) -> bool {
    name.starts_with("rl_")
}

/// `ftransform()` with any spacing inside the parentheses.
fn replace_ftransform(text: &str) -> (String, bool) {
    let mut out = String::with_capacity(text.len());
    let mut found = false;
    let mut rest = text;
    while let Some(i) = rest.find("ftransform") {
        let before = rest[..i].chars().next_back();
        let tail = &rest[i + "ftransform".len()..];
        let trimmed = tail.trim_start();
        let call = trimmed.strip_prefix('(').map(|t| t.trim_start()).and_then(|t| t.strip_prefix(')'));
        match call {
            Some(after) if !before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') => {
                out.push_str(&rest[..i]);
                out.push_str("(rl_ModelViewProjectionMatrix * rl_Vertex)");
                found = true;
                rest = after;
            }
            _ => {
                out.push_str(&rest[..i + "ftransform".len()]);
                rest = tail;
            }
        }
    }
    out.push_str(rest);
    (out, found)
}

/// The source with its legacy built-ins rewritten (and GLSL ES 1.00 made desktop GLSL
/// 1.20), or None when it uses none and is not ES.
pub fn translate(text: &str, stage: Stage) -> Option<String> {
    let (first, body, body_line) = match text.split_once('\n') {
        Some((first, rest)) if first.trim_start().starts_with("#version") => (first.trim(), rest, 2),
        _ => ("", text, 1),
    };
    let es = first.split_whitespace().nth(1) == Some("100") || first.ends_with(" es");
    let mut body = body.to_owned();
    let mut used: Vec<&Builtin> = Vec::new();
    if stage == Stage::Vertex {
        let (t, found) = replace_ftransform(&body);
        body = t;
        if found {
            for name in ["gl_ModelViewProjectionMatrix", "gl_Vertex"] {
                used.push(BUILTINS.iter().find(|b| b.name == name).expect("listed"));
            }
        }
    }
    for b in BUILTINS {
        if b.vertex_only && stage != Stage::Vertex {
            continue;
        }
        let (t, found) = replace_token(&body, b.name, &format!("rl_{}", &b.name[3..]));
        body = t;
        if found && !used.iter().any(|u| u.name == b.name) {
            used.push(b);
        }
    }
    if used.is_empty() && !es {
        return None;
    }
    let mut prelude = String::new();
    let version = if es {
        // GLSL ES 1.00 on desktop GL: 1.20 has what ES 1.00 has, less the precision
        // qualifiers, which are defined away (and `precision` statements dropped below).
        prelude.push_str("#define lowp\n#define mediump\n#define highp\n");
        "#version 120".to_owned()
    } else {
        first.to_owned()
    };
    if used.iter().any(|b| b.name == "gl_LightSource") {
        prelude.push_str(LIGHT_STRUCT);
        prelude.push('\n');
    }
    if used.iter().any(|b| b.name.ends_with("Material")) {
        prelude.push_str(MATERIAL_STRUCT);
        prelude.push('\n');
    }
    if used.iter().any(|b| b.name == "gl_LightModel") {
        prelude.push_str(LIGHT_MODEL_STRUCT);
        prelude.push('\n');
    }
    for b in &used {
        prelude.push_str(b.declaration);
        prelude.push('\n');
    }
    if es {
        body = desktop_from_es(&body);
    }
    let mut out = String::new();
    if !version.is_empty() {
        out.push_str(&version);
        out.push('\n');
    }
    out.push_str(&prelude);
    // GLSL ≤ 1.50 numbers the line after `#line N` as N + 1.
    out.push_str(&format!("#line {}\n", body_line - 1));
    out.push_str(&body);
    Some(out)
}

/// A GLSL ES 1.00 extension, the desktop directive that replaces it (None: the feature is
/// built into desktop GLSL) and the functions renamed (ES name, desktop name).
type EsExtension = (&'static str, Option<&'static str>, &'static [(&'static str, &'static str)]);

/// GLSL ES 1.00 extensions and what desktop GLSL 1.20 has instead.
const ES_EXTENSIONS: &[EsExtension] = &[
    // dFdx, dFdy, fwidth: built into desktop GLSL from 1.10.
    ("GL_OES_standard_derivatives", None, &[]),
    // sampler3D, texture3D: desktop GLSL 1.10.
    ("GL_OES_texture_3D", None, &[]),
    (
        "GL_EXT_shader_texture_lod",
        Some("GL_ARB_shader_texture_lod"),
        &[
            ("texture2DLodEXT", "texture2DLod"),
            ("texture2DProjLodEXT", "texture2DProjLod"),
            ("textureCubeLodEXT", "textureCubeLod"),
            ("texture2DGradEXT", "texture2DGradARB"),
            ("texture2DProjGradEXT", "texture2DProjGradARB"),
            ("textureCubeGradEXT", "textureCubeGradARB"),
        ],
    ),
    // gl_FragDepthEXT: desktop's gl_FragDepth.
    ("GL_EXT_frag_depth", None, &[("gl_FragDepthEXT", "gl_FragDepth")]),
    // gl_FragData[n]: desktop GLSL 1.10.
    ("GL_EXT_draw_buffers", None, &[]),
];

/// An ES 1.00 body as desktop GLSL 1.20 reads it (the precision qualifiers are defined
/// away by the prelude): `precision` statements become blanks of their length (lines
/// kept), ES extension directives become the desktop ones (or a comment, where the feature
/// is built in) and their functions are renamed.
fn desktop_from_es(body: &str) -> String {
    let mut out = String::with_capacity(body.len());
    let mut rest = body;
    while let Some(i) = find_token(rest, "precision") {
        let end = rest[i..].find(';').map(|k| i + k + 1).unwrap_or(rest.len());
        out.push_str(&rest[..i]);
        out.extend(rest[i..end].chars().map(|c| if c == '\n' { '\n' } else { ' ' }));
        rest = &rest[end..];
    }
    out.push_str(rest);
    let mut lines: Vec<String> = out.lines().map(str::to_owned).collect();
    for line in &mut lines {
        let t = line.trim_start();
        let Some(directive) = t.strip_prefix('#').map(str::trim_start) else { continue };
        let Some(args) = directive.strip_prefix("extension") else { continue };
        let name = args.split(':').next().unwrap_or("").trim();
        if let Some((_, desktop, _)) = ES_EXTENSIONS.iter().find(|(es, ..)| *es == name) {
            *line = match desktop {
                Some(d) => format!("#extension {d} : enable"),
                None => format!("// {} (ES): built into desktop GLSL", name),
            };
        }
    }
    let mut text = lines.join("\n");
    for (es, _, renames) in ES_EXTENSIONS {
        if body.contains(es) {
            for (from, to) in *renames {
                text = replace_token(&text, from, to).0;
            }
        }
    }
    text
}

/// The fixed-function alpha test as GLSL: `main` renamed and wrapped by one that discards
/// fragments whose alpha fails `alpha OP reference` (`op` a GLSL comparison, or `never` /
/// `always`). The wrapper is appended, so the file's line numbers stay; a shader writing
/// `gl_FragData[0]` is tested on that.
pub fn alpha_test(text: &str, op: &str, reference: f32) -> String {
    let output = if text.contains("gl_FragData") { "gl_FragData[0]" } else { "gl_FragColor" };
    let fails = match op {
        "never" => "true".to_owned(),
        "always" => "false".to_owned(),
        op => format!("!({output}.a {op} {reference:?})"),
    };
    wrap_main(text, "rl_alpha_tested_main", &format!("if ({fails}) discard;"))
}

/// Renames the shader's `main` to `renamed` and appends a `main` that calls it and then
/// runs `after` (one statement or more). Appended, so the file's line numbers stay; the
/// text unchanged when it declares no `main`.
pub fn wrap_main(text: &str, renamed: &str, after: &str) -> String {
    let mut out = String::with_capacity(text.len() + 160);
    let mut rest = text;
    let mut found = false;
    // `void main (` as a declaration: the token `main` after `void`, followed by `(`.
    while let Some(i) = find_token(rest, "main") {
        let before = rest[..i].trim_end();
        let after_token = rest[i + 4..].trim_start();
        if !found && before.ends_with("void") && after_token.starts_with('(') {
            out.push_str(&rest[..i]);
            out.push_str(renamed);
            found = true;
        } else {
            out.push_str(&rest[..i + 4]);
        }
        rest = &rest[i + 4..];
    }
    out.push_str(rest);
    if !found {
        return text.to_owned();
    }
    out.push_str(&format!("\nvoid main()\n{{\n    {renamed}();\n    {after}\n}}\n"));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ftransform_and_the_matrices_become_declared_uniforms_and_lines_are_kept() {
        let src = "varying vec3 n;\nvoid main()\n{\n    gl_Position = ftransform();\n    n = gl_NormalMatrix * gl_Normal;\n}\n";
        let out = translate(src, Stage::Vertex).unwrap();
        assert!(out.contains("uniform mat4 rl_ModelViewProjectionMatrix;"));
        assert!(out.contains("attribute vec4 rl_Vertex;") && out.contains("attribute vec3 rl_Normal;"));
        assert!(out.contains("gl_Position = (rl_ModelViewProjectionMatrix * rl_Vertex);"));
        assert!(out.contains("n = rl_NormalMatrix * rl_Normal;"));
        assert!(!out.contains("gl_Normal") && out.contains("gl_Position"));
        // The body follows `#line 0` (its first line is line 1), line for line.
        let after = out.split_once("#line 0\n").unwrap().1;
        assert_eq!(after.lines().count(), src.lines().count());
        assert_eq!(
            after.lines().nth(3).unwrap(),
            "    gl_Position = (rl_ModelViewProjectionMatrix * rl_Vertex);"
        );
    }

    #[test]
    fn the_alpha_test_wraps_main_and_keeps_the_lines() {
        let src = "#version 110\nuniform float a;\nvoid  main ( void )\n{\n    gl_FragColor = vec4(1.0, 0.0, 0.0, a); // main\n}\n";
        let out = alpha_test(src, ">", 0.5);
        assert!(out.contains("void  rl_alpha_tested_main ( void )"));
        assert!(out.contains("if (!(gl_FragColor.a > 0.5)) discard;"));
        assert!(out.contains("// main"), "only the declaration is renamed");
        assert_eq!(
            out.lines().take(6).collect::<Vec<_>>(),
            src.lines().collect::<Vec<_>>()[..6]
                .iter()
                .map(|l| l.replace("void  main ( void )", "void  rl_alpha_tested_main ( void )"))
                .collect::<Vec<_>>()
        );
        let mrt = alpha_test("void main() { gl_FragData[0] = vec4(1.0); }", "never", 0.0);
        assert!(mrt.contains("if (true) discard;"));
        assert_eq!(alpha_test("float f() { return 1.0; }", ">", 0.5), "float f() { return 1.0; }");
    }

    #[test]
    fn names_that_merely_contain_a_builtin_are_left_alone() {
        let src = "#version 110\nuniform mat4 my_gl_ModelViewMatrix;\nvoid main() { gl_Position = gl_ModelViewMatrixInverse[0] + my_gl_ModelViewMatrix[0]; }\n";
        let out = translate(src, Stage::Vertex).unwrap();
        assert!(out.starts_with("#version 110\n"));
        assert!(out.contains("rl_ModelViewMatrixInverse[0]") && out.contains("my_gl_ModelViewMatrix[0]"));
        assert!(!out.contains("uniform mat4 rl_ModelViewMatrix;"), "only what is used is declared");
        assert!(out.contains("#line 1\n"));
    }

    #[test]
    fn es_shaders_become_desktop_120_and_plain_ones_are_untouched() {
        let src = "#version 100\nprecision mediump float;\nvarying mediump vec2 uv;\nvoid main() { gl_FragColor = vec4(uv, 0.0, 1.0); }\n";
        let out = translate(src, Stage::Fragment).unwrap();
        assert!(out.starts_with("#version 120\n#define lowp\n"));
        assert!(!out.contains("precision mediump float;"));
        assert!(
            translate("#version 110\nvoid main() { gl_FragColor = vec4(1.0); }\n", Stage::Fragment).is_none()
        );
        // In a fragment shader gl_Color is the interpolated colour (a built-in varying).
        assert!(translate("void main() { gl_FragColor = gl_Color; }\n", Stage::Fragment).is_none());
    }
}
