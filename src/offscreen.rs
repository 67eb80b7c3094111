//! Offscreen programs: render one picture, and the main job's contact sheet.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use image::{Rgba, RgbaImage};

use crate::assets::{self, Material};
use crate::effect::{manifest, Effect};
use crate::gl;
use crate::render::{Renderer, Scene, Values, View};

pub fn glsl_dir() -> PathBuf {
    assets::root().join("glsl")
}

/// What one picture is: technique, material, model, scene, variable overrides, size.
pub struct Shot<'a> {
    pub effect: &'a Effect,
    pub material: &'a Material,
    pub model: &'a assets::Mesh,
    pub scene: Scene,
    pub values: Values,
    pub size: u32,
}

pub fn render(renderer: &mut Renderer, shot: &Shot) -> Result<RgbaImage> {
    Ok(renderer.render_image(
        shot.effect,
        shot.material,
        shot.model,
        &shot.scene,
        &shot.values,
        (shot.size, shot.size),
    )?)
}

/// The main job: every technique on its default material and model from the three view
/// presets, into `out/<technique>_<view>.png`, plus `out/sheet.png`, a labelled grid
/// (technique × view). Returns the paths written.
pub fn main_job(out: &Path, size: u32) -> Result<Vec<PathBuf>> {
    let context = gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let effects = manifest::catalog(&glsl_dir())?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut written = Vec::new();
    let mut rows = Vec::new();
    // Techniques share default materials and models: read each once.
    let mut materials = HashMap::new();
    let mut models = HashMap::new();
    for effect in &effects {
        if !materials.contains_key(&effect.material) {
            materials.insert(effect.material.clone(), Material::resolve(&effect.material)?);
        }
        if !models.contains_key(&effect.model) {
            models.insert(effect.model.clone(), assets::resolve_model(&effect.model)?);
        }
        let (material, model) = (&materials[&effect.material], &models[&effect.model]);
        let mut row = Vec::new();
        for view in View::ALL {
            let scene = Scene { camera: view.camera(), ..Scene::default() };
            let shot = Shot { effect, material, model, scene, values: Values::new(), size };
            let image = render(&mut renderer, &shot)?;
            let path = out.join(format!("{}_{}.png", effect.id, view.name()));
            image.save(&path).with_context(|| format!("cannot write {}", path.display()))?;
            written.push(path);
            row.push(image);
        }
        rows.push((format!("{} (§{})", effect.name, effect.section), row));
    }
    let columns: Vec<&str> = View::ALL.iter().map(|v| v.name()).collect();
    let sheet = contact_sheet(&format!("relieflab - {}", context.info.renderer), &columns, &rows);
    let path = out.join("sheet.png");
    sheet.save(&path).with_context(|| format!("cannot write {}", path.display()))?;
    written.push(path);
    Ok(written)
}

/// A grid of equally sized images with a title, column headings and row labels.
pub fn contact_sheet(title: &str, columns: &[&str], rows: &[(String, Vec<RgbaImage>)]) -> RgbaImage {
    let cell = rows.first().and_then(|(_, r)| r.first()).map(|i| i.width()).unwrap_or(64);
    let (pad, label_h, title_h) = (8u32, 24u32, 32u32);
    let ncols = rows.iter().map(|(_, r)| r.len()).max().unwrap_or(0) as u32;
    let width = pad + ncols * (cell + pad);
    let top = title_h + label_h; // title, then the column headings
    let height = top + rows.len() as u32 * (label_h + cell + pad);
    let mut sheet = RgbaImage::from_pixel(width.max(1), height, Rgba([24, 24, 28, 255]));
    draw_text(&mut sheet, pad, 8, title, 2, Rgba([240, 240, 240, 255]));
    for (c, name) in columns.iter().enumerate() {
        let x = pad + c as u32 * (cell + pad);
        draw_text(&mut sheet, x, title_h, name, 2, Rgba([180, 180, 190, 255]));
    }
    for (r, (label, images)) in rows.iter().enumerate() {
        let y = top + r as u32 * (label_h + cell + pad);
        draw_text(&mut sheet, pad, y + 4, label, 2, Rgba([230, 210, 150, 255]));
        for (c, image) in images.iter().enumerate() {
            let x = pad + c as u32 * (cell + pad);
            image::imageops::overlay(&mut sheet, image, x as i64, (y + label_h) as i64);
        }
    }
    sheet
}

/// Draws `text` with the public-domain 8×8 font, each font pixel `scale`² image pixels.
pub fn draw_text(img: &mut RgbaImage, x: u32, y: u32, text: &str, scale: u32, color: Rgba<u8>) {
    use font8x8::UnicodeFonts;
    // The 8×8 font has no dashes beyond ASCII.
    let text = text.replace(['–', '—'], "-");
    for (k, ch) in text.chars().enumerate() {
        let glyph = font8x8::BASIC_FONTS
            .get(ch)
            .or_else(|| font8x8::LATIN_FONTS.get(ch))
            .or_else(|| font8x8::BASIC_FONTS.get('?'))
            .unwrap_or([0; 8]);
        for (gy, bits) in glyph.iter().enumerate() {
            for gx in 0..8u32 {
                if bits >> gx & 1 == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let px = x + (k as u32 * 8 + gx) * scale + dx;
                        let py = y + gy as u32 * scale + dy;
                        if px < img.width() && py < img.height() {
                            img.put_pixel(px, py, color);
                        }
                    }
                }
            }
        }
    }
}
