//! A material is a folder holding `color.png` and `height.png` (0 = lowest, 1 = highest).
//! Built-in materials live in `media/materials/<name>/`; any other folder works too.

use std::path::{Path, PathBuf};

use image::RgbaImage;

use super::{image_io, media_dir, root_dir, AssetError};
use crate::files::Named;

/// A height field, top image row first, values in [0, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct HeightMap {
    /// Texels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// `width × height` heights, row by row.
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

/// A material: a colour texture and a height field, from a folder holding `color.png` and
/// `height.png` (a built-in under `media/materials/`, or the user's).
#[derive(Debug, Clone)]
pub struct Material {
    /// The folder's name (a built-in's name).
    pub name: String,
    /// The folder it was read from.
    pub dir: PathBuf,
    /// `color.png`.
    pub color: RgbaImage,
    /// `height.png`, 0 low and 1 high.
    pub height: HeightMap,
    /// Things worth telling the user that do not stop rendering (the program prints them).
    pub warnings: Vec<String>,
    /// BLAKE3 of the texels: the renderer's texture cache keys on it, so a material whose
    /// files changed on disk and were loaded again is uploaded again.
    pub revision: blake3::Hash,
}

impl Material {
    /// A material made by the program (a figure's, a test's): `dir` only names it.
    pub fn from_maps(name: &str, dir: &Path, color: RgbaImage, height: HeightMap) -> Material {
        let mut hasher = blake3::Hasher::new();
        hasher.update(&color.width().to_le_bytes()).update(&color.height().to_le_bytes());
        hasher.update(color.as_raw());
        hasher.update(&height.width.to_le_bytes()).update(&height.height.to_le_bytes());
        for h in &height.data {
            hasher.update(&h.to_bits().to_le_bytes());
        }
        let revision = hasher.finalize();
        Material { name: name.to_owned(), dir: dir.to_owned(), color, height, warnings: Vec::new(), revision }
    }

    /// The files a material is loaded from.
    pub fn files(&self) -> [PathBuf; 2] {
        [self.dir.join("color.png"), self.dir.join("height.png")]
    }

    /// Loads `dir/color.png` and `dir/height.png`.
    pub fn load(dir: &Path) -> Result<Material, AssetError> {
        if !crate::files::is_dir(dir) {
            return Err(AssetError::file(
                dir,
                "is a file, not a material folder (a folder holding color.png and height.png)",
            ));
        }
        let color = image_io::load_rgba(&dir.join("color.png"))?;
        let height = image_io::load_height(&dir.join("height.png"))?;
        // `.` and `./` have no name of their own: use the real folder's.
        let real = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_owned());
        let name = real.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "/".into());
        let mut warnings = Vec::new();
        if color.dimensions() != (height.width, height.height) {
            warnings.push(format!(
                "{}: color.png is {}x{} but height.png is {}x{}; each is stretched over the same \
                 texture tile (0..1 in u and v), so they line up only where their proportions match",
                dir.display(),
                color.width(),
                color.height(),
                height.width,
                height.height
            ));
        }
        let mut material = Material::from_maps(&name, dir, color, height);
        material.warnings = warnings;
        Ok(material)
    }

    /// A folder path (relative to the working folder) or a built-in name (`bricks`).
    pub fn resolve(arg: &str) -> Result<Material, AssetError> {
        Material::resolve_in(arg, Path::new(""))
    }

    /// For the tools that need only a height field (`bake`, `bench bake`, `bench scale`): a
    /// height-map image (any greyscale or colour image; its colour a plain grey), a
    /// material folder or a built-in material's name — paths first. An image's material is
    /// named by its file name, as a folder's by the folder's. With it, what it is, for
    /// messages: the image's path, or "material NAME".
    pub fn resolve_field(arg: &str) -> Result<(Material, String), AssetError> {
        if let Ok(Named::Path(path)) = crate::files::lookup(arg, Path::new("")) {
            if path.is_file() {
                let height = image_io::load_height(&path)?;
                let color =
                    RgbaImage::from_pixel(height.width, height.height, image::Rgba([160, 160, 160, 255]));
                let dir = path.parent().map(Path::to_owned).unwrap_or_default();
                let name =
                    path.file_name().map_or_else(|| arg.to_owned(), |f| f.to_string_lossy().into_owned());
                return Ok((Material::from_maps(&name, &dir, color, height), path.display().to_string()));
            }
        }
        let material = Material::resolve(arg)?;
        let what = format!("material {}", material.name);
        Ok((material, what))
    }

    /// A folder path (relative to `base`) or a built-in name: paths first, see
    /// [`crate::files::lookup`].
    pub fn resolve_in(arg: &str, base: &Path) -> Result<Material, AssetError> {
        let unknown = |reason: String| AssetError::Unknown {
            kind: "material",
            name: arg.to_owned(),
            reason,
            known: builtin_names(),
        };
        match crate::files::lookup(arg, base).map_err(unknown)? {
            Named::Path(path) => Material::load(&path),
            Named::Name(name) => {
                let builtin = root_dir("media")?.join("materials").join(name);
                if crate::files::is_dir(&builtin) {
                    return Material::load(&builtin);
                }
                Err(unknown("no such folder, and no built-in material of that name".into()))
            }
        }
    }
}
/// The folders under `media/materials/`, sorted.
pub fn builtin_names() -> Vec<String> {
    let mut names: Vec<String> = crate::files::list_dir(&media_dir().join("materials"))
        .into_iter()
        .flatten()
        .filter(|p| crate::files::is_dir(p))
        .filter_map(|p| Some(p.file_name()?.to_string_lossy().into_owned()))
        .collect();
    names.sort();
    names
}
