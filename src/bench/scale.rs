//! `relieflab bench scale`: how the tracers grow with the height field's size. One field —
//! the `emblem` material, or the user's (`--material`: a height-map image, a material
//! folder or a built-in), resampled to N² — at 80° on the plane, at three sizes: each
//! tracer's hit error (texels of that field) and fetches per pixel, their growth from the
//! smallest size to the largest, the bakes each needs timed beside its frame time, so a
//! user sees when a bake pays. A linear search's fetches stay fixed while its error grows
//! with N (its steps are a fixed share of the depth); the hierarchical tracers' fetches
//! grow with log N and their error does not.

use std::time::Instant;

use anyhow::{Context, Result};
use image::imageops;

use super::bake::resized;
use super::reference::{fetch_stats, hit_errors, reference};
use super::timing::{median_frame_ms, Clock};
use super::{camera_at, Entry};
use crate::assets::bakers::{self, Progress};
use crate::assets::{self, Material};
use crate::effect::catalog;
use crate::render::{OutputMode, Renderer, Scene, Values};

/// The tracers compared: (technique, label, assignments, the bakers it needs).
const TRACERS: &[(&str, &str, &[&str], &[&str])] = &[
    ("relief", "relief 11+5", &[], &[]),
    ("relief", "relief 64+8", &["linear_steps=64", "binary_steps=8"], &[]),
    ("relaxed_cone", "relaxed_cone 15+6", &["cone_steps=15", "binary_steps=6"], &["relaxed_cone"]),
    ("max_mip", "max_mip", &[], &["max_mip"]),
    ("qdm", "qdm", &[], &["max_mip"]),
];

/// One tracer at one size.
#[derive(Debug, Clone)]
pub struct ScaleRow {
    pub label: &'static str,
    pub size: u32,
    /// Mean hit error in texels of the field.
    pub hit_error: f64,
    /// Mean fetches per pixel.
    pub fetches: f64,
    /// Median frame time, milliseconds.
    pub frame_ms: f64,
    /// Seconds its bakes took (empty cache: the bakers called directly).
    pub bake_s: f64,
}

/// Runs the measurements on `field` (a height-map image, a material folder or a built-in's
/// name: [`Material::resolve_field`]; `quick`: 64², 128², 256² instead of 256², 1024²,
/// 4096²) and returns the rows and the table.
pub fn run(field: &str, quick: bool) -> Result<(Vec<ScaleRow>, String)> {
    let sizes: [u32; 3] = if quick { [64, 128, 256] } else { [256, 1024, 4096] };
    let catalog = catalog::catalog(&super::glsl_dir()?)?;
    let find = |id: &str| {
        catalog.effects.iter().find(|e| e.id == id).with_context(|| format!("no `{id}` in the catalog"))
    };
    let bump = find("bump")?;
    let mut entries = Vec::new();
    for (id, label, set, _) in TRACERS {
        let effect = find(id)?;
        let mut values = Values::new();
        for a in *set {
            let (name, value) = effect.parse_assignment(a).map_err(anyhow::Error::msg)?;
            values.insert(name, value);
        }
        entries.push(Entry { effect, label: label.to_string(), values });
    }
    let context = crate::gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let clock = Clock::for_context(&context.info, &context.gl);
    let (source, _) = Material::resolve_field(field)?;
    let name = &source.name;
    let plane = assets::resolve_model("plane")?;
    let scene = Scene { camera: camera_at(80.0), ..Scene::default() };
    let picture = 256;
    let mut rows = Vec::new();
    for &n in &sizes {
        eprintln!("bench scale: {name} at {n}²");
        let height = resized(&source.height, n);
        let color = imageops::resize(&source.color, n, n, imageops::FilterType::Triangle);
        let material = Material::from_maps(&format!("{name} {n}²"), &source.dir, color, height);
        // The bakes, each timed once (the renderer then bakes again through its cache).
        let mut bake_times = std::collections::HashMap::new();
        for (_, _, _, needs) in TRACERS {
            for &name in *needs {
                if bake_times.contains_key(name) {
                    continue;
                }
                let baker = bakers::find(name).with_context(|| format!("no baker `{name}`"))?;
                let params = bakers::resolve_params(baker, &[]).map_err(anyhow::Error::msg)?;
                let start = Instant::now();
                baker.bake(&material.height, &params, &Progress::quiet());
                bake_times.insert(name, start.elapsed().as_secs_f64());
            }
        }
        let truth = reference(&mut renderer, bump, &material, &plane, &scene, picture, 0.06)?;
        let times = median_frame_ms(&mut renderer, &entries, &material, &plane, &scene, picture, 5, clock)?;
        for ((entry, (_, label, _, needs)), frame_ms) in entries.iter().zip(TRACERS).zip(times) {
            let hit = renderer.render_float(
                entry.effect,
                &material,
                &plane,
                &scene,
                &entry.values,
                (picture, picture),
                OutputMode::Hit,
            )?;
            let (stats, _) = hit_errors(&hit, &truth.hits, n as f64);
            rows.push(ScaleRow {
                label,
                size: n,
                hit_error: stats.mean,
                fetches: fetch_stats(&hit).0,
                frame_ms,
                bake_s: needs.iter().map(|b| bake_times[b]).sum(),
            });
        }
    }
    let table = table(name, &rows, &sizes, &context.info.to_string());
    Ok((rows, table))
}

/// The rows as Markdown: per tracer and size, then the growth from the first size to the last.
pub fn table(field: &str, rows: &[ScaleRow], sizes: &[u32; 3], device: &str) -> String {
    let mut s = format!(
        "The tracers on `{field}` resampled to N², plane at 80°, 256² pictures ({device}; hit error in texels \
         of the N² field; bakes timed on an empty cache):\n\n| tracer |"
    );
    for n in sizes {
        s += &format!(" error {n}² | fetches {n}² |");
    }
    s += &format!(
        " error ×{} | fetches ×{} | frame ms ({}²) | bake s ({}²) |\n|---|",
        sizes[2] / sizes[0],
        sizes[2] / sizes[0],
        sizes[2],
        sizes[2]
    );
    s += &"---:|".repeat(sizes.len() * 2 + 4);
    s += "\n";
    for (_, label, _, _) in TRACERS {
        let mine: Vec<&ScaleRow> = rows.iter().filter(|r| r.label == *label).collect();
        if mine.len() != sizes.len() {
            continue;
        }
        s += &format!("| {label} |");
        for r in &mine {
            s += &format!(" {:.3} | {:.1} |", r.hit_error, r.fetches);
        }
        let (first, last) = (mine[0], mine[mine.len() - 1]);
        // A growth from (nearly) nothing says nothing: below 0.005 texels, none is given.
        let growth = |a: f64, b: f64| if a >= 0.005 { format!("{:.2}", b / a) } else { "–".into() };
        s += &format!(
            " {} | {} | {:.2} | {} |\n",
            growth(first.hit_error, last.hit_error),
            growth(first.fetches, last.fetches),
            last.frame_ms,
            if last.bake_s > 0.0 { format!("{:.3}", last.bake_s) } else { "–".into() }
        );
    }
    // The hierarchical tracers against the finer linear search, at each size.
    let at = |label: &str, n: u32| rows.iter().find(|r| r.label == label && r.size == n);
    for &n in sizes {
        for tracer in ["max_mip", "qdm"] {
            if let (Some(t), Some(r)) = (at(tracer, n), at("relief 64+8", n)) {
                let stats = |r: &ScaleRow| (r.hit_error, r.fetches);
                s += &format!(
                    "\n{}",
                    super::report::verdict(
                        (tracer, stats(t)),
                        ("relief 64+8", stats(r)),
                        &format!("at {n}²")
                    )
                );
            }
        }
    }
    s += "\n";
    s += &format!(
        "\nlog2 N grows ×{:.2} from {}² to {}²; N grows ×{}. A bake pays when its seconds are less than the \
         frames it saves: (frame ms of the tracer it replaces − its own) × frames drawn.\n",
        (sizes[2] as f64).log2() / (sizes[0] as f64).log2(),
        sizes[0],
        sizes[2],
        sizes[2] / sizes[0]
    );
    s
}
