//! Offscreen programs: render one picture, and the main job's contact sheet.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use image::RgbaImage;

use crate::assets::{self, AssetError, Material};
use crate::effect::{catalog, Effect, EffectError};
use crate::picture::contact_sheet;
use crate::render::{FloatImage, OutputMode, Renderer, Scene, Values, View, NO_HIT};
use crate::{files, gl, picture};

/// What one picture is: technique, material, model, scene, variable overrides, size.
pub struct Shot<'a> {
    pub effect: &'a Effect,
    pub material: &'a Material,
    pub model: &'a assets::Mesh,
    pub scene: Scene,
    pub values: Values,
    /// Width and height in pixels.
    pub size: (u32, u32),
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
        shot.size,
    )?;
    let background = shot.effect.background();
    if picture::only_background(&image, background) {
        let why = if let Some(why) = edge_on_or_behind(shot) {
            why
        } else if shot.scene.sees(shot.model, 1.0) {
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
        shot.size,
        mode,
    )?;
    // Float targets are cleared to NO_HIT, the others to the background colour.
    let empty = if mode.is_float() {
        image.pixels().all(|p| p[0] == NO_HIT)
    } else {
        let background = shot.effect.background();
        picture::only_background(&picture::picture(mode, &image, ""), background)
    };
    if empty {
        bail!("nothing was drawn: no pixel of the {} output holds a value", mode.name());
    }
    Ok(image)
}

/// For a flat model: that the camera looks along its surface (edge-on: it covers no pixel)
/// or at its back while the technique culls back faces; None otherwise.
fn edge_on_or_behind(shot: &Shot) -> Option<String> {
    let k = shot.model.flat_axis()?;
    let (lo, hi) = shot.model.bounds();
    let n = shot.model.normals.first().map(|n| glam::Vec3::from(*n)).unwrap_or(glam::Vec3::AXES[k]);
    let world_n = shot.scene.world.transform_vector3(n).normalize_or_zero();
    let centre = shot.scene.world.transform_point3((lo + hi) * 0.5);
    let to_eye = (shot.scene.camera.eye() - centre).normalize_or_zero();
    let cos = to_eye.dot(world_n);
    let culls_back = shot.effect.passes.iter().all(|p| p.states.cull == crate::effect::Cull::Back);
    if cos.abs() < 0.02 {
        Some(format!(
            "the camera looks along the flat model `{}` edge-on ({:.1}° from its surface), so it covers no pixel: \
             give a --pitch below 89 or another --view",
            shot.model.name,
            cos.abs().asin().to_degrees()
        ))
    } else if cos < 0.0 && culls_back {
        Some(format!(
            "the camera is behind the flat model `{}` (it faces away), and the technique draws front faces only: \
             turn the camera (--yaw, --pitch) to its front",
            shot.model.name
        ))
    } else {
        None
    }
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
    let catalog = catalog::catalog(&catalog::glsl_dir()?)?;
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
            for view in View::ALL {
                let name = view.model_for(effect, &effect.model).to_owned();
                if let std::collections::hash_map::Entry::Vacant(slot) = models.entry(name) {
                    let m = assets::resolve_model_in(slot.key(), &dir)
                        .map_err(|e| default_error(effect, "model", e))?;
                    report.warnings.extend(m.warnings.iter().cloned());
                    slot.insert(m);
                }
            }
            let material = &materials[&effect.material];
            View::ALL
                .iter()
                .map(|view| {
                    let model = &models[view.model_for(effect, &effect.model)];
                    let scene = Scene { camera: view.framing(model), ..Scene::default() };
                    let shot =
                        Shot { effect, material, model, scene, values: Values::new(), size: (size, size) };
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
