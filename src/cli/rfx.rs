//! `import` and `export`: RenderMonkey workspaces in and out.

use crate::assets::{self, Material};
use crate::effect::catalog::glsl_dir;
use crate::effect::{catalog, TextureSource};
use crate::files::{Format, Output};
use crate::gl;
use crate::offscreen::{self, Shot};
use crate::render::{Renderer, Scene, Values, View};
use anyhow::{bail, Result};
use std::path::PathBuf;

use super::*;

/// `relieflab import`: each workspace's effects as technique folders, and with `render` a
/// picture of each and a line saying what became of it.
pub(super) fn import(
    workspaces: &[PathBuf],
    out: &std::path::Path,
    render: bool,
    require: Option<f64>,
    table: Option<&std::path::Path>,
) -> Result<()> {
    use crate::effect::rfx;
    if let Some(share) = require {
        if !(share.is_finite() && (0.0..=1.0).contains(&share)) {
            bail!("--require {share}: a share from 0 to 1 (0.9 = 90 % of the OpenGL effects)");
        }
        if !render {
            bail!("--require counts the effects that render a picture: give --render too");
        }
    }
    let table_output = table.map(|t| Output::check(t, &[Format::Md])).transpose()?;
    let mut rows: Vec<String> = Vec::new();
    let file_name =
        |p: &std::path::Path| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let mut renderer = None;
    let (mut effects, mut rendered, mut refused, mut failed) = (0usize, 0usize, 0usize, 0usize);
    let mut folders: Vec<String> = Vec::new();
    // Workspaces that could not be read or written at all: any makes the run fail.
    let mut unreadable = 0usize;
    for path in workspaces {
        let ws = match rfx::read(path) {
            Ok(ws) => ws,
            Err(e) => {
                say_err!("failed   {}: {}", path.display(), e.message);
                rows.push(format!("| `{}` | — | failed: {} |", file_name(path), e.message));
                failed += 1;
                unreadable += 1;
                continue;
            }
        };
        // Workspaces of one name from different folders (`a/same.rfx`, `b/Same.rfx`) get
        // folders of their own: `same`, `same_2`, …
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let name = rfx::numbered(&rfx::sanitize_name(&stem), &folders);
        folders.push(name.clone());
        let folder = out.join(name);
        let dirs = match rfx::write(&ws, &folder) {
            Ok(dirs) => dirs,
            Err(e) => {
                // One workspace that cannot be written (a full disk, a name the file system
                // refuses) is a failure of its own — `rfx::write` is one batch, so it left
                // nothing — and the batch goes on.
                say_err!("failed   {}: cannot write its effects: {e}", path.display());
                rows.push(format!("| `{}` | — | failed: cannot write: {e} |", file_name(path)));
                failed += 1;
                unreadable += 1;
                continue;
            }
        };
        for (name, why) in &ws.refused {
            say!("refused  {} : {name}: {why}", path.display());
            rows.push(format!("| `{}` | {name} | refused: {why} |", file_name(path)));
            refused += 1;
        }
        for (imported, dir) in ws.effects.iter().zip(&dirs) {
            effects += 1;
            for w in &imported.warnings {
                warn(&format!("{}: {}: {w}", path.display(), imported.name));
            }
            if !render {
                say!("imported {} : {} -> {}", path.display(), imported.name, dir.display());
                continue;
            }
            if renderer.is_none() {
                let context = gl::headless()?;
                let r = Renderer::new(context.gl.clone());
                renderer = Some((context, r));
            }
            let (_, renderer) = renderer.as_mut().expect("made above");
            let result = (|| -> Result<PathBuf> {
                let effect = crate::effect::manifest::load(dir)?;
                let material = Material::resolve(&effect.material)?;
                let model = assets::resolve_model_in(&effect.model, &effect.dir())?;
                let mut camera = View::Oblique.camera();
                if let Some([yaw, pitch]) = effect.camera {
                    (camera.yaw, camera.pitch) = (yaw, pitch);
                }
                let scene = Scene { camera: camera.fit(&model, 1.0), ..Scene::default() };
                let shot = Shot {
                    effect: &effect,
                    material: &material,
                    model: &model,
                    scene,
                    values: Values::new(),
                    size: (256, 256),
                };
                let picture = offscreen::render(renderer, &shot)?;
                let png = folder.join(format!("{}.png", imported.id));
                crate::files::write_png(&png, &picture)?;
                Ok(png)
            })();
            match result {
                Ok(png) => {
                    rendered += 1;
                    say!("rendered {} : {} -> {}", path.display(), imported.name, png.display());
                    let n = imported.warnings.len();
                    let notes = match n {
                        0 => String::new(),
                        1 => " (1 stand-in or note)".to_owned(),
                        n => format!(" ({n} stand-ins or notes)"),
                    };
                    rows.push(format!("| `{}` | {} | rendered{notes} |", file_name(path), imported.name));
                }
                Err(e) => {
                    failed += 1;
                    let why = message(&e).replace('\n', " ");
                    say_err!("failed   {} : {}: {why}", path.display(), imported.name);
                    let short: String = why.chars().take(160).collect();
                    rows.push(format!("| `{}` | {} | failed: {short} |", file_name(path), imported.name));
                }
            }
        }
    }
    match &table_output {
        Some(_) if rows.is_empty() => warn("--table: no workspace gave a line, so no table was written"),
        Some(o) => {
            let head = "| workspace | effect | result |\n| --- | --- | --- |\n";
            o.write(format!("{head}{}\n", rows.join("\n")).as_bytes())?;
        }
        None => {}
    }
    let total = effects + refused;
    println!(
        "{} workspaces, {total} effects: {} imported, {rendered} rendered, {refused} refused, {failed} failed",
        workspaces.len(),
        effects
    );
    if unreadable > 0 {
        bail!("{unreadable} of {} workspaces could not be read or written (above)", workspaces.len());
    }
    if effects == 0 {
        bail!("no OpenGL effect was imported from {} workspace(s)", workspaces.len());
    }
    if let (Some(share), true) = (require, render) {
        let opengl = effects.max(1) as f64;
        if (rendered as f64) / opengl < share {
            bail!(
                "{rendered} of {effects} OpenGL effects rendered a picture: fewer than {:.0} %",
                share * 100.0
            );
        }
    }
    Ok(())
}

/// `relieflab export`: the technique as a workspace, its textures beside it. Every file is
/// made in memory first and written as one batch ([`crate::files::write_all`]): a file
/// already there (unless `force`) or a failure half-way leaves nothing behind.
pub(super) fn export(
    technique: &str,
    material: Option<&str>,
    out: &std::path::Path,
    force: bool,
) -> Result<()> {
    if !out.extension().is_some_and(|e| e.eq_ignore_ascii_case("rfx")) {
        bail!("{}: a RenderMonkey workspace is written as .rfx", out.display());
    }
    if out.is_dir() {
        bail!("{}: is a folder; give a file name ending in .rfx", out.display());
    }
    let effect = catalog::find(&glsl_dir()?, technique)?;
    let material = match material {
        Some(m) => Material::resolve(m)?,
        None => Material::resolve_in(&effect.material, &effect.dir())?,
    };
    let stem = out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let context = gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let mut media = crate::effect::rfx::Media::default();
    let mut files: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    for v in crate::effect::rfx::texture_variables(&effect) {
        // 3D noise is made by the workspace itself.
        let stem = format!("{stem}_{}", v.name.trim_end_matches("_texture").replace("_texture_", "_"));
        let (file, bytes) = match v.source {
            TextureSource::Noise3D => continue,
            TextureSource::CubeFile(path) => {
                let faces = crate::assets::image_io::cube_faces(path)?;
                let dds = crate::assets::dds::write_cube(&faces)
                    .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
                (format!("{stem}.dds"), dds)
            }
            source => {
                let image = renderer.texture_image(&effect, &material, source, &Values::new())?;
                let (w, h) = image.dimensions();
                let png = crate::files::png_bytes(image.as_raw(), w, h, image::ExtendedColorType::Rgba8)?;
                (format!("{stem}.png"), png)
            }
        };
        files.push((out.with_file_name(&file), bytes));
        media.textures.push((v.name.clone(), file));
    }
    // Models that are files (an OBJ or 3DS of the technique's): written as OBJ beside the
    // workspace, from the mesh as loaded.
    let models = std::iter::once(&effect.model).chain(effect.passes.iter().filter_map(|p| p.model.as_ref()));
    for model in models {
        if crate::effect::rfx::rendermonkey_model(model).is_some()
            || media.models.iter().any(|(m, _)| m == model)
        {
            continue;
        }
        let mesh = crate::assets::resolve_model_in(model, &effect.dir())?;
        let file = format!("{stem}_model_{}.obj", media.models.len());
        files.push((out.with_file_name(&file), mesh.to_obj().into_bytes()));
        media.models.push((model.clone(), file));
    }
    if effect.subdivide.is_some() {
        warn(&format!(
            "{}: RenderMonkey has no subdivision (`subdivide`): the workspace draws on the model as it is, \
             so a displaced grid needs a finely tessellated model there",
            effect.id
        ));
    }
    let text = crate::effect::rfx::export(&effect, &media, Scene::default().light.to_array())
        .map_err(anyhow::Error::msg)?;
    files.push((out.to_owned(), text.into_bytes()));
    let existing = if force { crate::files::Existing::Replace } else { crate::files::Existing::Keep };
    crate::files::write_all(&files, existing)?;
    for (path, _) in &files {
        println!("wrote {}", path.display());
    }
    println!(
        "exported {} as a RenderMonkey 1.82 workspace (material {}): {} files",
        effect.id,
        material.name,
        files.len()
    );
    Ok(())
}
