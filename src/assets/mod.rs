//! Meshes, images and materials, the bakers that derive maps from a height map, and the
//! procedural media the project ships. Knows nothing about OpenGL.

pub mod bakers;
pub mod dds;
pub mod depth_field;
pub mod image_io;
pub mod material;
pub mod mesh;
pub mod procedural;
pub mod shapes;
mod teapot;
pub mod three_ds;

pub use depth_field::DepthField;
pub use material::{HeightMap, Material};
pub use mesh::Mesh;

use std::path::{Path, PathBuf};

use crate::files::Named;

/// A problem with an input file: always names the file.
#[derive(Debug, thiserror::Error)]
pub enum AssetError {
    #[error("{}: {message}", path.display())]
    File { path: PathBuf, message: String },
    #[error(
        "unknown {kind} `{name}`: {reason}{}; built-in {kind}s are: {}",
        crate::files::did_you_mean(name, &known.iter().map(String::as_str).collect::<Vec<_>>()),
        known.join(", ")
    )]
    Unknown { kind: &'static str, name: String, reason: String, known: Vec<String> },
}

impl From<crate::files::OutputError> for AssetError {
    fn from(e: crate::files::OutputError) -> Self {
        AssetError::File { path: e.path, message: e.message }
    }
}

impl AssetError {
    pub fn file(path: &Path, message: impl Into<String>) -> Self {
        AssetError::File { path: path.to_owned(), message: message.into() }
    }
}

/// The project's root: where `glsl/` and `media/` live. `RELIEFLAB_ROOT` overrides the
/// checkout this binary was built from. In the browser (wasm32) it is the empty path: the
/// built-in tree ([`crate::files::embedded`]) lies there, and messages name
/// `glsl/relief/relief.frag`, not the folder the page was built in.
pub fn root() -> PathBuf {
    if cfg!(target_arch = "wasm32") {
        return PathBuf::new();
    }
    std::env::var_os("RELIEFLAB_ROOT")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")))
}

/// `root()/sub` (`glsl`, `media`), or an error naming the root, where it came from and
/// what it lacks.
pub fn root_dir(sub: &str) -> Result<PathBuf, AssetError> {
    let root = root();
    let dir = root.join(sub);
    if crate::files::is_dir(&dir) {
        return Ok(dir);
    }
    let origin = match std::env::var_os("RELIEFLAB_ROOT") {
        Some(_) => "RELIEFLAB_ROOT points here",
        None => "it is the checkout this program was built from",
    };
    Err(AssetError::file(
        &root,
        format!(
            "holds no {sub}/ folder ({origin}); set RELIEFLAB_ROOT to a relieflab \
             checkout, one with glsl/ and media/"
        ),
    ))
}

pub fn media_dir() -> PathBuf {
    root().join("media")
}

/// Loads a built-in model by name, or an OBJ by path relative to the working folder.
pub fn resolve_model(arg: &str) -> Result<Mesh, AssetError> {
    resolve_model_in(arg, Path::new(""))
}

/// Loads a built-in model by name, or an OBJ by path (paths first, see
/// [`crate::files::lookup`]); `base` is the folder relative paths start from.
pub fn resolve_model_in(arg: &str, base: &Path) -> Result<Mesh, AssetError> {
    let unknown = |reason: String| AssetError::Unknown {
        kind: "model",
        name: arg.to_owned(),
        reason,
        known: shapes::BUILTIN.iter().map(|s| s.to_string()).collect(),
    };
    match crate::files::lookup(arg, base).map_err(unknown)? {
        Named::Path(path) if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("3ds")) => {
            three_ds::load(&path)
        }
        Named::Path(path) => Mesh::load_obj(&path),
        Named::Name(name) if shapes::BUILTIN.contains(&name) => {
            Mesh::load_obj(&root_dir("media")?.join("models").join(format!("{name}.obj")))
        }
        Named::Name(_) => Err(unknown("no such file, and no built-in model of that name".into())),
    }
}
