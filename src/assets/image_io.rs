//! Reading and writing images, with errors that name the file.

use std::path::Path;

use image::{DynamicImage, ImageBuffer, ImageFormat, Luma, RgbaImage};

use super::{AssetError, HeightMap};
use crate::files;

/// The image formats relieflab reads, recognised by their bytes (a JPEG named `.png`
/// still loads); TGA, which has no signature, by its extension.
pub const READABLE: &str = "PNG, JPEG, BMP, TGA";

/// Opens an image, with an error that names the file and says what it is.
pub fn open(path: &Path) -> Result<DynamicImage, AssetError> {
    let fail = |m: String| AssetError::file(path, m);
    if files::is_dir(path) {
        return Err(fail("is a folder, not an image".into()));
    }
    let bytes = crate::files::read_bounded(path, crate::files::MAX_BINARY_BYTES)
        .map_err(|e| fail(format!("cannot read image: {e}")))?;
    decode(path, &bytes)
}

/// Decodes the bytes of an image that `path` names (a file read, a file dropped on the
/// browser's page), with an error that names it and says what it is.
pub fn decode(path: &Path, bytes: &[u8]) -> Result<DynamicImage, AssetError> {
    let fail = |m: String| AssetError::file(path, m);
    if bytes.is_empty() {
        return Err(fail("cannot read image: the file is empty".into()));
    }
    let named = ImageFormat::from_path(path).ok();
    // Only TGA has no signature to know it by; any other name is just a name.
    let format = image::guess_format(bytes).ok().or(named.filter(|f| *f == ImageFormat::Tga));
    // The formats a material may be in (the GIF decoder is built for nothing but the
    // animations relieflab writes).
    let textures = [ImageFormat::Png, ImageFormat::Jpeg, ImageFormat::Bmp, ImageFormat::Tga];
    let Some(format) = format.filter(|f| f.reading_enabled() && textures.contains(f)) else {
        let what = match format {
            Some(f) => format!("a {f:?} image"),
            None => match named {
                Some(n) => format!(
                    "not an image format relieflab knows (named like a {n:?}, but its bytes are not one)"
                ),
                None => "not an image format relieflab knows".to_owned(),
            },
        };
        return Err(fail(format!("cannot read image: it is {what}; relieflab reads {READABLE}")));
    };
    image::load_from_memory_with_format(bytes, format).map_err(|e| match e {
        image::ImageError::Limits(l) => {
            fail(format!("cannot read image: {format:?} too large to load ({l})"))
        }
        e => fail(format!("cannot read image: not a valid {format:?} file ({e})")),
    })
}

pub fn load_rgba(path: &Path) -> Result<RgbaImage, AssetError> {
    Ok(open(path)?.to_rgba8())
}

/// The six faces (+X −X +Y −Y +Z −Z) of a cube map stored as one image: a 6:1 strip of
/// faces, or any other image as the one face on every side (its square corner).
pub fn cube_faces(path: &Path) -> Result<Vec<RgbaImage>, AssetError> {
    let image = load_rgba(path)?;
    let (w, h) = image.dimensions();
    Ok(if w == 6 * h {
        (0..6).map(|k| image::imageops::crop_imm(&image, k * h, 0, h, h).to_image()).collect()
    } else {
        let side = w.min(h);
        vec![image::imageops::crop_imm(&image, 0, 0, side, side).to_image(); 6]
    })
}

/// Loads a height map from any greyscale or colour image (luminance), 0 = lowest.
pub fn load_height(path: &Path) -> Result<HeightMap, AssetError> {
    Ok(height_of(&open(path)?))
}

/// An image's luminance as a height map, 0 = lowest.
pub fn height_of(image: &DynamicImage) -> HeightMap {
    let luma = image.to_luma32f();
    HeightMap { width: luma.width(), height: luma.height(), data: luma.into_raw() }
}

pub fn save_rgba(path: &Path, img: &RgbaImage) -> Result<(), AssetError> {
    files::write_png(path, img).map_err(AssetError::from)
}

/// Writes a height map as a 16-bit greyscale PNG.
pub fn save_height(path: &Path, height: &HeightMap) -> Result<(), AssetError> {
    let luma = height.to_luma16();
    let raw: Vec<u8> = luma.as_raw().iter().flat_map(|v| v.to_ne_bytes()).collect();
    let bytes = files::png_bytes(&raw, height.width, height.height, image::ExtendedColorType::L16)?;
    files::Output::check(path, &[files::Format::Png])?.write(&bytes)?;
    Ok(())
}

impl HeightMap {
    pub fn to_luma16(&self) -> ImageBuffer<Luma<u16>, Vec<u16>> {
        let data = self.data.iter().map(|h| (h.clamp(0.0, 1.0) * 65535.0).round() as u16).collect();
        ImageBuffer::from_raw(self.width, self.height, data).expect("size matches")
    }
}
