//! Meshes, images and materials, the bakers that derive maps from a height map, and the
//! procedural media the project ships. Knows nothing about OpenGL.

pub mod bake;
pub mod image_io;
pub mod material;
pub mod mesh;
pub mod procedural;
pub mod shapes;
mod teapot;

pub use material::{HeightMap, Material};
pub use mesh::Mesh;

use std::path::{Path, PathBuf};

/// A problem with an input file: always names the file.
#[derive(Debug, thiserror::Error)]
pub enum AssetError {
    #[error("{}: {message}", path.display())]
    File { path: PathBuf, message: String },
    #[error("unknown {kind} `{name}`; built-in {kind}s are: {}", known.join(", "))]
    Unknown { kind: &'static str, name: String, known: Vec<String> },
}

impl AssetError {
    pub fn file(path: &Path, message: impl Into<String>) -> Self {
        AssetError::File { path: path.to_owned(), message: message.into() }
    }
}

/// The project's root: where `glsl/` and `media/` live. `RELIEFLAB_ROOT` overrides the
/// checkout this binary was built from.
pub fn root() -> PathBuf {
    std::env::var_os("RELIEFLAB_ROOT")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")))
}

pub fn media_dir() -> PathBuf {
    root().join("media")
}

/// Loads a built-in model by name, or an OBJ by path.
pub fn resolve_model(name_or_path: &str) -> Result<Mesh, AssetError> {
    if shapes::BUILTIN.contains(&name_or_path) {
        return Mesh::load_obj(&media_dir().join("models").join(format!("{name_or_path}.obj")));
    }
    let path = Path::new(name_or_path);
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")) || path.exists() {
        return Mesh::load_obj(path);
    }
    Err(AssetError::Unknown {
        kind: "model",
        name: name_or_path.to_owned(),
        known: shapes::BUILTIN.iter().map(|s| s.to_string()).collect(),
    })
}
