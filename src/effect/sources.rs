//! Texture sources: what a `[textures.NAME]` table of a manifest may name, in one place.
//! [`SOURCES`] lists them (as `relieflab list` shows them), [`TextureSource::parse`] reads a
//! table's source keys, [`TextureSource::describe`] says what one is; the renderer makes the
//! texels of each in `render/textures.rs`. A new source is a variant here, a row of
//! [`SOURCES`], an arm of `parse` and `describe`, and an arm in `render/textures.rs`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::value::toml_number;
use super::{ValueType, Variable, VariableKind};

#[derive(Debug, Clone, PartialEq)]
pub enum TextureSource {
    /// The material's `color.png`.
    Color,
    /// The material's `height.png` (greyscale in RGB, height in alpha).
    Height,
    /// The material's depth map, `1 − h` in every channel (what POM and LearnOpenGL-style
    /// shaders sample).
    Depth,
    /// Baked from the material's height map by the baker of that name (`normal`: the
    /// normal map of eq. 4.1.1 packed by eq. 4.1.2, depth `1 − h` in alpha, §5.1), with
    /// the parameters the manifest gives (the others take the baker's defaults).
    /// `model`: a model baker's input (a built-in name or an OBJ path) instead of the
    /// material's height map (`dual_depth`, §6.1.4.1).
    Baked { baker: String, params: Vec<(String, Param)>, model: Option<String> },
    /// The material pre-warped on the CPU for the current camera, every frame (relief
    /// texture mapping, §6.1.1, `render::prewarp`): its colour, its normal map, or the
    /// source (u, v, depth) each pre-warped texel came from; `depth_scale` as for bakes.
    PreWarp { layer: WarpLayer, depth_scale: Param },
    /// An image file, relative to the effect's folder.
    File(PathBuf),
    /// A cube map from an image file: six faces side by side (+X −X +Y −Y +Z −Z, a 6:1
    /// strip), or one image on every face.
    CubeFile(PathBuf),
    /// The texture a render target of the effect holds (drawn by an earlier pass).
    Target(String),
    /// A 32³ 3D texture of smooth value noise, generated (a stand-in for a workspace's
    /// missing volume texture).
    Noise3D,
    /// RGBA32F texels made by the program (top row first), such as the bench's reference
    /// hits; uploaded each time, never cached.
    Floats { width: u32, height: u32, data: std::sync::Arc<Vec<f32>> },
}

/// Which pre-warped image a texture receives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WarpLayer {
    Color,
    Normal,
    /// RGBA32F: (u_s, v_s, depth, 1) of the source texel, −1 where nothing landed.
    Source,
}

impl WarpLayer {
    pub const NAMES: [&'static str; 3] = ["color", "normal", "source"];

    pub fn parse(name: &str) -> Option<WarpLayer> {
        match name {
            "color" => Some(WarpLayer::Color),
            "normal" => Some(WarpLayer::Normal),
            "source" => Some(WarpLayer::Source),
            _ => None,
        }
    }
}

/// A bake parameter: a literal, or the current value of a variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Param {
    Value(f32),
    Variable(String),
}

/// One kind of texture source, as a manifest spells it.
#[derive(Debug, Clone, Copy)]
pub struct SourceSpec {
    /// The manifest's keys for it, e.g. `map = "prewarp", layer, depth_scale`.
    pub spelling: &'static str,
    /// What the texels are.
    pub doc: &'static str,
}

/// Every kind of texture source a manifest can name.
pub const SOURCES: &[SourceSpec] = &[
    SourceSpec { spelling: "map = \"color\"", doc: "the material's color.png" },
    SourceSpec { spelling: "map = \"height\"", doc: "the material's height.png (height in every channel)" },
    SourceSpec { spelling: "map = \"depth\"", doc: "the material's depth, 1 - height, in every channel" },
    SourceSpec {
        spelling: "map = \"<baker>\", [model], parameters",
        doc: "baked by a baker (`relieflab list bakers`) from the height map, or from a model",
    },
    SourceSpec {
        spelling: "map = \"prewarp\", layer, depth_scale",
        doc: "the material pre-warped on the CPU for the camera each frame (relief texture mapping, 6.1.1)",
    },
    SourceSpec { spelling: "file = \"x.png\"", doc: "an image file beside the manifest" },
    SourceSpec {
        spelling: "file = \"x.png\", kind = \"cube\"",
        doc: "a cube map: six faces side by side (+X -X +Y -Y +Z -Z), or one image on every face",
    },
    SourceSpec {
        spelling: "target = \"NAME\"",
        doc: "a render target of the effect, drawn by an earlier pass",
    },
    SourceSpec { spelling: "map = \"noise3d\"", doc: "a 32^3 3D texture of smooth value noise, generated" },
];

/// A texture table's source keys, as the manifest gives them.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
pub struct SourceKeys {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layer: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
}

impl TextureSource {
    /// The source `keys` name, with the bake parameters `params` (every other key of the
    /// table), checked against the effect's `variables`; paths are relative to `dir`.
    pub fn parse(
        keys: &SourceKeys,
        params: &indexmap::IndexMap<String, toml::Value>,
        variables: &[Variable],
        dir: &Path,
    ) -> Result<TextureSource, String> {
        let source = match (keys.map.as_deref(), &keys.file) {
            _ if keys.target.is_some() => {
                if keys.map.is_some() || keys.file.is_some() {
                    return Err("give `target` alone: a render target's texture has no map or file".into());
                }
                TextureSource::Target(keys.target.clone().expect("checked"))
            }
            (Some(_), Some(_)) => return Err("give either `map` or `file`, not both".into()),
            (None, Some(file)) => match keys.kind.as_deref() {
                None | Some("2d") => TextureSource::File(dir.join(file)),
                Some("cube") => TextureSource::CubeFile(dir.join(file)),
                Some(k) => {
                    return Err(format!(
                        "kind = \"{k}\": a file is a 2d texture or a cube map (kind = \"cube\")"
                    ))
                }
            },
            (Some("noise3d"), None) => TextureSource::Noise3D,
            (Some("color"), None) => TextureSource::Color,
            (Some("height"), None) => TextureSource::Height,
            (Some("depth"), None) => TextureSource::Depth,
            (Some("prewarp"), None) => {
                let layer = keys
                    .layer
                    .as_deref()
                    .ok_or("map = \"prewarp\" needs `layer` (color, normal or source)")?;
                let layer = WarpLayer::parse(layer).ok_or_else(|| {
                    format!("layer = \"{layer}\": layers are {}", WarpLayer::NAMES.join(", "))
                })?;
                let depth_scale = match params.get("depth_scale") {
                    Some(v) => bake_param("depth_scale", v, variables)?,
                    None => {
                        return Err(
                            "map = \"prewarp\" needs `depth_scale` (a number or a float variable)".into()
                        )
                    }
                };
                if let Some(key) = params.keys().find(|k| *k != "depth_scale") {
                    return Err(format!("unknown key `{key}`: a pre-warped map takes layer and depth_scale"));
                }
                TextureSource::PreWarp { layer, depth_scale }
            }
            // Any other map is a baker's (checked against the bakers when the effect is
            // prepared, where `relieflab list` reports it).
            (Some(baker), None) => {
                let params = params
                    .iter()
                    .map(|(key, v)| bake_param(key, v, variables).map(|p| (key.clone(), p)))
                    .collect::<Result<Vec<_>, String>>()?;
                // A model baker's model: a built-in name, or an OBJ beside the manifest.
                let model = keys.model.as_ref().map(|m| {
                    let beside = dir.join(m);
                    if crate::files::is_file(&beside) {
                        beside.to_string_lossy().into_owned()
                    } else {
                        m.clone()
                    }
                });
                TextureSource::Baked { baker: baker.to_owned(), params, model }
            }
            (None, None) => {
                return Err("needs `map` (color, height, depth, or a baker: normal, …) or `file`".into())
            }
        };
        if keys.kind.is_some() && keys.file.is_none() {
            return Err("`kind` belongs to texture files (file = \"…\", kind = \"cube\")".into());
        }
        if keys.layer.is_some() && !matches!(source, TextureSource::PreWarp { .. }) {
            return Err("`layer` belongs to pre-warped maps (map = \"prewarp\")".into());
        }
        if keys.model.is_some() && !matches!(source, TextureSource::Baked { .. }) {
            return Err("`model` belongs to maps baked from a model (map = \"dual_depth\")".into());
        }
        let takes_params = matches!(source, TextureSource::Baked { .. } | TextureSource::PreWarp { .. });
        if let (false, Some(key)) = (takes_params, params.keys().next()) {
            return Err(format!(
                "unknown key `{key}`: a {} takes map/file, filter, wrap and anisotropy; parameters such as \
                 depth_scale belong to baked maps (map = \"normal\")",
                if keys.file.is_some() { "file" } else { "material map" }
            ));
        }
        Ok(source)
    }

    /// What the texels are, in a line (`relieflab list`).
    pub fn describe(&self) -> String {
        match self {
            TextureSource::Color => "material color.png".to_owned(),
            TextureSource::Height => "material height.png".to_owned(),
            TextureSource::Depth => "material depth, 1 - height.png".to_owned(),
            TextureSource::Baked { baker, params, model } => {
                let params: Vec<String> = params
                    .iter()
                    .map(|(k, p)| match p {
                        Param::Value(v) => format!("{k} {v}"),
                        Param::Variable(v) => format!("{k} = `{v}`"),
                    })
                    .collect();
                let params =
                    if params.is_empty() { String::new() } else { format!(" ({})", params.join(", ")) };
                let from = match model {
                    Some(m) => format!("model {m}"),
                    None => "height.png".to_owned(),
                };
                format!("baked by `{baker}` from {from}{params}")
            }
            TextureSource::PreWarp { layer, .. } => {
                format!("the material's {layer:?} pre-warped for the camera each frame (§6.1.1)")
                    .to_lowercase()
            }
            TextureSource::File(path) => path.display().to_string(),
            TextureSource::CubeFile(path) => format!("cube map from {}", path.display()),
            TextureSource::Noise3D => "3D value noise, generated".to_owned(),
            TextureSource::Target(t) => format!("render target `{t}`, drawn by an earlier pass"),
            TextureSource::Floats { width, height, .. } => {
                format!("{width}x{height} floats made by the program")
            }
        }
    }
}

/// A bake parameter: a finite number, or the name of a float variable whose current value
/// it takes.
fn bake_param(key: &str, v: &toml::Value, variables: &[Variable]) -> Result<Param, String> {
    match v {
        toml::Value::Float(_) | toml::Value::Integer(_) => {
            Ok(Param::Value(toml_number(v).map_err(|e| format!("{key}: {e}"))?))
        }
        toml::Value::String(var) => {
            let ok = variables.iter().any(|v| {
                &v.name == var && matches!(&v.kind, VariableKind::Editable(e) if e.ty == ValueType::Float)
            });
            if !ok {
                return Err(format!("{key} = \"{var}\" names no float variable of this technique"));
            }
            Ok(Param::Variable(var.clone()))
        }
        v => Err(format!("{key}: expected a number or a variable name, found {v}")),
    }
}
