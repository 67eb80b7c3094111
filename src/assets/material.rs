//! A material is a folder holding `color.png` and `height.png` (0 = lowest, 1 = highest).
//! Built-in materials live in `media/materials/<name>/`; any other folder works too.

use std::path::{Path, PathBuf};

use image::RgbaImage;

use super::{image_io, media_dir, AssetError};

/// A height field, top image row first, values in [0, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct HeightMap {
    pub width: u32,
    pub height: u32,
    pub data: Vec<f32>,
}

impl HeightMap {
    /// Height at column `x`, image row `row`, wrapping around (materials tile).
    pub fn at_wrapped(&self, x: i64, row: i64) -> f32 {
        let x = x.rem_euclid(self.width as i64) as usize;
        let row = row.rem_euclid(self.height as i64) as usize;
        self.data[row * self.width as usize + x]
    }
}

#[derive(Debug, Clone)]
pub struct Material {
    pub name: String,
    pub dir: PathBuf,
    pub color: RgbaImage,
    pub height: HeightMap,
}

impl Material {
    /// Loads `dir/color.png` and `dir/height.png`.
    pub fn load(dir: &Path) -> Result<Material, AssetError> {
        if !dir.is_dir() {
            return Err(AssetError::file(
                dir,
                "is not a material folder (expected color.png and height.png in it)",
            ));
        }
        let color = image_io::load_rgba(&dir.join("color.png"))?;
        let height = image_io::load_height(&dir.join("height.png"))?;
        let name = dir.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        Ok(Material { name, dir: dir.to_owned(), color, height })
    }

    /// A built-in name (`bricks`) or a path to a folder of the user's own.
    pub fn resolve(name_or_path: &str) -> Result<Material, AssetError> {
        let builtin = media_dir().join("materials").join(name_or_path);
        if !name_or_path.contains(['/', '\\']) && builtin.is_dir() {
            return Material::load(&builtin);
        }
        let path = Path::new(name_or_path);
        if path.is_dir() {
            return Material::load(path);
        }
        Err(AssetError::Unknown { kind: "material", name: name_or_path.to_owned(), known: builtin_names() })
    }
}

/// The folders under `media/materials/`, sorted.
pub fn builtin_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(media_dir().join("materials"))
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().is_dir())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}
