//! Reading and writing images, with errors that name the file.

use std::path::Path;

use image::{ImageBuffer, Luma, RgbaImage};

use super::{AssetError, HeightMap};

pub fn load_rgba(path: &Path) -> Result<RgbaImage, AssetError> {
    let img = image::open(path).map_err(|e| AssetError::file(path, format!("cannot read image: {e}")))?;
    Ok(img.to_rgba8())
}

/// Loads a height map from any greyscale or colour image (luminance), 0 = lowest.
pub fn load_height(path: &Path) -> Result<HeightMap, AssetError> {
    let img = image::open(path).map_err(|e| AssetError::file(path, format!("cannot read image: {e}")))?;
    let luma = img.to_luma32f();
    Ok(HeightMap { width: luma.width(), height: luma.height(), data: luma.into_raw() })
}

pub fn save_rgba(path: &Path, img: &RgbaImage) -> Result<(), AssetError> {
    ensure_parent(path)?;
    img.save(path).map_err(|e| AssetError::file(path, format!("cannot write PNG: {e}")))
}

/// Writes a height map as a 16-bit greyscale PNG.
pub fn save_height(path: &Path, height: &HeightMap) -> Result<(), AssetError> {
    ensure_parent(path)?;
    height.to_luma16().save(path).map_err(|e| AssetError::file(path, format!("cannot write PNG: {e}")))
}

pub fn ensure_parent(path: &Path) -> Result<(), AssetError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| AssetError::file(dir, format!("cannot create folder: {e}")))?;
    }
    Ok(())
}

impl HeightMap {
    pub fn to_luma16(&self) -> ImageBuffer<Luma<u16>, Vec<u16>> {
        let data = self.data.iter().map(|h| (h.clamp(0.0, 1.0) * 65535.0).round() as u16).collect();
        ImageBuffer::from_raw(self.width, self.height, data).expect("size matches")
    }
}
