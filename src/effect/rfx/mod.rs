//! RenderMonkey workspaces (`.rfx`, RenderMonkey 1.5–1.82, the tool the thesis was written
//! in) onto relieflab's effect model: each OpenGL or OpenGL ES effect becomes a technique
//! folder — its shaders (one file per shader, `<effect>.<pass>.vert/.frag`), a
//! `technique.toml` with its passes, variables, textures and stream map, and stand-ins for
//! the media a RenderMonkey installation had and this machine does not.
//!
//! What is read (roxmltree; the file's DTD is allowed): `RmOpenGLEffect` / `RmOpenGLESEffect`
//! anywhere in the workspace (effect groups included); their passes (`RmGLPass`) in
//! `PASS_INDEX` order, the disabled ones (`ENABLED="FALSE"`) and those without shaders left
//! out; the shader code (`RmGLShader`, `PIXEL_SHADER` = fragment); variables from the
//! workspace, its group and the effect (the nearest wins): float, int, bool, vector,
//! colour, matrix and dynamic variables with `ARTIST_EDITABLE`, ranges and
//! `VARIABLE_SEMANTIC`; 2D / cube / 3D texture variables through the pass's
//! `RmTextureObject`, with stand-ins of their kind for missing files; renderable textures
//! and the passes that draw into them (`RmRenderTarget`) as render targets;
//! `RmStreamMap` channels; `RmModelData` through `RmModelReference` (one model per effect:
//! the last pass's); sampler and render states.
//! Each uniform the shaders declare gets a variable of the type the shader declares (a
//! vector variable feeding a `vec3` gives its first three values).
//!
//! DirectX effects (`RmDirectXEffect`, HLSL) are listed and refused, one line each; a file
//! that is not well-formed XML names its line and column.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

mod states;

/// What became of one effect of a workspace.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The effect's name in the workspace.
    pub name: String,
    /// The technique folder's name (and id).
    pub id: String,
    /// The folder's files, by name.
    pub files: Vec<(String, Vec<u8>)>,
    /// Things worth telling (a missing texture, an unknown model).
    pub warnings: Vec<String>,
}

/// A workspace read: its effects, and the ones refused with their reason.
#[derive(Debug, Clone)]
pub struct Workspace {
    pub path: PathBuf,
    pub effects: Vec<Imported>,
    /// (effect name, why) for each effect not imported.
    pub refused: Vec<(String, String)>,
}

/// An error that stops the whole file.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct RfxError {
    pub path: PathBuf,
    pub message: String,
}

fn fail(path: &Path, message: impl Into<String>) -> RfxError {
    RfxError { path: path.to_owned(), message: message.into() }
}

/// A workspace variable, as RenderMonkey stores it.
#[derive(Debug, Clone)]
enum Var {
    /// `values` row by row, `columns` to a row (1 for scalars and vectors).
    Numbers {
        kind: &'static str,
        values: Vec<f32>,
        columns: usize,
        min: Option<f32>,
        max: Option<f32>,
        editable: bool,
        semantic: String,
    },
    Bool {
        value: bool,
        editable: bool,
        semantic: String,
    },
    Texture {
        kind: TextureKind,
        file: String,
    },
    /// A renderable texture (a render target): its size and clear colour.
    Renderable {
        width: u32,
        height: u32,
        /// A floating-point format.
        float: bool,
        /// `USE_VIEWPORT_DIMENSIONS`: the frame's size, times `ratio`.
        viewport: bool,
        ratio: [f32; 2],
    },
    /// A light (`RmLightVariable`), as the fixed-function light a light object sets.
    Light(crate::effect::FixedLight),
    /// A material (`RmMaterialVariable`).
    Material(crate::effect::FixedMaterial),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum TextureKind {
    Flat,
    Cube,
    Volume,
}

/// Reads `path` and converts every OpenGL / OpenGL ES effect.
pub fn read(path: &Path) -> Result<Workspace, RfxError> {
    let bytes = std::fs::read(path)
        .map_err(|e| fail(path, format!("cannot read: {}", crate::files::describe(&e))))?;
    let text = String::from_utf8_lossy(&bytes);
    let options = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    let doc = roxmltree::Document::parse_with_options(&text, options).map_err(|e| {
        let pos = e.pos();
        fail(
            path,
            format!("line {}, column {}: not a well-formed RenderMonkey workspace: {e}", pos.row, pos.col),
        )
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "RENDER_MONKEY" {
        return Err(fail(
            path,
            format!(
                "line 1: the root element is <{}>, not <RENDER_MONKEY>: not a RenderMonkey workspace",
                root.tag_name().name()
            ),
        ));
    }
    let workspace_name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let version = root
        .descendants()
        .find(|n| n.has_tag_name("RmEffectWorkspace"))
        .and_then(|n| n.attribute("XML_VERSION"))
        .unwrap_or("RenderMonkey")
        .to_owned();
    let mut effects = Vec::new();
    let mut refused = Vec::new();
    let mut ids: Vec<String> = Vec::new();
    for node in root.descendants().filter(|n| n.is_element()) {
        let tag = node.tag_name().name();
        let name = node.attribute("NAME").unwrap_or("unnamed").to_owned();
        match tag {
            "RmDirectXEffect" | "RmHLSLEffect" => {
                refused.push((name, "a DirectX (HLSL) effect: relieflab runs OpenGL GLSL only".to_owned()))
            }
            "RmOpenGLEffect" | "RmOpenGLESEffect" => {
                let mut id = sanitize(&name);
                let base = id.clone();
                let mut k = 2;
                while ids.contains(&id) {
                    id = format!("{base}_{k}");
                    k += 1;
                }
                match effect(path, &workspace_name, &version, node, &id) {
                    Ok(imported) => {
                        ids.push(id);
                        effects.push(imported);
                    }
                    Err(why) => refused.push((name, why)),
                }
            }
            _ => {}
        }
    }
    Ok(Workspace { path: path.to_owned(), effects, refused })
}

/// A folder-safe, lower-case name (an effect's id, a workspace's folder).
pub fn sanitize_name(name: &str) -> String {
    sanitize(name)
}

fn sanitize(name: &str) -> String {
    let mut s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' }).collect();
    while s.contains("__") {
        s = s.replace("__", "_");
    }
    let s = s.trim_matches('_').to_owned();
    if s.is_empty() {
        "effect".into()
    } else {
        s
    }
}

fn attr_f32(n: roxmltree::Node, key: &str) -> Option<f32> {
    n.attribute(key).and_then(|v| v.trim().parse::<f32>().ok()).filter(|v| v.is_finite())
}

/// The four numbers `KEY_0` … `KEY_3` of `n`, each `default`'s where absent.
fn attr_f32x4(n: roxmltree::Node, key: &str, default: [f32; 4]) -> [f32; 4] {
    let mut c = default;
    for (k, v) in c.iter_mut().enumerate() {
        *v = attr_f32(n, &format!("{key}_{k}")).unwrap_or(*v);
    }
    c
}

fn is_true(n: roxmltree::Node, key: &str) -> bool {
    n.attribute(key).is_some_and(|v| v.eq_ignore_ascii_case("TRUE"))
}

/// The variables visible from `effect`: the workspace's, its group's, its own (nearest last).
fn variables(effect: roxmltree::Node) -> BTreeMap<String, (Var, roxmltree::NodeId)> {
    let mut scopes: Vec<roxmltree::Node> = effect.ancestors().filter(|n| n.is_element()).collect();
    scopes.reverse();
    let mut vars = BTreeMap::new();
    for scope in scopes {
        for n in scope.children().filter(|n| n.is_element()) {
            let Some(name) = n.attribute("NAME") else { continue };
            let editable = is_true(n, "ARTIST_EDITABLE");
            let semantic = n.attribute("VARIABLE_SEMANTIC").unwrap_or("").to_owned();
            let numbers = |kind: &'static str, values: Vec<f32>, columns: usize| {
                let clamp = is_true(n, "CLAMP");
                let (min, max) = if clamp { (attr_f32(n, "MIN"), attr_f32(n, "MAX")) } else { (None, None) };
                Var::Numbers { kind, values, columns, min, max, editable, semantic: semantic.clone() }
            };
            let indexed = |count: usize| {
                (0..count).map(|k| attr_f32(n, &format!("VALUE_{k}")).unwrap_or(0.0)).collect()
            };
            let var = match n.tag_name().name() {
                "RmFloatVariable" => numbers("float", vec![attr_f32(n, "VALUE").unwrap_or(0.0)], 1),
                "RmIntegerVariable" => numbers("int", vec![attr_f32(n, "VALUE").unwrap_or(0.0)], 1),
                "RmBooleanVariable" => {
                    Var::Bool { value: is_true(n, "VALUE"), editable, semantic: semantic.clone() }
                }
                "RmVectorVariable" => numbers("vector", indexed(4), 1),
                "RmColorVariable" => numbers("color", indexed(4), 1),
                // Stored row by row.
                "RmMatrixVariable" => numbers("matrix", indexed(16), 4),
                "RmDynamicVariable" => {
                    let mut values: Vec<(usize, usize, f32)> = n
                        .descendants()
                        .filter(|v| v.has_tag_name("RmDynamicVariableValue"))
                        .map(|v| {
                            let at = |k| v.attribute(k).and_then(|x| x.parse().ok()).unwrap_or(0);
                            (at("ROW_INDEX"), at("COLUMN_INDEX"), attr_f32(v, "VALUE").unwrap_or(0.0))
                        })
                        .collect();
                    values.sort_by_key(|(r, c, _)| (*r, *c));
                    let columns = n.attribute("COLUMNS").and_then(|c| c.parse().ok()).unwrap_or(1).max(1);
                    numbers("vector", values.into_iter().map(|(_, _, v)| v).collect(), columns)
                }
                "Rm2DTextureVariable" => Var::Texture {
                    kind: TextureKind::Flat,
                    file: n.attribute("FILE_NAME").unwrap_or("").to_owned(),
                },
                "RmCubemapVariable" => Var::Texture {
                    kind: TextureKind::Cube,
                    file: n.attribute("FILE_NAME").unwrap_or("").to_owned(),
                },
                "Rm3DTextureVariable" => Var::Texture {
                    kind: TextureKind::Volume,
                    file: n.attribute("FILE_NAME").unwrap_or("").to_owned(),
                },
                "RmLightVariable" => Var::Light(light(n)),
                "RmMaterialVariable" => {
                    let four = |key: &str, default| attr_f32x4(n, key, default);
                    let d = crate::effect::FixedMaterial::default();
                    Var::Material(crate::effect::FixedMaterial {
                        ambient: four("AMBIENT", d.ambient),
                        diffuse: four("DIFFUSE", d.diffuse),
                        specular: four("SPECULAR", d.specular),
                        emission: four("EMISSIVE", d.emission),
                        shininess: attr_f32(n, "SPECULAR_POWER").unwrap_or(0.0).clamp(0.0, 128.0),
                    })
                }
                "RmRenderableTexture" => {
                    let size = |k| {
                        n.attribute(k)
                            .and_then(|v| v.parse().ok())
                            .filter(|v| (1..=8192).contains(v))
                            .unwrap_or(512)
                    };
                    // Direct3D format numbers: the floating-point ones (16- and 32-bit
                    // R, RG, RGBA: 111–116) become RGBA32F targets.
                    let format =
                        n.attribute("FORMAT").and_then(|v| v.trim().parse::<u32>().ok()).unwrap_or(21);
                    let ratio = |k| attr_f32(n, k).filter(|r| (1.0 / 64.0..=4.0).contains(r)).unwrap_or(1.0);
                    Var::Renderable {
                        width: size("WIDTH"),
                        height: size("HEIGHT"),
                        float: (111..=116).contains(&format),
                        viewport: is_true(n, "USE_VIEWPORT_DIMENSIONS"),
                        ratio: [ratio("WIDTH_RATIO"), ratio("HEIGHT_RATIO")],
                    }
                }
                _ => continue,
            };
            vars.insert(name.to_owned(), (var, n.id()));
        }
    }
    vars
}

/// A uniform a shader declares: its GLSL type, name and array length.
#[derive(Debug, Clone, PartialEq)]
struct Uniform {
    ty: String,
    name: String,
    array: Option<u32>,
    /// Declared with an initialiser (`uniform float k = 2.0;`, GLSL 1.20).
    initialised: bool,
}

/// The source without comments (lines kept).
fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '/' && chars.peek() == Some(&'/') {
            for d in chars.by_ref() {
                if d == '\n' {
                    out.push('\n');
                    break;
                }
            }
        } else if c == '/' && chars.peek() == Some(&'*') {
            chars.next();
            let mut prev = ' ';
            for d in chars.by_ref() {
                if d == '\n' {
                    out.push('\n');
                }
                if prev == '*' && d == '/' {
                    break;
                }
                prev = d;
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// The uniforms `text` declares (`uniform [precision] type a, b[4];`).
fn uniforms(text: &str) -> Vec<Uniform> {
    declarations(text, "uniform")
}

/// The variables `text` declares with `keyword` (`uniform`, `attribute`).
fn declarations(text: &str, keyword: &str) -> Vec<Uniform> {
    let mut out = Vec::new();
    let word = format!("{keyword} ");
    for statement in strip_comments(text).split(';') {
        let s = statement.trim();
        // A declaration may follow a preprocessor line or a closing brace in the same chunk.
        let Some(start) = s.rfind(&word).filter(|&i| i == 0 || s[..i].ends_with(['\n', ' ', '}', '{']))
        else {
            continue;
        };
        let mut words = s[start + word.len()..]
            .split_whitespace()
            .filter(|w| !matches!(*w, "lowp" | "mediump" | "highp"));
        let Some(ty) = words.next() else { continue };
        let rest: String = words.collect::<Vec<_>>().join(" ");
        // Declarators split at the commas outside parentheses (an initialiser's are its
        // own), each without its initialiser.
        let mut declarators = vec![String::new()];
        let mut depth = 0i32;
        for c in rest.chars() {
            match c {
                '(' => depth += 1,
                ')' => depth -= 1,
                ',' if depth == 0 => {
                    declarators.push(String::new());
                    continue;
                }
                _ => {}
            }
            declarators.last_mut().expect("one").push(c);
        }
        for declarator in &declarators {
            let initialised = declarator.contains('=');
            let d = declarator.split('=').next().unwrap_or("").trim();
            let (name, array) = match d.split_once('[') {
                // A length the preprocessor gives (`w[N]`) is unknown here: 1 stands for it.
                Some((n, len)) => (n.trim(), Some(len.trim_end_matches(']').trim().parse().unwrap_or(1))),
                None => (d, None),
            };
            if !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                out.push(Uniform { ty: ty.to_owned(), name: name.to_owned(), array, initialised });
            }
        }
    }
    out
}

/// Where a media file a workspace names is on this machine: the path as written (Windows
/// separators turned), relative to the workspace; else a file of the same name, in any
/// letter case (Windows paths are case-blind), in the workspace's folder or the folder above
/// it, each with its subfolders two deep — where repositories keep the media
/// that RenderMonkey found at `..\..\Media\Textures\` or `C:\Program Files\…`. The
/// path as written when nothing is found (the caller says it is missing).
fn find_media(workspace_dir: &Path, file: &str) -> PathBuf {
    let workspace_dir = if workspace_dir.as_os_str().is_empty() { Path::new(".") } else { workspace_dir };
    let written = workspace_dir.join(file.replace('\\', "/"));
    if file.is_empty() || written.is_file() {
        return written;
    }
    let Some(name) = file.rsplit(['\\', '/']).next().filter(|n| !n.is_empty()) else {
        return written;
    };
    let listing = |d: &Path| -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(d)
            .map(|r| r.flatten().take(4096).map(|e| e.path()).collect())
            .unwrap_or_default();
        v.sort();
        v
    };
    let named = |p: &PathBuf| {
        p.is_file() && p.file_name().is_some_and(|n| n.to_string_lossy().eq_ignore_ascii_case(name))
    };
    // Breadth first, two deep, each folder listed once: the workspace's folder, then the one
    // above it (at most 512 folders a tree, 1024 in all).
    let mut searched = 0;
    let mut search = |top: &Path, skip: Option<&Path>| -> Option<PathBuf> {
        let mut queue = vec![(top.to_owned(), 0)];
        let mut k = 0;
        while k < queue.len() && searched < 1024 {
            let (folder, depth) = queue[k].clone();
            k += 1;
            searched += 1;
            let entries = listing(&folder);
            if let Some(found) = entries.iter().find(|p| named(p)) {
                return Some(found.clone());
            }
            if depth < 2 {
                for p in entries {
                    if queue.len() < 512 && p.is_dir() && Some(p.as_path()) != skip {
                        queue.push((p, depth + 1));
                    }
                }
            }
        }
        None
    };
    if let Some(found) = search(workspace_dir, None) {
        return found;
    }
    if let Some(parent) = workspace_dir.parent().filter(|p| !p.as_os_str().is_empty()) {
        if let Some(found) = search(parent, Some(workspace_dir)) {
            return found;
        }
    }
    written
}

/// Our built-in model for a RenderMonkey model file.
fn model_for(file: &str, workspace_dir: &Path, warnings: &mut Vec<String>) -> String {
    // The file itself when it is beside the workspace (even RenderMonkey's own Teapot.3ds:
    // then it is the very mesh), checked now so that a broken one is a warning, not a
    // failure later.
    let beside = find_media(workspace_dir, file);
    let loadable =
        ["obj", "3ds"].iter().any(|x| beside.extension().is_some_and(|e| e.eq_ignore_ascii_case(x)));
    let mut broken = None;
    if loadable && beside.is_file() {
        match crate::assets::resolve_model(&beside.to_string_lossy()) {
            Ok(_) => return beside.to_string_lossy().into_owned(),
            Err(e) => broken = Some(e.to_string()),
        }
    }
    let base = file.rsplit(['\\', '/']).next().unwrap_or(file);
    let stem = base.rsplit_once('.').map_or(base, |(s, _)| s).to_ascii_lowercase();
    let builtin = match stem.as_str() {
        s if s.contains("sphere") => "sphere",
        s if s.contains("teapot") => "teapot",
        s if s.contains("torus") => "torus",
        s if s.contains("cube") => "cube",
        s if s.contains("screenalignedquad") || s.contains("quad") => "plane",
        s if s.contains("disc") || s.contains("plane") || s.contains("terrain") => "plane",
        _ => {
            warnings.push(match broken {
                Some(e) => format!("model `{file}`: {e}: drawn on the sphere"),
                None => format!("model `{file}` is not a RenderMonkey built-in relieflab has, nor an .obj or .3ds beside the workspace: drawn on the sphere"),
            });
            return "sphere".to_owned();
        }
    };
    if let Some(e) = broken {
        warnings.push(format!("model `{file}`: {e}: drawn on the built-in {builtin}"));
    }
    builtin.to_owned()
}

/// Our stream for a RenderMonkey stream-channel usage (Direct3D's declaration usage codes).
fn stream_for(usage: &str) -> Option<&'static str> {
    Some(match usage {
        "0" => "position",
        "3" => "normal",
        "5" => "texcoord0",
        "6" => "tangent",
        "7" => "binormal",
        "10" => "color",
        _ => return None,
    })
}

fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if c.is_control() => {}
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn number(v: f32) -> String {
    let s = format!("{v}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// Numbers as a TOML list's items (`1.0, 0.5`).
fn numbers(v: &[f32]) -> String {
    v.iter().map(|x| number(*x)).collect::<Vec<_>>().join(", ")
}

/// `img` as PNG bytes (empty if encoding failed, which an in-memory RGBA8 image does not).
fn png(img: &image::RgbaImage) -> Vec<u8> {
    crate::files::png_bytes(img.as_raw(), img.width(), img.height(), image::ExtendedColorType::Rgba8)
        .unwrap_or_default()
}

/// A stand-in texture: a grey checker (2D; cube and 3D samplers get one too, noted).
fn checker() -> Vec<u8> {
    let img = image::RgbaImage::from_fn(64, 64, |x, y| {
        if (x / 8 + y / 8) % 2 == 0 {
            image::Rgba([200, 200, 200, 255])
        } else {
            image::Rgba([90, 90, 100, 255])
        }
    });
    png(&img)
}

/// The shader with the import's comment after its `#version` (drivers want `#version` on
/// the first line; blank lines before it are dropped). A shader without one is given
/// `#version 120`: RenderMonkey's drivers compiled such code as GLSL 1.20 would (implicit
/// int-to-float conversions, `5 * PI`), where a strict GLSL 1.10 compiler refuses it.
fn with_header(header: &str, code: &str) -> String {
    let trimmed = code.trim_start();
    if trimmed.starts_with("#version") {
        let (version, rest) = trimmed.split_once('\n').unwrap_or((trimmed, ""));
        format!("{}\n{header}{rest}", version.trim_end())
    } else {
        format!("#version 120\n{header}// (no #version in the workspace: compiled as GLSL 1.20, as RenderMonkey's drivers did)\n{code}")
    }
}

/// A stand-in cube map: a 6:1 strip of faces (+X −X +Y −Y +Z −Z), each its own colour
/// with a grid, so that reflections and refractions visibly turn with the view.
fn cube_strip() -> Vec<u8> {
    const COLOURS: [[u8; 3]; 6] =
        [[200, 80, 70], [70, 160, 200], [230, 220, 200], [90, 80, 60], [120, 190, 90], [170, 110, 200]];
    let n = 64u32;
    let img = image::RgbaImage::from_fn(6 * n, n, |x, y| {
        let c = COLOURS[(x / n) as usize];
        let line = (x % n) % 16 == 0 || y % 16 == 0;
        let k = if line { 0.6 } else { 1.0 };
        image::Rgba([(c[0] as f32 * k) as u8, (c[1] as f32 * k) as u8, (c[2] as f32 * k) as u8, 255])
    });
    png(&img)
}

/// A light variable as the fixed-function light OpenGL would hold: Direct3D-style types
/// (a directional light's `DIRECTION` is where the light travels: OpenGL's position is
/// towards the light, w = 0), the spotlight's outer cone `SPOTLIGHT_PHI` (radians, the whole
/// angle) as the cutoff half-angle in degrees, `FALLOFF` as the spot exponent.
fn light(n: roxmltree::Node) -> crate::effect::FixedLight {
    let d = crate::effect::FixedLight::default();
    let four = |key: &str, default| attr_f32x4(n, key, default);
    let three = |key: &str| [0, 1, 2].map(|k| attr_f32(n, &format!("{key}_{k}")).unwrap_or(0.0));
    let (position, direction) = (three("POSITION"), three("DIRECTION"));
    let kind = n.attribute("LIGHT_TYPE").unwrap_or("POSITIONAL").trim().to_ascii_uppercase();
    let attenuation = three("ATTENUATION");
    let mut l = crate::effect::FixedLight {
        ambient: four("AMBIENT", d.ambient),
        diffuse: four("DIFFUSE", d.diffuse),
        specular: four("SPECULAR", d.specular),
        position: [position[0], position[1], position[2], 1.0],
        attenuation: if attenuation.iter().all(|a| *a == 0.0) { d.attenuation } else { attenuation },
        ..d
    };
    match kind.as_str() {
        "DIRECTIONAL" => l.position = [-direction[0], -direction[1], -direction[2], 0.0],
        "SPOTLIGHT" => {
            l.spot_direction = direction;
            let phi = attr_f32(n, "SPOTLIGHT_PHI").unwrap_or(std::f32::consts::PI);
            l.spot_cutoff = (phi.to_degrees() * 0.5).clamp(0.0, 90.0);
            l.spot_exponent = attr_f32(n, "FALLOFF").unwrap_or(0.0).clamp(0.0, 128.0);
        }
        _ => {}
    }
    l
}

/// A renderable texture as the manifest's `[targets.NAME]` writes it.
struct RenderTargetToml {
    width: u32,
    height: u32,
    /// The colour the first pass that clears it clears it to.
    clear: Option<[f32; 4]>,
    float: bool,
    viewport: bool,
    /// The share of the frame it takes, with `viewport`.
    ratio: [f32; 2],
}

/// The direction (yaw, pitch in degrees, as `render::Camera` takes them) of the camera the
/// effect's last pass refers to (`RmCameraReference`), or of the one camera in its scope:
/// from the `LOOK_AT_VECTOR` to the `CAMERA_POSITION`. The distance is not taken (our
/// models are not RenderMonkey's size: the framing fits the model), nor the roll.
fn camera_direction(effect: roxmltree::Node) -> Option<[f32; 2]> {
    let reference_node = effect.descendants().rfind(|n| n.has_tag_name("RmCameraReference"));
    // USE_ACTIVE_CAMERA: the pass follows whatever camera the viewer has.
    if reference_node.is_some_and(|n| is_true(n, "USE_ACTIVE_CAMERA")) {
        return None;
    }
    let reference = reference_node.and_then(|n| n.attribute("NAME"));
    let cameras: Vec<roxmltree::Node> =
        effect.ancestors().flat_map(|a| a.children()).filter(|n| n.has_tag_name("RmCamera")).collect();
    let camera = match reference {
        Some(r) => cameras.iter().find(|c| c.attribute("NAME") == Some(r)),
        None if cameras.len() == 1 => cameras.first(),
        None => None,
    }?;
    let v = |k: &str| attr_f32(*camera, k);
    let eye = glam::Vec3::new(v("CAMERA_POSITION_X")?, v("CAMERA_POSITION_Y")?, v("CAMERA_POSITION_Z")?);
    let at = glam::Vec3::new(
        v("LOOK_AT_VECTOR_X").unwrap_or(0.0),
        v("LOOK_AT_VECTOR_Y").unwrap_or(0.0),
        v("LOOK_AT_VECTOR_Z").unwrap_or(0.0),
    );
    let d = (eye - at).try_normalize()?;
    let pitch = d.y.clamp(-1.0, 1.0).asin().to_degrees().clamp(-89.0, 89.0);
    let yaw = d.x.atan2(d.z).to_degrees();
    Some([(yaw * 10.0).round() / 10.0, (pitch * 10.0).round() / 10.0])
}

/// One pass of an imported effect, as the manifest writes it.
struct ManifestPass {
    name: String,
    stem: String,
    /// Its `[textures.*]` tables and `[streams]` entries, as TOML.
    textures: String,
    streams: String,
    /// Its render states as an inline table's entries.
    states: String,
    target: Option<String>,
    /// What of its target it clears (`all`, `color`, `depth`, `none`).
    target_clear: &'static str,
    model: Option<String>,
}

/// One effect as a technique folder.
fn effect(
    path: &Path,
    workspace: &str,
    version: &str,
    node: roxmltree::Node,
    id: &str,
) -> Result<Imported, String> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = node.attribute("NAME").unwrap_or("unnamed");
    let vars = variables(node);
    let mut warnings = Vec::new();
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut passes: Vec<(i64, usize, roxmltree::Node)> = node
        .children()
        // RenderMonkey 1.7+ writes an ES effect's passes and shaders as RmGLESPass and
        // RmGLESShader; earlier files as the desktop ones.
        .filter(|n| n.has_tag_name("RmGLPass") || n.has_tag_name("RmGLESPass"))
        .enumerate()
        .map(|(k, n)| (n.attribute("PASS_INDEX").and_then(|v| v.parse().ok()).unwrap_or(k as i64), k, n))
        .collect();
    passes.sort_by_key(|(index, k, _)| (*index, *k));
    let mut manifest_passes = Vec::new();
    let mut all_uniforms: Vec<Uniform> = Vec::new();
    let mut model = None;
    let mut targets: BTreeMap<String, RenderTargetToml> = BTreeMap::new();
    let mut lights: BTreeMap<usize, crate::effect::FixedLight> = BTreeMap::new();
    let mut front_material: Option<crate::effect::FixedMaterial> = None;
    for (_, _, pass) in &passes {
        let pass_name = pass.attribute("NAME").unwrap_or("pass");
        if pass.attribute("ENABLED").is_some_and(|v| v.eq_ignore_ascii_case("FALSE")) {
            warnings.push(format!("pass `{pass_name}` is disabled in the workspace: left out"));
            continue;
        }
        let code = |fragment: bool| {
            pass.children()
                .filter(|n| n.has_tag_name("RmGLShader") || n.has_tag_name("RmGLESShader"))
                .find(|n| is_true(*n, "PIXEL_SHADER") == fragment)
                .and_then(|n| n.descendants().find(|c| c.has_tag_name("RmShaderCode")))
                .map(|c| c.children().filter_map(|t| t.text()).collect::<String>())
        };
        let (Some(vs), Some(fs)) = (code(false), code(true)) else {
            warnings.push(format!("pass `{pass_name}` has no vertex and fragment shader pair: left out"));
            continue;
        };
        // Render to texture: the pass draws into a renderable texture of the workspace.
        let mut target_clear = "all";
        let target = match pass.children().find(|n| n.has_tag_name("RmRenderTarget")) {
            Some(t) if !is_true(t, "RENDER_TO_SCREEN") => {
                let tname = t.attribute("NAME").unwrap_or("target");
                let Some((Var::Renderable { width, height, float, viewport, ratio }, _)) = vars.get(tname)
                else {
                    return Err(format!("pass `{pass_name}` renders into `{tname}`, which is no renderable texture of the workspace"));
                };
                // CLEAR_COLOR_VALUE is packed as the render states' colours are (its alpha
                // byte is left 0: the target is cleared opaque). The first pass that clears
                // the target's colour gives it its clear colour.
                let clears =
                    |key: &str| t.attribute(key).is_none_or(|v| !v.trim().eq_ignore_ascii_case("FALSE"));
                let (colour, depth) = (clears("COLOR_CLEAR"), clears("DEPTH_CLEAR"));
                let packed =
                    t.attribute("CLEAR_COLOR_VALUE").and_then(|v| v.trim().parse::<i64>().ok()).unwrap_or(0);
                let c = states::decode_color(packed);
                let entry = targets.entry(sanitize(tname)).or_insert(RenderTargetToml {
                    width: *width,
                    height: *height,
                    clear: None,
                    float: *float,
                    viewport: *viewport,
                    ratio: *ratio,
                });
                if colour && entry.clear.is_none() {
                    entry.clear = Some([c[0], c[1], c[2], 1.0]);
                }
                target_clear = match (colour, depth) {
                    (true, true) => "all",
                    (true, false) => "color",
                    (false, true) => "depth",
                    (false, false) => "none",
                };
                Some(sanitize(tname))
            }
            _ => None,
        };
        let stem = format!("{id}.{}", sanitize(pass_name));
        let header = |stage: &str| {
            format!("// Imported by relieflab from {workspace} ({version}): effect \"{name}\", pass \"{pass_name}\", {stage} shader.\n")
        };
        for u in uniforms(&vs).into_iter().chain(uniforms(&fs)) {
            if !all_uniforms.iter().any(|a| a.name == u.name) {
                all_uniforms.push(u);
            }
        }
        files.push((format!("{stem}.vert"), with_header(&header("vertex"), &vs).into_bytes()));
        files.push((format!("{stem}.frag"), with_header(&header("fragment"), &fs).into_bytes()));
        // Textures: the pass's texture objects name the sampler and the texture variable.
        let mut textures = String::new();
        for object in pass.children().filter(|n| n.has_tag_name("RmTextureObject")) {
            let Some(sampler) = object.attribute("NAME") else { continue };
            let reference = object
                .children()
                .find(|n| n.has_tag_name("RmTextureReference"))
                .and_then(|n| n.attribute("NAME"));
            let var = reference.and_then(|r| vars.get(r));
            let (kind, file) = match var {
                Some((Var::Texture { kind, file }, _)) => (*kind, file.clone()),
                Some((Var::Renderable { .. }, _)) => {
                    let tname = sanitize(reference.unwrap_or(""));
                    let table = if passes.len() > 1 { "passes." } else { "" };
                    textures.push_str(&format!(
                        "\n[{table}textures.{sampler}]\ntarget = {}\n",
                        toml_string(&tname)
                    ));
                    continue;
                }
                _ => (TextureKind::Flat, String::new()),
            };
            let source = find_media(dir, &file);
            let readable = ["png", "jpg", "jpeg", "bmp", "tga"]
                .iter()
                .any(|e| source.extension().is_some_and(|x| x.eq_ignore_ascii_case(e)));
            let table = if passes.len() > 1 { "passes." } else { "" };
            let is_dds = source.extension().is_some_and(|x| x.eq_ignore_ascii_case("dds"));
            // RenderMonkey's own media are DirectDraw Surfaces: decoded here and written as
            // PNG (a cube map as its six faces side by side).
            let dds = (is_dds && source.is_file()).then(|| crate::assets::dds::read(&source));
            let mut missing = if file.is_empty() {
                "no file".to_owned()
            } else {
                format!("`{file}` is not beside the workspace")
            };
            let decoded = match dds {
                Some(Ok(image)) => {
                    let fits = match kind {
                        TextureKind::Flat => !image.cube && !image.volume,
                        TextureKind::Cube => image.cube,
                        TextureKind::Volume => false,
                    };
                    if fits {
                        Some(image)
                    } else {
                        let what = if image.cube {
                            "a cube map"
                        } else if image.volume {
                            "a volume (3D DDS files are not loaded)"
                        } else {
                            "a 2D texture"
                        };
                        missing = format!("`{file}` is {what}");
                        None
                    }
                }
                Some(Err(e)) => {
                    missing = e.to_string();
                    None
                }
                None => None,
            };
            let entry = match (kind, decoded) {
                (TextureKind::Flat, Some(image)) => {
                    let out = format!("{}.png", sanitize(sampler));
                    files.push((out.clone(), png(&image.images[0])));
                    format!("file = {}", toml_string(&out))
                }
                (TextureKind::Cube, Some(image)) => {
                    let out = format!("{}.cube.png", sanitize(sampler));
                    let n = image.images[0].width();
                    let mut strip = image::RgbaImage::new(6 * n, image.images[0].height());
                    for (k, face) in image.images.iter().enumerate().take(6) {
                        image::imageops::replace(&mut strip, face, (k as u32 * n) as i64, 0);
                    }
                    files.push((out.clone(), png(&strip)));
                    format!("file = {}\nkind = \"cube\"", toml_string(&out))
                }
                (kind, _) => match kind {
                    TextureKind::Flat if readable && source.is_file() => {
                        let ext = source
                            .extension()
                            .map(|e| e.to_string_lossy().to_lowercase())
                            .unwrap_or_default();
                        let out = format!("{}.{ext}", sanitize(sampler));
                        files.push((out.clone(), std::fs::read(&source).unwrap_or_default()));
                        format!("file = {}", toml_string(&out))
                    }
                    TextureKind::Flat => {
                        let out = format!("{}.standin.png", sanitize(sampler));
                        warnings.push(format!(
                            "sampler `{sampler}`: 2D texture: {missing}; a checker stand-in is used ({out})"
                        ));
                        files.push((out.clone(), checker()));
                        format!("file = {}", toml_string(&out))
                    }
                    TextureKind::Cube => {
                        let out = format!("{}.standin_cube.png", sanitize(sampler));
                        warnings.push(format!("sampler `{sampler}`: cube map: {missing}; a stand-in cube of six coloured faces is used ({out})"));
                        files.push((out.clone(), cube_strip()));
                        format!("file = {}\nkind = \"cube\"", toml_string(&out))
                    }
                    TextureKind::Volume => {
                        warnings.push(format!(
                            "sampler `{sampler}`: 3D texture: {missing}; generated 3D noise is used"
                        ));
                        "map = \"noise3d\"".to_owned()
                    }
                },
            };
            let (state, sampler_warnings) = states::sampler_states(object);
            warnings.extend(sampler_warnings.into_iter().map(|w| format!("sampler `{sampler}`: {w}")));
            let filter = format!("{:?}", state.filter).to_lowercase();
            let wrap = format!("{:?}", state.wrap).to_lowercase();
            textures.push_str(&format!(
                "\n[{table}textures.{sampler}]\n{entry}\nfilter = \"{filter}\"\nwrap = \"{wrap}\"\nanisotropy = {}\n",
                number(state.anisotropy)
            ));
        }
        // Streams: attributes named otherwise than our streams.
        let mut streams = String::new();
        let mut mapped: Vec<String> = Vec::new();
        let map = pass
            .children()
            .find(|n| n.has_tag_name("RmStreamMapReference"))
            .and_then(|n| n.attribute("NAME"));
        if let Some(map) = map {
            let channels = node
                .ancestors()
                .flat_map(|a| a.children())
                .filter(|n| n.has_tag_name("RmStreamMap") && n.attribute("NAME") == Some(map))
                .flat_map(|n| {
                    n.descendants().filter(|c| c.has_tag_name("RmStreamChannel")).collect::<Vec<_>>()
                });
            for c in channels {
                let (Some(attribute), Some(stream)) =
                    (c.attribute("ATTRIBUTE_NAME"), c.attribute("USAGE").and_then(stream_for))
                else {
                    continue;
                };
                let ours = crate::effect::manifest::STREAM_NAMES.iter().any(|(_, rm)| *rm == attribute);
                if !ours && !attribute.is_empty() && !attribute.starts_with("gl_") {
                    streams.push_str(&format!("{attribute} = \"{stream}\"\n"));
                    mapped.push(attribute.to_owned());
                }
            }
        }
        // Attributes no stream feeds (a workspace's own per-vertex data): the constant
        // (0, 0, 0, 1), said.
        for a in declarations(&vs, "attribute") {
            let ours = crate::effect::manifest::STREAM_NAMES.iter().any(|(_, rm)| *rm == a.name);
            if !ours && !a.name.starts_with("gl_") && !mapped.contains(&a.name) {
                warnings.push(format!(
                    "attribute `{}` has no stream relieflab models provide: it reads (0, 0, 0, 1)",
                    a.name
                ));
                streams.push_str(&format!("{} = \"constant\"\n", a.name));
            }
        }
        // Samplers the shaders declare that no texture object feeds: a stand-in of their kind.
        for u in uniforms(&vs).into_iter().chain(uniforms(&fs)) {
            let fed = pass
                .children()
                .any(|n| n.has_tag_name("RmTextureObject") && n.attribute("NAME") == Some(u.name.as_str()));
            if !u.ty.starts_with("sampler") || fed || textures.contains(&format!("textures.{}]", u.name)) {
                continue;
            }
            let table = if passes.len() > 1 { "passes." } else { "" };
            let entry = match u.ty.as_str() {
                "samplerCube" => {
                    let out = format!("{}.standin_cube.png", sanitize(&u.name));
                    files.push((out.clone(), cube_strip()));
                    format!("file = {}\nkind = \"cube\"", toml_string(&out))
                }
                "sampler3D" => "map = \"noise3d\"".to_owned(),
                _ => {
                    let out = format!("{}.standin.png", sanitize(&u.name));
                    files.push((out.clone(), checker()));
                    format!("file = {}", toml_string(&out))
                }
            };
            warnings
                .push(format!("sampler `{}` has no texture in the workspace: a stand-in is bound", u.name));
            textures.push_str(&format!("\n[{table}textures.{}]\n{entry}\n", u.name));
        }
        // Light and material objects: the fixed-function state legacy shaders read
        // (gl_LightSource[INDEX], gl_FrontMaterial), from the variables they refer to.
        for object in
            pass.children().filter(|n| n.has_tag_name("RmLightObject") || n.has_tag_name("RmMaterialObject"))
        {
            let reference = object
                .children()
                .find(|n| n.has_tag_name("RmLightReference") || n.has_tag_name("RmMaterialReference"))
                .and_then(|n| n.attribute("NAME"))
                .unwrap_or("");
            match (vars.get(reference).map(|(v, _)| v), object.tag_name().name()) {
                (Some(Var::Light(l)), "RmLightObject") => {
                    let index = object.attribute("INDEX").and_then(|i| i.trim().parse::<usize>().ok()).unwrap_or(0);
                    if index < 8 {
                        lights.insert(index, *l);
                    } else {
                        warnings.push(format!("light object `{reference}`: index {index} is past gl_LightSource[7]: left out"));
                    }
                }
                (Some(Var::Material(m)), "RmMaterialObject") => front_material = Some(*m),
                _ => warnings.push(format!(
                    "pass `{pass_name}`: the {} refers to `{reference}`, which is no such variable of the workspace: left out",
                    if object.has_tag_name("RmLightObject") { "light object" } else { "material object" }
                )),
            }
        }
        // The pass's model; the effect's is the last pass's, the one the picture shows.
        let pass_model = {
            let reference = pass
                .children()
                .find(|n| n.has_tag_name("RmModelReference"))
                .and_then(|n| n.attribute("NAME"));
            let file = reference
                .and_then(|r| {
                    node.ancestors()
                        .flat_map(|a| a.children())
                        .find(|n| n.has_tag_name("RmModelData") && n.attribute("NAME") == Some(r))
                })
                .and_then(|n| n.attribute("FILE_NAME"));
            file.map(|file| model_for(file, dir, &mut warnings))
        };
        if pass_model.is_some() {
            model = pass_model.clone();
        }
        let (pass_states, state_warnings) = states::render_states(*pass);
        warnings.extend(state_warnings.into_iter().map(|w| format!("pass `{pass_name}`: {w}")));
        let states = states::states_toml(&pass_states);
        manifest_passes.push(ManifestPass {
            name: pass_name.to_owned(),
            stem,
            textures,
            streams,
            states,
            target,
            target_clear,
            model: pass_model,
        });
    }
    if manifest_passes.is_empty() {
        return Err("no pass with a vertex and a fragment shader".to_owned());
    }
    // The manifest.
    let mut toml = String::new();
    toml.push_str(&format!("name = {}\n", toml_string(name)));
    toml.push_str("section = \"RenderMonkey\"\n");
    toml.push_str(&format!("paper = {}\n", toml_string(&format!("{workspace} ({version})"))));
    toml.push_str(&format!(
        "summary = {}\n",
        toml_string(&format!(
            "Imported from the RenderMonkey workspace {workspace}: effect {name}, {} pass(es).",
            manifest_passes.len()
        ))
    ));
    toml.push_str(&format!("model = {}\n", toml_string(model.as_deref().unwrap_or("sphere"))));
    toml.push_str("material = \"tiles\"\n");
    let single = manifest_passes.len() == 1 && manifest_passes[0].target.is_none();
    if single {
        let p = &manifest_passes[0];
        toml.push_str(&format!(
            "vertex = {}\nfragment = {}\n",
            toml_string(&format!("{}.vert", p.stem)),
            toml_string(&format!("{}.frag", p.stem))
        ));
        // RenderMonkey kept Direct3D's less-or-equal depth test, and culled nothing.
        toml.push_str(&format!("states = {{ {} }}\n", p.states));
    }
    toml.push('\n');
    if let Some([yaw, pitch]) = camera_direction(node) {
        toml.push_str(&format!(
            "# The workspace's saved camera: the direction from its look-at point to its eye.\n[camera]\nyaw = {}\npitch = {}\n\n",
            number(yaw),
            number(pitch)
        ));
    }
    let list = numbers;
    for (index, l) in &lights {
        toml.push_str(&format!(
            "# A light object of the workspace: gl_LightSource[{index}].\n[lights.{index}]\nambient = [{}]\ndiffuse = [{}]\nspecular = [{}]\nposition = [{}]\nspot_direction = [{}]\nspot_exponent = {}\nspot_cutoff = {}\nattenuation = [{}]\n\n",
            list(&l.ambient),
            list(&l.diffuse),
            list(&l.specular),
            list(&l.position),
            list(&l.spot_direction),
            number(l.spot_exponent),
            number(l.spot_cutoff),
            list(&l.attenuation)
        ));
    }
    if let Some(m) = front_material {
        toml.push_str(&format!(
            "# The workspace's material object: gl_FrontMaterial.\n[front_material]\nambient = [{}]\ndiffuse = [{}]\nspecular = [{}]\nemission = [{}]\nshininess = {}\n\n",
            list(&m.ambient),
            list(&m.diffuse),
            list(&m.specular),
            list(&m.emission),
            number(m.shininess)
        ));
    }
    for u in &all_uniforms {
        if u.ty.starts_with("sampler") {
            continue;
        }
        toml.push_str(&variable_toml(u, vars.get(&u.name).map(|(v, _)| v), &mut warnings)?);
    }
    for (name, t) in &targets {
        toml.push_str(&format!(
            "[targets.{name}]\nwidth = {}\nheight = {}\nclear_color = [{}]\n{}{}\n",
            t.width,
            t.height,
            numbers(&t.clear.unwrap_or([0.0, 0.0, 0.0, 1.0])),
            if t.float { "format = \"rgba32f\"\n" } else { "" },
            if t.viewport {
                if t.ratio == [1.0, 1.0] {
                    "viewport = true\n".to_owned()
                } else {
                    format!(
                        "viewport = true\nviewport_scale = [{}, {}]\n",
                        number(t.ratio[0]),
                        number(t.ratio[1])
                    )
                }
            } else {
                String::new()
            }
        ));
    }
    for p in &manifest_passes {
        if single {
            toml.push_str(&p.textures);
            if !p.streams.is_empty() {
                toml.push_str(&format!("\n[streams]\n{}", p.streams));
            }
        } else {
            // RenderMonkey kept Direct3D's depth test, less-or-equal: a later pass over the
            // same geometry draws. A pass that draws another model than the picture's
            // (the teapot rendered into a target) names it.
            let own_model = p.model.as_ref().filter(|m| Some(*m) != model.as_ref());
            toml.push_str(&format!(
                "\n[[passes]]\nname = {}\nvertex = {}\nfragment = {}\nstates = {{ {} }}\n{}{}",
                toml_string(&p.name),
                toml_string(&format!("{}.vert", p.stem)),
                toml_string(&format!("{}.frag", p.stem)),
                p.states,
                p.target
                    .as_ref()
                    .map(|t| {
                        let clear = if p.target_clear == "all" {
                            String::new()
                        } else {
                            format!("target_clear = \"{}\"\n", p.target_clear)
                        };
                        format!("target = {}\n{clear}", toml_string(t))
                    })
                    .unwrap_or_default(),
                own_model.map(|m| format!("model = {}\n", toml_string(m))).unwrap_or_default()
            ));
            toml.push_str(&p.textures);
            if !p.streams.is_empty() {
                toml.push_str(&format!("\n[passes.streams]\n{}", p.streams));
            }
        }
    }
    files.push(("technique.toml".into(), toml.into_bytes()));
    Ok(Imported { name: name.to_owned(), id: id.to_owned(), files, warnings })
}

/// The manifest entry of one uniform, typed as the shader declares it, valued from the
/// workspace's variable of that name.
fn variable_toml(u: &Uniform, var: Option<&Var>, warnings: &mut Vec<String>) -> Result<String, String> {
    let head = format!("[variables.{}]\n", u.name);
    if let Some(count) = u.array {
        // RenderMonkey has no array variables: the array is what the shader initialises
        // it to (or 0), here as there.
        if !matches!(
            u.ty.as_str(),
            "float" | "int" | "bool" | "vec2" | "vec3" | "vec4" | "mat2" | "mat3" | "mat4"
        ) {
            return Err(format!("uniform `{}` is an array of {}: not supported", u.name, u.ty));
        }
        warnings.push(format!(
            "uniform `{}` is an array of {count}, which no RenderMonkey variable fills: left as the shader initialises it",
            u.name
        ));
        let doc = "an array no RenderMonkey variable fills";
        return Ok(format!("{head}type = \"{}\"\ncount = {count}\ndoc = \"{doc}\"\n\n", u.ty));
    }
    let semantic = match var {
        Some(Var::Numbers { semantic, .. }) | Some(Var::Bool { semantic, .. }) => semantic.as_str(),
        _ => "",
    };
    if !semantic.is_empty() {
        if super::Semantic::parse(semantic).is_some() {
            return Ok(format!("{head}semantic = {}\n\n", toml_string(semantic)));
        }
        warnings.push(format!(
            "variable `{}`: semantic `{semantic}` is not one relieflab feeds: its stored value is used",
            u.name
        ));
    }
    let components = match u.ty.as_str() {
        "float" | "int" | "bool" => 1,
        "vec2" => 2,
        "vec3" => 3,
        "vec4" => 4,
        "mat2" => 4,
        "mat3" => 9,
        "mat4" => 16,
        other => return Err(format!("uniform `{}` is a {other}: not supported yet", u.name)),
    };
    let colour =
        matches!(var, Some(Var::Numbers { kind: "color", .. })) && matches!(u.ty.as_str(), "vec3" | "vec4");
    let (values, columns, min, max, editable) = match var {
        Some(Var::Numbers { values, columns, min, max, editable, .. }) => {
            (values.clone(), *columns, *min, *max, *editable)
        }
        Some(Var::Bool { value, editable, .. }) => {
            (vec![if *value { 1.0 } else { 0.0 }], 1, None, None, *editable)
        }
        _ if u.initialised => {
            // Left to the shader, as RenderMonkey left it (an array of one is a uniform
            // the manifest does not set).
            warnings.push(format!(
                "uniform `{}` has no variable in the workspace: it keeps the shader's initialiser",
                u.name
            ));
            return Ok(format!(
                "{head}type = \"{}\"\ncount = 1\ndoc = \"the shader's initialiser\"\n\n",
                u.ty
            ));
        }
        _ => {
            warnings.push(format!(
                "uniform `{}` has no variable in the workspace: it is 0, as RenderMonkey left it",
                u.name
            ));
            (Vec::new(), 1, None, None, true)
        }
    };
    let mut v: Vec<f32> = if u.ty.starts_with("mat") {
        // RenderMonkey stores a matrix row by row; the uniform takes its upper left n × n
        // corner, column by column (GL's order); an all-zero matrix is the identity.
        let n = (components as f64).sqrt() as usize;
        let rows = values.len() / columns.max(1);
        let at = |r: usize, c: usize| {
            if r < rows && c < columns {
                values.get(r * columns + c).copied().unwrap_or(0.0)
            } else {
                0.0
            }
        };
        let mut m: Vec<f32> =
            (0..n).flat_map(|c| (0..n).map(move |r| (r, c))).map(|(r, c)| at(r, c)).collect();
        if m.iter().all(|x| *x == 0.0) {
            m = (0..n * n).map(|k| if k % (n + 1) == 0 { 1.0 } else { 0.0 }).collect();
        }
        m
    } else {
        values.into_iter().take(components).collect()
    };
    v.resize(components, 0.0);
    let doc = if editable { "artist-editable in the workspace" } else { "a constant of the workspace" };
    let mut out = head;
    match u.ty.as_str() {
        "float" => {
            out.push_str(&format!("type = \"float\"\ndefault = {}\n", number(v[0])));
            if let (Some(lo), Some(hi)) = (min, max) {
                if lo <= v[0] && v[0] <= hi {
                    out.push_str(&format!("min = {}\nmax = {}\n", number(lo), number(hi)));
                }
            }
        }
        "int" => out.push_str(&format!("type = \"int\"\ndefault = {}\n", v[0].round() as i64)),
        "bool" => out.push_str(&format!("type = \"bool\"\ndefault = {}\n", v[0] != 0.0)),
        ty => {
            let ty = if colour { "color" } else { ty };
            out.push_str(&format!("type = \"{ty}\"\ndefault = [{}]\n", numbers(&v)));
        }
    }
    out.push_str(&format!("doc = {}\n\n", toml_string(doc)));
    Ok(out)
}

/// Writes each imported effect as a folder under `out`; returns the folders.
pub fn write(ws: &Workspace, out: &Path) -> Result<Vec<PathBuf>, crate::files::OutputError> {
    let mut folders = Vec::new();
    for e in &ws.effects {
        let dir = out.join(&e.id);
        crate::files::ensure_dir(&dir)?;
        for (name, bytes) in &e.files {
            crate::files::write_bytes(&dir.join(name), bytes)?;
        }
        folders.push(dir);
    }
    Ok(folders)
}

/// `file.rfx` or `file.rfx:Effect`: the workspace path and the effect asked for.
pub fn split_arg(arg: &str) -> Option<(PathBuf, Option<String>)> {
    let lower = arg.to_ascii_lowercase();
    if lower.ends_with(".rfx") {
        return Some((PathBuf::from(arg), None));
    }
    let i = lower.rfind(".rfx:")?;
    Some((PathBuf::from(&arg[..i + 4]), Some(arg[i + 5..].to_owned())))
}

/// Imports `path` into the cache (or a temporary folder) and returns the folder of the
/// effect asked for (by name or id; the first when none is asked for), with the import's
/// warnings.
pub fn import_for_use(path: &Path, effect: Option<&str>) -> Result<(PathBuf, Vec<String>), RfxError> {
    let ws = read(path)?;
    let listed = || {
        let names: Vec<String> = ws.effects.iter().map(|e| format!("{} ({})", e.name, e.id)).collect();
        let refused: Vec<String> = ws.refused.iter().map(|(n, why)| format!("{n}: {why}")).collect();
        format!(
            "its OpenGL effects are: {}{}",
            if names.is_empty() { "none".to_owned() } else { names.join(", ") },
            if refused.is_empty() { String::new() } else { format!("; refused: {}", refused.join("; ")) }
        )
    };
    let chosen = match effect {
        None => ws.effects.first(),
        Some(want) => ws.effects.iter().find(|e| e.name == want || e.id == want),
    };
    let Some(chosen) = chosen else {
        return Err(fail(
            path,
            match effect {
                Some(want) => format!("has no OpenGL effect `{want}`; {}", listed()),
                None => format!("has no OpenGL effect to open; {}", listed()),
            },
        ));
    };
    let bytes = std::fs::read(path).unwrap_or_default();
    let key = blake3::hash(&bytes).to_hex();
    let base = crate::files::cache_dir().unwrap_or_else(std::env::temp_dir).join("rfx").join(&key[..16]);
    let one = Workspace { path: ws.path.clone(), effects: vec![chosen.clone()], refused: Vec::new() };
    write(&one, &base).map_err(|e| fail(path, format!("cannot write the imported effect: {e}")))?;
    Ok((base.join(&chosen.id), chosen.warnings.clone()))
}

/// XML text with `&`, `<`, `>` and `"` escaped (attribute values).
fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The RenderMonkey name of one of our built-in models.
fn model_file(model: &str) -> String {
    match model {
        "sphere" => "Sphere.3ds".into(),
        "teapot" => "Teapot.3ds".into(),
        "torus" => "Torus.3ds".into(),
        "cube" => "Cube.x".into(),
        "plane" => "Plane.3ds".into(),
        other => other.replace('/', "\\"),
    }
}

/// `effect` as a RenderMonkey 1.82 workspace (the format the thesis used): one OpenGL
/// effect with its variables (semantics as RenderMonkey's, relieflab's own `LightPosition`
/// as a vector holding `light`), its passes' shaders and their textures, named by `textures`
/// (uniform → the image file written beside the workspace), a stream map of RenderMonkey's
/// stream names and the model by RenderMonkey's name. [`read`] of the result gives the
/// effect back.
pub fn export(
    effect: &super::Effect,
    textures: &[(String, String)],
    light: [f32; 3],
) -> Result<String, String> {
    use super::{Semantic, Value, ValueType, VariableKind};
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"yes\"?>\n");
    x.push_str(&format!(
        "<!-- Written by relieflab from {}: {} (thesis §{}). -->\n",
        xml(&effect.source.display().to_string()),
        xml(&effect.name),
        xml(&effect.section)
    ));
    x.push_str("<RENDER_MONKEY>\n <RmEffectWorkspace NAME=\"Effect Workspace\" API=\"\" XML_VERSION=\"RenderMonkey 1.82\">\n");
    x.push_str(" <RmEffectGroup NAME=\"relieflab\" API=\"\">\n");
    x.push_str(&format!("  <RmOpenGLEffect NAME=\"{}\" API=\"OpenGL\">\n", xml(&effect.name)));
    for v in &effect.variables {
        let name = xml(&v.name);
        match &v.kind {
            VariableKind::Predefined(Semantic::LightPosition) => x.push_str(&format!(
                "   <RmVectorVariable NAME=\"{name}\" API=\"\" ARTIST_EDITABLE=\"TRUE\" VARIABLE_SEMANTIC=\"\" VALUE_0=\"{}\" VALUE_1=\"{}\" VALUE_2=\"{}\" VALUE_3=\"1.000000\"/>\n",
                light[0], light[1], light[2]
            )),
            VariableKind::Predefined(s) => {
                let tag = match s.shape() {
                    super::semantic::Shape::Scalar => "RmFloatVariable",
                    super::semantic::Shape::Vector(_) => "RmVectorVariable",
                    super::semantic::Shape::Mat4 => "RmMatrixVariable",
                };
                x.push_str(&format!(
                    "   <{tag} NAME=\"{name}\" API=\"\" ARTIST_EDITABLE=\"FALSE\" VARIABLE_SEMANTIC=\"{}\"/>\n",
                    s.name()
                ));
            }
            // RenderMonkey has no array variables: an array left to its initialiser is
            // left in the workspace too; one the manifest sets cannot travel.
            VariableKind::Array { values: None, .. } => {}
            VariableKind::Array { values: Some(_), .. } => {
                return Err(format!(
                    "variable `{}` sets a uniform array, which RenderMonkey has no variable for",
                    v.name
                ))
            }
            VariableKind::Editable(e) => {
                let range = |v: &Option<Value>| v.as_ref().map(|v| v.as_f32());
                let clamp = match (range(&e.min), range(&e.max)) {
                    (Some(lo), Some(hi)) if e.ty == ValueType::Float || e.ty == ValueType::Int => {
                        format!(" MIN=\"{lo}\" MAX=\"{hi}\" CLAMP=\"TRUE\"")
                    }
                    _ => String::new(),
                };
                let c = e.default.components();
                let indexed = |count: usize| {
                    (0..count).map(|k| format!(" VALUE_{k}=\"{}\"", c.get(k).copied().unwrap_or(0.0))).collect::<String>()
                };
                let editable = "ARTIST_EDITABLE=\"TRUE\" VARIABLE_SEMANTIC=\"\"";
                x.push_str(&match (e.ty, &e.default) {
                    (ValueType::Float, _) => format!("   <RmFloatVariable NAME=\"{name}\" API=\"\" {editable} VALUE=\"{}\"{clamp}/>\n", c[0]),
                    (ValueType::Int, _) => format!("   <RmIntegerVariable NAME=\"{name}\" API=\"\" {editable} VALUE=\"{}\"{clamp}/>\n", c[0] as i64),
                    (ValueType::Bool, Value::Bool(b)) => format!(
                        "   <RmBooleanVariable NAME=\"{name}\" API=\"\" {editable} VALUE=\"{}\"/>\n",
                        if *b { "TRUE" } else { "FALSE" }
                    ),
                    (ValueType::Color, _) => format!("   <RmColorVariable NAME=\"{name}\" API=\"\" {editable}{}/>\n", indexed(4)),
                    (ValueType::Mat2 | ValueType::Mat3 | ValueType::Mat4, _) => {
                        // Row by row, as RenderMonkey stores matrices.
                        let n = (c.len() as f64).sqrt() as usize;
                        let values: Vec<String> =
                            (0..16).map(|k| if k / 4 < n && k % 4 < n { c[(k % 4) * n + k / 4].to_string() } else { "0".into() }).collect();
                        let list: String = values.iter().enumerate().map(|(k, v)| format!(" VALUE_{k}=\"{v}\"")).collect();
                        format!("   <RmMatrixVariable NAME=\"{name}\" API=\"\" {editable}{list}/>\n")
                    }
                    _ => format!("   <RmVectorVariable NAME=\"{name}\" API=\"\" {editable}{}/>\n", indexed(4)),
                });
            }
        }
    }
    for (uniform, file) in textures {
        x.push_str(&format!(
            "   <Rm2DTextureVariable NAME=\"{}\" API=\"\" ARTIST_EDITABLE=\"FALSE\" VARIABLE_SEMANTIC=\"\" FILE_NAME=\"{}\" ORIGIN=\"0\"/>\n",
            xml(&format!("{uniform}_texture")),
            xml(file)
        ));
    }
    x.push_str("   <RmStreamMap NAME=\"Stream Mapping\" API=\"\">\n    <RmStream NAME=\"Stream\" API=\"\" STRIDE=\"56\">\n");
    for (k, (stream, usage, size)) in [
        ("rm_Vertex", 0, 12),
        ("rm_Normal", 3, 12),
        ("rm_TexCoord0", 5, 8),
        ("rm_Tangent", 6, 12),
        ("rm_Binormal", 7, 12),
    ]
    .iter()
    .enumerate()
    {
        x.push_str(&format!(
            "     <RmStreamChannel NAME=\"Channel_{k}\" API=\"\" DATA_SIZE=\"{size}\" DATA_TYPE=\"2\" REGISTER=\"0\" USAGE=\"{usage}\" USAGE_INDEX=\"0\" ATTRIBUTE_NAME=\"{stream}\"/>\n"
        ));
    }
    x.push_str("    </RmStream>\n   </RmStreamMap>\n");
    x.push_str(&format!(
        "   <RmModelData NAME=\"Model\" API=\"\" FILE_NAME=\"{}\" ORIENTATION=\"0\"/>\n",
        xml(&model_file(&effect.model))
    ));
    if let Some([yaw, pitch]) = effect.camera {
        // The direction, at RenderMonkey's usual 200 units from the origin.
        let (y, p) = (yaw.to_radians(), pitch.to_radians());
        let eye = glam::Vec3::new(p.cos() * y.sin(), p.sin(), p.cos() * y.cos()) * 200.0;
        x.push_str(&format!(
            "   <RmCamera NAME=\"Camera\" API=\"\" CAMERA_POSITION_X=\"{}\" CAMERA_POSITION_Y=\"{}\" CAMERA_POSITION_Z=\"{}\" LOOK_AT_VECTOR_X=\"0\" LOOK_AT_VECTOR_Y=\"0\" LOOK_AT_VECTOR_Z=\"0\" UP_VECTOR_X=\"0\" UP_VECTOR_Y=\"1\" UP_VECTOR_Z=\"0\" FOV=\"45\" NEAR_CLIP_PLANE=\"1\" FAR_CLIP_PLANE=\"1000\"/>\n",
            eye.x, eye.y, eye.z
        ));
    }
    for (k, pass) in effect.passes.iter().enumerate() {
        x.push_str(&format!(
            "   <RmGLPass NAME=\"{}\" API=\"OpenGL\" PASS_INDEX=\"{k}\" ENABLED=\"TRUE\">\n",
            xml(&pass.name)
        ));
        x.push_str("    <RmModelReference NAME=\"Model\" API=\"\"/>\n    <RmStreamMapReference NAME=\"Stream Mapping\" API=\"\"/>\n");
        if effect.camera.is_some() {
            x.push_str("    <RmCameraReference NAME=\"Camera\" API=\"\"/>\n");
        }
        // The render states, as RenderMonkey (and [`read`]) reads them.
        x.push_str(&format!("    {}\n", states::write_render_states(&pass.states)));
        for (source, fragment) in [(&pass.vertex, false), (&pass.fragment, true)] {
            if source.text.contains("]]>") {
                return Err(format!("{}: holds `]]>`, which a CDATA section cannot", source.path.display()));
            }
            x.push_str(&format!(
                "    <RmGLShader NAME=\"{}\" API=\"OpenGL\" PIXEL_SHADER=\"{}\"><RmShaderCode TYPE=\"TEXT\"><![CDATA[{}]]></RmShaderCode></RmGLShader>\n",
                if fragment { "Fragment Program" } else { "Vertex Program" },
                if fragment { "TRUE" } else { "FALSE" },
                source.text
            ));
        }
        for binding in &pass.textures {
            x.push_str(&format!(
                "    <RmTextureObject NAME=\"{}\" API=\"OpenGL\" STATE_INDEX=\"0\"><RmTextureReference NAME=\"{}\" API=\"\"/>{}</RmTextureObject>\n",
                xml(&binding.uniform),
                xml(&format!("{}_texture", binding.uniform)),
                states::write_sampler_states(&binding.sampler)
            ));
        }
        x.push_str("   </RmGLPass>\n");
    }
    x.push_str("  </RmOpenGLEffect>\n </RmEffectGroup>\n </RmEffectWorkspace>\n</RENDER_MONKEY>\n");
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_declarations_are_found_with_their_types() {
        let src = "uniform vec3 a, b;\n// uniform float commented;\nuniform mediump float c = 1.0;\n/* uniform int no; */\nuniform sampler2D tex;\nuniform mat4 m[2];\n#define X\nuniform bool flag;";
        let u = uniforms(src);
        let names: Vec<(&str, &str)> = u.iter().map(|u| (u.ty.as_str(), u.name.as_str())).collect();
        assert_eq!(
            names,
            [
                ("vec3", "a"),
                ("vec3", "b"),
                ("float", "c"),
                ("sampler2D", "tex"),
                ("mat4", "m"),
                ("bool", "flag")
            ]
        );
        assert_eq!(u[4].array, Some(2));
    }

    #[test]
    fn the_saved_camera_gives_the_direction_the_render_camera_looks_from() {
        let xml = r#"<RmEffectWorkspace><RmCamera NAME="Camera" CAMERA_POSITION_X="66.575729" CAMERA_POSITION_Y="-7.957662" CAMERA_POSITION_Z="188.425705" LOOK_AT_VECTOR_X="0" LOOK_AT_VECTOR_Y="0" LOOK_AT_VECTOR_Z="0"/><RmOpenGLEffect><RmGLPass><RmCameraReference NAME="Camera"/></RmGLPass></RmOpenGLEffect></RmEffectWorkspace>"#;
        let doc = roxmltree::Document::parse(xml).unwrap();
        let effect = doc.descendants().find(|n| n.has_tag_name("RmOpenGLEffect")).unwrap();
        let [yaw, pitch] = camera_direction(effect).unwrap();
        let camera = crate::render::Camera { yaw, pitch, ..Default::default() };
        let want = glam::Vec3::new(66.575_73, -7.957_662, 188.425_7).normalize();
        assert!(camera.eye().normalize().distance(want) < 0.003, "{yaw} {pitch}: {}", camera.eye());
        // No reference and two cameras: none is guessed.
        let two = xml.replace("<RmGLPass><RmCameraReference NAME=\"Camera\"/></RmGLPass>", "").replace("</RmOpenGLEffect>", "</RmOpenGLEffect><RmCamera NAME=\"Other\" CAMERA_POSITION_X=\"1\" CAMERA_POSITION_Y=\"0\" CAMERA_POSITION_Z=\"0\"/>");
        let doc = roxmltree::Document::parse(&two).unwrap();
        let effect = doc.descendants().find(|n| n.has_tag_name("RmOpenGLEffect")).unwrap();
        assert_eq!(camera_direction(effect), None);
    }

    #[test]
    fn names_become_folder_names_and_models_map_to_builtins() {
        assert_eq!(sanitize("Effect Group 1.Position"), "effect_group_1_position");
        assert_eq!(sanitize("  "), "effect");
        let mut w = Vec::new();
        assert_eq!(model_for("..\\Models\\Teapot.3ds", Path::new("."), &mut w), "teapot");
        assert_eq!(model_for("ScreenAlignedQuad.3ds", Path::new("."), &mut w), "plane");
        assert_eq!(model_for("TexturedCube.3ds", Path::new("."), &mut w), "cube");
        assert!(w.is_empty());
        assert_eq!(model_for("Elephant.3ds", Path::new("."), &mut w), "sphere");
        assert!(w[0].contains("Elephant.3ds"));
        assert_eq!(
            split_arg("a/b.rfx:My Effect"),
            Some((PathBuf::from("a/b.rfx"), Some("My Effect".into())))
        );
        assert_eq!(split_arg("x.RFX"), Some((PathBuf::from("x.RFX"), None)));
        assert_eq!(split_arg("relief"), None);
    }
}
