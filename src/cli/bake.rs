//! `bake` and `media`: maps and built-in media from the command line.

use crate::assets::{self, procedural, Material};
use crate::files::{Format, Output};
use anyhow::{anyhow, bail, Result};
use std::path::PathBuf;

use super::*;

pub(super) fn bake(name: &str, input: &str, set: &[String], out: Option<PathBuf>) -> Result<()> {
    let Some(baker) = assets::bakers::find(name) else {
        bail!("unknown baker `{name}`; bakers are: {}", assets::bakers::names().join(", "));
    };
    let mut given = Vec::new();
    for assignment in set {
        let (key, text) =
            assignment.split_once('=').ok_or_else(|| anyhow!("--set {assignment}: not name=value"))?;
        let v = crate::number::parse(text).map_err(|e| anyhow!("--set {assignment}: {e}"))?;
        given.push((key.trim().to_owned(), v));
    }
    let params = assets::bakers::resolve_params(baker, &given).map_err(|e| anyhow!("--set: {e}"))?;
    let out = out.unwrap_or_else(|| PathBuf::from(format!("{name}.png")));
    let output = Output::check(&out, &[Format::Png])?;
    // A model (an OBJ, or a built-in model's name) for bakers that read models.
    let is_obj = input.to_ascii_lowercase().ends_with(".obj");
    if baker.reads_models() && (is_obj || assets::shapes::BUILTIN.contains(&input)) {
        let mesh = assets::resolve_model(input).map_err(|e| anyhow!("{e}"))?;
        for w in &mesh.warnings {
            warn(w);
        }
        let progress = assets::bakers::Progress::new(&format!("baking {name} for model {}", mesh.name));
        let baked = baker.bake_model(&mesh, &params, &progress).expect("reads models");
        drop(progress);
        output.write_png(&baked.into_rgba8())?;
        let framing = assets::bakers::dual_depth::framing(&mesh, params[1]);
        println!(
            "wrote {} ({name} map of model {}; depth_scale {:.3} shows it in proportion; {})",
            out.display(),
            mesh.name,
            framing.depth_scale,
            baker.encoding()
        );
        return Ok(());
    }
    if is_obj {
        bail!("baker `{name}` bakes height maps, not models; bakers of models: dual_depth");
    }
    // A height-map image, a material folder, or a built-in material: paths first.
    let (material, what) = Material::resolve_field(input).map_err(|e| match e {
        assets::AssetError::Unknown { .. } => anyhow!("{e} (or give a height-map image)"),
        e => anyhow!("{e}"),
    })?;
    for w in &material.warnings {
        warn(w);
    }
    let height = material.height;
    let progress = assets::bakers::Progress::new(&format!("baking {name} for {what}"));
    let cache = assets::bakers::cache::BakeCache::user();
    let (baked, source) = cache.bake(baker, &height, &params, &progress);
    drop(progress);
    if source == assets::bakers::cache::Source::Rebuilt {
        warn(&format!("the cached {name} map was damaged; baked it again"));
    }
    output.write_png(&baked.into_rgba8())?;
    let shown: Vec<String> =
        baker.params().iter().zip(&params).map(|(p, v)| format!("{} {v}", p.name)).collect();
    let shown = if shown.is_empty() { String::new() } else { format!("; {}", shown.join(", ")) };
    let from = if source == assets::bakers::cache::Source::Cached { ", from the bake cache" } else { "" };
    println!("wrote {} ({name} map of {what}{shown}{from}; {})", out.display(), baker.encoding());
    Ok(())
}

pub(super) fn media(check: bool, dir: Option<PathBuf>) -> Result<()> {
    let dir = dir.unwrap_or_else(assets::media_dir);
    if check {
        let problems = procedural::check_media(&dir);
        if problems.is_empty() {
            println!("{}: every material and model matches its generator", dir.display());
            return Ok(());
        }
        bail!("media differs from its generators:\n  {}", problems.join("\n  "));
    }
    for path in procedural::write_media(&dir)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
