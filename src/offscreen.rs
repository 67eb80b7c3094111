//! Offscreen programs: render one picture, and the main job's contact sheet.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use image::{Rgba, RgbaImage};

use crate::assets::{self, AssetError, Material};
use crate::effect::{manifest, Effect, EffectError};
use crate::render::{FloatImage, OutputMode, Renderer, Scene, Values, View, NO_HIT};
use crate::{files, gl, golden};

/// `glsl/` under the project root, or an error naming the root and what it lacks.
pub fn glsl_dir() -> Result<PathBuf, AssetError> {
    assets::root_dir("glsl")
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

/// Renders one picture. A picture of nothing but the background is an error: a blank
/// image with success would hide a camera that misses the model or a shader that draws
/// nothing.
pub fn render(renderer: &mut Renderer, shot: &Shot) -> Result<RgbaImage> {
    let image = renderer.render_image(
        shot.effect,
        shot.material,
        shot.model,
        &shot.scene,
        &shot.values,
        (shot.size, shot.size),
    )?;
    let background = shot.effect.passes.first().map(|p| p.states.clear_color).unwrap_or([0.0; 4]);
    if golden::only_background(&image, background) {
        let why = if shot.scene.sees(shot.model, 1.0) {
            "the model is in view, so the technique's shaders drew nothing (or only the background colour), \
             or the camera is nearer to it than the near plane (0.05)"
                .to_owned()
        } else {
            unseen(shot.model)
        };
        bail!("the picture shows only the background, so it was not written: {why}");
    }
    Ok(image)
}

/// Renders one frame in a debug output mode as floats (`hit` and `steps`: RGBA32F, [`NO_HIT`]
/// where nothing was drawn; the others in [0, 1] on the background colour).
pub fn render_float(renderer: &mut Renderer, shot: &Shot, mode: OutputMode) -> Result<FloatImage> {
    let image = renderer.render_float(
        shot.effect,
        shot.material,
        shot.model,
        &shot.scene,
        &shot.values,
        (shot.size, shot.size),
        mode,
    )?;
    // Float targets are cleared to NO_HIT, the others to the background colour.
    let empty = if mode.is_float() {
        image.pixels().all(|p| p[0] == NO_HIT)
    } else {
        let background = shot.effect.passes.first().map(|p| p.states.clear_color).unwrap_or([0.0; 4]);
        golden::only_background(&picture(mode, &image, ""), background)
    };
    if empty {
        bail!("nothing was drawn: no pixel of the {} output holds a value", mode.name());
    }
    Ok(image)
}

/// A debug output as a picture: `steps` as a heat map of fetches, `hit` as a heat map of
/// the hit's depth (0 at the polygon, 1 at the deepest), each with its scale underneath
/// (so `legend` rows taller than the image); `normal` and `shadow` (and `color`) as they are.
pub fn picture(mode: OutputMode, image: &FloatImage, title: &str) -> RgbaImage {
    match mode {
        OutputMode::Steps => heat_map(image, None, "fetches", title),
        OutputMode::Hit => {
            // Channel 2 is the depth; pixels nothing drew keep their negative mark.
            let data = image
                .pixels()
                .flat_map(|p| [if p[0] == NO_HIT { NO_HIT } else { p[2] }, 0.0, 0.0, 1.0])
                .collect();
            let depth = FloatImage { width: image.width, height: image.height, data };
            heat_map(&depth, Some(1.0), "depth", title)
        }
        OutputMode::Color | OutputMode::Normal | OutputMode::Shadow => {
            let bytes = image.data.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect();
            RgbaImage::from_raw(image.width, image.height, bytes).expect("size matches")
        }
    }
}

/// The rows [`heat_map`] adds under the image for its scale.
pub const LEGEND: u32 = 44;

/// A per-pixel quantity (channel 0 of `values`: the `steps` output's fetches, the bench's
/// hit error) as a picture on a colour scale from 0 to `top` (None: the largest value;
/// larger values take the top colour), pixels holding a negative value (nothing drawn) in
/// grey, and the scale with its `unit` drawn underneath.
pub fn heat_map(values: &FloatImage, top: Option<f32>, unit: &str, title: &str) -> RgbaImage {
    let steps = values;
    let largest = steps.pixels().map(|p| p[0]).fold(0.0f32, f32::max).max(1.0);
    let max = top.unwrap_or(largest);
    let (w, h) = (steps.width, steps.height);
    let legend = LEGEND;
    let mut img = RgbaImage::from_pixel(w, h + legend, Rgba([24, 24, 28, 255]));
    for (i, p) in steps.pixels().enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let c = if p[0] < 0.0 { Rgba([70, 70, 74, 255]) } else { heat(p[0] / max) };
        img.put_pixel(x, y, c);
    }
    // The scale: a bar from 0 to max with its end labels.
    let bar = (h + 4)..(h + 16);
    for x in 0..w {
        let c = heat(x as f32 / (w - 1).max(1) as f32);
        for y in bar.clone() {
            img.put_pixel(x, y, c);
        }
    }
    let text = Rgba([230, 230, 230, 255]);
    draw_text(&mut img, 2, h + 20, "0", 1, text);
    let label = format!("{max:.0}{} {unit}", if largest > max { "+" } else { "" });
    let x = w.saturating_sub(label.len() as u32 * 8 + 2);
    draw_text(&mut img, x, h + 20, &label, 1, text);
    draw_text(&mut img, 2, h + 32, title, 1, Rgba([180, 180, 190, 255]));
    img
}

/// The heat-map colour of `t` in [0, 1]: dark blue, cyan, green, yellow, red (a perceptually
/// ordered ramp, readable without a legend's help for "more" and "less").
pub fn heat(t: f32) -> Rgba<u8> {
    const STOPS: [[f32; 3]; 5] =
        [[0.05, 0.05, 0.35], [0.0, 0.6, 0.8], [0.2, 0.75, 0.2], [0.95, 0.85, 0.1], [0.85, 0.1, 0.1]];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let k = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - k as f32;
    let c = |i: usize| ((STOPS[k][i] * (1.0 - f) + STOPS[k + 1][i] * f) * 255.0).round() as u8;
    Rgba([c(0), c(1), c(2), 255])
}

/// Says that the camera sees none of `model`, and where the model is.
pub fn unseen(model: &assets::Mesh) -> String {
    let (lo, hi) = model.bounds();
    format!(
        "the camera sees none of model `{}`, which spans ({}, {}, {}) to ({}, {}, {}); the views \
         orbit the origin at distance 3.2 (--distance, --yaw, --pitch move the camera)",
        model.name, lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
    )
}

/// What the main job did: the files it wrote, and each technique that failed.
#[derive(Debug, Default)]
pub struct JobReport {
    pub written: Vec<PathBuf>,
    /// The techniques that rendered, in sheet order.
    pub rendered: Vec<String>,
    /// One line per failed technique: its id, the file at fault and why.
    pub failures: Vec<String>,
    /// Things worth telling that did not stop anything.
    pub warnings: Vec<String>,
}

/// The main job: every technique on its default material and model from the three view
/// presets, into `out/<technique>_<view>.png`, plus `out/sheet.png`, a labelled grid
/// (technique × view) of every technique that rendered. A technique that fails (its
/// manifest, shaders, material or model) is reported and the others go on.
pub fn main_job(out: &Path, size: u32) -> Result<JobReport> {
    // Check where the pictures go before rendering anything.
    let sheet_path = out.join("sheet.png");
    files::Output::check(&sheet_path, &[files::Format::Png])?;
    let catalog = manifest::catalog(&glsl_dir()?)?;
    let context = gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let mut report = JobReport::default();
    for broken in &catalog.broken {
        report.failures.push(format!("{}: {}", broken.id, broken.error));
    }
    let mut rows = Vec::new();
    // Techniques share default materials and models: read each once.
    let mut materials = HashMap::new();
    let mut models = HashMap::new();
    for effect in &catalog.effects {
        let pictures = (|| -> Result<Vec<RgbaImage>> {
            let dir = effect.dir();
            if !materials.contains_key(&effect.material) {
                let m = Material::resolve_in(&effect.material, &dir)
                    .map_err(|e| default_error(effect, "material", e))?;
                report.warnings.extend(m.warnings.iter().cloned());
                materials.insert(effect.material.clone(), m);
            }
            if !models.contains_key(&effect.model) {
                let m = assets::resolve_model_in(&effect.model, &dir)
                    .map_err(|e| default_error(effect, "model", e))?;
                report.warnings.extend(m.warnings.iter().cloned());
                models.insert(effect.model.clone(), m);
            }
            let (material, model) = (&materials[&effect.material], &models[&effect.model]);
            View::ALL
                .iter()
                .map(|view| {
                    let scene = Scene { camera: view.framing(model), ..Scene::default() };
                    let shot = Shot { effect, material, model, scene, values: Values::new(), size };
                    render(&mut renderer, &shot)
                })
                .collect()
        })();
        let pictures = match pictures {
            Ok(p) => p,
            Err(e) => {
                report.failures.push(format!("{}: {e:#}", effect.id));
                continue;
            }
        };
        for (view, image) in View::ALL.iter().zip(&pictures) {
            let path = out.join(format!("{}_{}.png", effect.id, view.name()));
            files::write_png(&path, image)?;
            report.written.push(path);
        }
        rows.push((format!("{} (§{})", effect.name, effect.section), pictures));
        report.rendered.push(effect.id.clone());
    }
    if !rows.is_empty() {
        let columns: Vec<&str> = View::ALL.iter().map(|v| v.name()).collect();
        let sheet = contact_sheet(&format!("relieflab - {}", context.info.renderer), &columns, &rows);
        files::write_png(&sheet_path, &sheet)?;
        report.written.push(sheet_path);
    }
    Ok(report)
}

/// An error in a technique's default material or model, naming its manifest.
pub fn default_error(effect: &Effect, key: &str, e: AssetError) -> EffectError {
    let value = if key == "material" { &effect.material } else { &effect.model };
    EffectError::manifest(&effect.source, format!("{key} = \"{value}\": {e}"))
}

/// A grid of equally sized images with a title, column headings and row labels.
pub fn contact_sheet(title: &str, columns: &[&str], rows: &[(String, Vec<RgbaImage>)]) -> RgbaImage {
    let cell = rows.first().and_then(|(_, r)| r.first()).map(|i| i.width()).unwrap_or(64);
    let (pad, label_h, title_h) = (8u32, 24u32, 32u32);
    let ncols = rows.iter().map(|(_, r)| r.len()).max().unwrap_or(0) as u32;
    // Wide enough for the pictures and for every line of text (16 pixels a character).
    let text = std::iter::once(title.chars().count()).chain(rows.iter().map(|(l, _)| l.chars().count()));
    let width = (pad + ncols * (cell + pad)).max(2 * pad + 16 * text.max().unwrap_or(0) as u32);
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

/// A figure: a title, a row of labelled panels and caption lines under them (8×8 font at
/// scale 1 for labels and caption, 2 for the title).
pub fn figure_panel(title: &str, panels: &[(String, RgbaImage)], caption: &[String]) -> RgbaImage {
    let cell = panels.first().map(|(_, i)| i.width()).unwrap_or(64);
    let cell_h = panels.first().map(|(_, i)| i.height()).unwrap_or(64);
    let (pad, title_h, label_h, line_h) = (8u32, 28u32, 14u32, 12u32);
    let grid = pad + panels.len() as u32 * (cell + pad);
    let longest = caption.iter().map(|l| l.chars().count() as u32 * 8).max().unwrap_or(0);
    let width = grid.max(2 * pad + longest).max(2 * pad + 16 * title.chars().count() as u32);
    let height = title_h + label_h + cell_h + pad + caption.len() as u32 * line_h + pad;
    let mut img = RgbaImage::from_pixel(width, height, Rgba([24, 24, 28, 255]));
    draw_text(&mut img, pad, 6, title, 2, Rgba([240, 240, 240, 255]));
    for (k, (label, panel)) in panels.iter().enumerate() {
        let x = pad + k as u32 * (cell + pad);
        draw_text(&mut img, x, title_h, label, 1, Rgba([230, 210, 150, 255]));
        image::imageops::overlay(&mut img, panel, x as i64, (title_h + label_h) as i64);
    }
    let top = title_h + label_h + cell_h + pad;
    for (k, line) in caption.iter().enumerate() {
        draw_text(&mut img, pad, top + k as u32 * line_h, line, 1, Rgba([200, 200, 205, 255]));
    }
    img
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
