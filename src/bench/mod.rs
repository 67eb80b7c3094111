//! Measurement against ground truth: the thesis's Table 1 as numbers (`relieflab bench`).

pub mod bake;

use glam::{DVec2, DVec4};

use crate::render::Camera;

/// For each pixel of a `size`² picture (top row first) of the built-in plane (2 × 2 at z = 0,
/// u along +x, v along +y, facing +z) seen by `camera`: the texture coordinate where the
/// pixel centre's line of sight enters the relief and its texture offset per unit of
/// depth, as the shaders compute them; `None` where the line misses the plane.
pub fn rays_on_plane(camera: &Camera, size: u32, depth_scale: f32) -> Vec<Option<(DVec2, DVec2)>> {
    let inverse = (camera.projection(1.0) * camera.view()).as_dmat4().inverse();
    let eye = camera.eye().as_dvec3();
    let n = size as f64;
    let mut rays = Vec::with_capacity((size * size) as usize);
    for row in 0..size {
        for col in 0..size {
            let ndc =
                DVec4::new(2.0 * (col as f64 + 0.5) / n - 1.0, 1.0 - 2.0 * (row as f64 + 0.5) / n, 1.0, 1.0);
            let far = inverse * ndc;
            let dir = (far.truncate() / far.w - eye).normalize();
            if dir.z >= 0.0 || eye.z <= 0.0 {
                rays.push(None);
                continue;
            }
            let p = eye + dir * (-eye.z / dir.z);
            if p.x.abs() > 1.0 || p.y.abs() > 1.0 {
                rays.push(None);
                continue;
            }
            let a = DVec2::new((p.x + 1.0) / 2.0, (p.y + 1.0) / 2.0);
            // Into the surface: −V.xy / V.z with V = −dir toward the eye.
            let r = DVec2::new(dir.x, dir.y) / -dir.z * depth_scale as f64;
            rays.push(Some((a, r)));
        }
    }
    rays
}

// ---------------------------------------------------------------------------------------
// relieflab bench: every technique × view × material against the ground truth.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use glow::HasContext;
use image::RgbaImage;

use crate::assets::{self, Material, Mesh};
use crate::effect::{manifest, Effect, Semantic, TextureBinding, TextureSource, Variable, VariableKind};
use crate::files::{Format, Output};
use crate::gl::{ColorFormat, Filter, Framebuffer, SamplerState, ShaderSource, Wrap};
use crate::offscreen::glsl_dir;
use crate::picture::heat_map;
use crate::render::{FloatImage, OutputMode, Renderer, Scene, Values, NO_HIT};
use crate::truth::{DepthField, Hit};

/// The views of the bench: angle between the line of sight and the plane's normal. The
/// camera comes nearer as the angle grows (3.2 at 45° or less, 1.2 at 80°) so that the
/// surface fills most of the picture, as the `grazing` preset does.
pub const VIEWS: [f32; 4] = [0.0, 45.0, 70.0, 80.0];

pub fn camera_at(pitch: f32) -> Camera {
    let t = ((pitch - 45.0) / 35.0).clamp(0.0, 1.0);
    Camera { pitch, distance: 3.2 - 2.0 * t, ..Camera::default() }
}

/// What to run.
#[derive(Debug, Clone)]
pub struct Options {
    /// Two materials at 128² with few timed frames instead of all at 256².
    pub quick: bool,
    pub out: PathBuf,
}

/// Techniques measured again with other settings: (technique, label, assignments).
/// `relief 64+8` is the accuracy `relaxed_cone` is held to (issue 8); `relaxed_cone 60+8`
/// is relaxed cone stepping given the steps to reach it.
pub const VARIANTS: &[(&str, &str, &[&str])] = &[
    ("relief", "relief 64+8", &["linear_steps=64", "binary_steps=8"]),
    ("relaxed_cone", "relaxed_cone 60+8", &["cone_steps=60", "binary_steps=8"]),
];

/// Pairs (fast, reference) whose hit error and fetches the table compares at 80°.
pub const COMPARISONS: &[(&str, &str)] =
    &[("relaxed_cone", "relief 64+8"), ("relaxed_cone 60+8", "relief 64+8"), ("cone_step", "relief 64+8")];

/// What the bench runs: a technique with settings, under a label.
struct Entry<'a> {
    effect: &'a Effect,
    label: String,
    values: Values,
}

/// The measurements of one technique at one view on one material.
#[derive(Debug, Clone)]
pub struct Row {
    pub technique: String,
    pub view: f32,
    pub material: String,
    /// Hit error in texels against the ground truth (None: the technique finds no hit).
    pub hit: Option<HitError>,
    /// Mean FLIP of the colour image against the ground-truth colour image.
    pub flip: f64,
    /// Height-map fetches per pixel: mean, maximum (None for texture and bump mapping).
    pub fetches: Option<(f64, f64)>,
    /// Median frame time in milliseconds, and its ratio to texture mapping's.
    pub time_ms: f64,
    pub time_ratio: f64,
}

/// Hit error statistics in texels.
#[derive(Debug, Clone, Copy)]
pub struct HitError {
    pub mean: f64,
    pub p95: f64,
    /// Fraction of the pixels more than one texel off.
    pub over_one: f64,
}

/// The ground truth of one picture: per pixel the exact hit and whether light reaches it,
/// and the picture shaded there.
struct Reference {
    hits: Vec<Option<Hit>>,
    color: RgbaImage,
}

/// Runs the bench; returns the rows (also written to `out/bench.csv`) and the Table 1
/// Markdown (also written to `out/table1.md`), with the chart (`chart.png`), the hit-error
/// heat-maps at 80° (`error_<technique>_80.png`) and the ground-truth pictures of the first
/// material (`truth_<view>.png`) beside them.
pub fn run(options: &Options) -> Result<(Vec<Row>, String)> {
    let out = &options.out;
    let outputs = [("bench.csv", Format::Csv), ("table1.md", Format::Md), ("chart.png", Format::Png)]
        .map(|(name, f)| Output::check(&out.join(name), &[f]));
    let [csv, md, chart] = outputs;
    let (csv, md, chart) = (csv?, md?, chart?);
    let catalog = manifest::catalog(&glsl_dir()?)?;
    let (effects, left_out) = bench_forms(catalog.effects);
    let texture = effects
        .iter()
        .position(|e| e.id == "texture")
        .context("the bench needs the `texture` technique as its baseline")?;
    let bump = effects
        .iter()
        .find(|e| e.id == "bump")
        .context("the bench shades its ground truth with `bump`'s vertex shader")?;
    // Every technique at its defaults, then the variants.
    let mut entries: Vec<Entry> =
        effects.iter().map(|e| Entry { effect: e, label: e.id.clone(), values: Values::new() }).collect();
    for (id, label, set) in VARIANTS {
        let Some(effect) = effects.iter().find(|e| e.id == *id) else { continue };
        let mut values = Values::new();
        for assignment in *set {
            let (name, value) = effect.parse_assignment(assignment).map_err(anyhow::Error::msg)?;
            values.insert(name, value);
        }
        entries.push(Entry { effect, label: label.to_string(), values });
    }
    let context = crate::gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let (size, frames, material_names): (u32, usize, Vec<&str>) = if options.quick {
        (128, 5, vec!["bricks", "testpattern"])
    } else {
        (256, 9, vec!["bricks", "emblem", "fieldstone", "testpattern", "tiles"])
    };
    let plane = assets::resolve_model("plane")?;
    let clock = Clock::for_context(&context.info, &context.gl);
    let total = (material_names.len() * VIEWS.len() * entries.len()) as u64;
    let progress = indicatif::ProgressBar::new(total).with_style(
        indicatif::ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    progress.set_prefix("bench");
    eprintln!(
        "bench: {} techniques and variants × {} views × {} materials at {size}² on {}",
        entries.len(),
        VIEWS.len(),
        material_names.len(),
        context.info
    );

    let mut rows = Vec::new();
    let mut heat_maps = Vec::new();
    let mut truths = Vec::new();
    for name in &material_names {
        let material = Material::resolve(name)?;
        for &view in &VIEWS {
            let scene = Scene { camera: camera_at(view), ..Scene::default() };
            let mut references: HashMap<u32, Reference> = HashMap::new();
            let times =
                median_frame_ms(&mut renderer, &entries, &material, &plane, &scene, size, frames, clock)?;
            let base_time = times[texture];
            for (entry, time_ms) in entries.iter().zip(times) {
                let effect = entry.effect;
                progress.set_message(format!("{} {view}° {name}", entry.label));
                let depth_scale = default_f32(effect, "depth_scale").unwrap_or(0.06);
                let reference = match references.entry(depth_scale.to_bits()) {
                    std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
                    std::collections::hash_map::Entry::Vacant(e) => e.insert(reference(
                        &mut renderer,
                        bump,
                        &material,
                        &plane,
                        &scene,
                        size,
                        depth_scale,
                    )?),
                };
                if entry.label == "relief" && *name == material_names[0] {
                    truths.push((view, reference.color.clone()));
                }
                let values = &entry.values;
                let color = renderer.render_image(effect, &material, &plane, &scene, values, (size, size))?;
                let (flip, _) = crate::golden::flip(&reference.color, &color);
                let hit = renderer.render_float(
                    effect,
                    &material,
                    &plane,
                    &scene,
                    values,
                    (size, size),
                    OutputMode::Hit,
                )?;
                let tracer = hit.pixels().any(|p| p[3] > 0.0);
                let texels = material.height.width as f64;
                let (hit_error, fetches, errors) = if tracer {
                    let (stats, errors) = hit_errors(&hit, &reference.hits, texels);
                    (Some(stats), Some(fetch_stats(&hit)), Some(errors))
                } else {
                    (None, None, None)
                };
                if let (Some(errors), true, true) = (errors, view == 80.0, *name == material_names[0]) {
                    heat_maps.push((entry.label.replace(' ', "_"), errors));
                }
                rows.push(Row {
                    technique: entry.label.clone(),
                    view,
                    material: name.to_string(),
                    hit: hit_error,
                    flip: flip.mean as f64,
                    fetches,
                    time_ms,
                    time_ratio: time_ms / base_time,
                });
                progress.inc(1);
            }
        }
    }
    progress.finish_and_clear();

    csv.write(to_csv(&rows).as_bytes())?;
    let device = format!("{}, timed by {}", context.info, clock.describe());
    let mut table = table1(&entries, &rows, &device, options.quick);
    for (id, why) in &left_out {
        table.push_str(&format!("\n`{id}` is not measured: {why}.\n"));
    }
    if let Some(line) = prewarp_cost(&effects, &material_names, frames)? {
        table.push_str(&format!("\n{line}\n"));
    }
    md.write(table.as_bytes())?;
    chart.write_png(&chart_image(&rows)?)?;
    for (view, picture) in truths {
        Output::check(&out.join(format!("truth_{view}.png")), &[Format::Png])?.write_png(&picture)?;
    }
    for (id, errors) in heat_maps {
        let path = out.join(format!("error_{id}_80.png"));
        // One scale for every technique, so the maps compare: 0 to 8 texels.
        let title = format!("{id}, 80 deg, {}", material_names[0]);
        Output::check(&path, &[Format::Png])?.write_png(&heat_map(&errors, Some(8.0), "texels", &title))?;
    }
    Ok((rows, table))
}

/// The default of a float variable.
fn default_f32(effect: &Effect, name: &str) -> Option<f32> {
    effect.editable().find(|(n, _)| *n == name).map(|(_, e)| e.default.as_f32())
}

/// The exact hits of a picture of the plane and the ground-truth colour image: shaded on
/// the GPU by `src/bench/reference.frag` at those hits, with bump mapping's vertex shader,
/// textures and lighting, the normal map filtered as the tracers filter it.
fn reference(
    renderer: &mut Renderer,
    bump: &Effect,
    material: &Material,
    plane: &Mesh,
    scene: &Scene,
    size: u32,
    depth_scale: f32,
) -> Result<Reference> {
    let field = DepthField::from_height(&material.height);
    let rays = rays_on_plane(&scene.camera, size, depth_scale);
    let light = (scene.world.inverse() * scene.light.extend(1.0)).truncate().as_dvec3();
    let mut hits = Vec::with_capacity(rays.len());
    let mut texels = Vec::with_capacity(rays.len() * 4);
    for ray in &rays {
        let Some((a, r)) = *ray else {
            hits.push(None);
            texels.extend([NO_HIT; 4]);
            continue;
        };
        let hit = field.first_hit(a, r);
        // Light reaches the hit when the light's ray, entering the relief above it, meets
        // the surface first at the hit itself (the shaders take L at the polygon point).
        let polygon = glam::DVec3::new(2.0 * a.x - 1.0, 2.0 * a.y - 1.0, 0.0);
        let l = (light - polygon).normalize();
        let lit = if l.z <= 0.0 {
            0.0
        } else {
            let down = DVec2::new(l.x, l.y) / -l.z * depth_scale as f64;
            let first = field.first_hit(hit.uv - down * hit.depth, down);
            if first.depth < hit.depth - 1e-4 {
                0.0
            } else {
                1.0
            }
        };
        hits.push(Some(hit));
        texels.extend([hit.uv.x as f32, hit.uv.y as f32, lit, 1.0]);
    }
    let effect = reference_effect(bump, size, texels);
    let color = renderer.render_image(&effect, material, plane, scene, &Values::new(), (size, size))?;
    Ok(Reference { hits, color })
}

/// Bump mapping's effect with the ground-truth fragment shader and the hit map.
fn reference_effect(bump: &Effect, size: u32, texels: Vec<f32>) -> Effect {
    let mut effect = bump.clone();
    effect.id = "ground truth".into();
    let pass = &mut effect.passes[0];
    pass.fragment = ShaderSource::new(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("src/bench/reference.frag"),
        include_str!("reference.frag"),
    );
    let linear = SamplerState { filter: Filter::Linear, wrap: Wrap::Repeat, anisotropy: 1.0 };
    for t in pass.textures.iter_mut().filter(|t| t.uniform == "normal_map") {
        t.sampler = linear;
    }
    let unit = pass.textures.len() as u32;
    pass.textures.push(TextureBinding {
        uniform: "hit_map".into(),
        unit,
        source: TextureSource::Floats { width: size, height: size, data: std::sync::Arc::new(texels) },
        sampler: SamplerState { filter: Filter::Nearest, wrap: Wrap::Clamp, anisotropy: 1.0 },
    });
    effect.variables.push(Variable {
        name: "viewport".into(),
        kind: VariableKind::Predefined(Semantic::ViewportDimensions),
    });
    effect
}

/// Hit errors in texels where both the technique and the truth hit, and their picture.
fn hit_errors(hit: &FloatImage, truth: &[Option<Hit>], texels: f64) -> (HitError, FloatImage) {
    let mut picture = FloatImage { width: hit.width, height: hit.height, data: vec![NO_HIT; hit.data.len()] };
    let mut errors = Vec::new();
    for (k, (p, t)) in hit.pixels().zip(truth).enumerate() {
        let Some(t) = t else { continue };
        if p[0] == NO_HIT {
            continue;
        }
        let e = (DVec2::new(p[0] as f64, p[1] as f64) - t.uv).length() * texels;
        errors.push(e);
        picture.data[k * 4] = e as f32;
    }
    errors.sort_by(f64::total_cmp);
    let n = errors.len().max(1) as f64;
    let stats = HitError {
        mean: errors.iter().sum::<f64>() / n,
        p95: errors.get(errors.len() * 95 / 100).copied().unwrap_or(0.0),
        over_one: errors.iter().filter(|&&e| e > 1.0).count() as f64 / n,
    };
    (stats, picture)
}

/// Mean and maximum of the fetch counts (alpha of the hit output) over drawn pixels.
fn fetch_stats(hit: &FloatImage) -> (f64, f64) {
    let counts: Vec<f64> = hit.pixels().filter(|p| p[0] != NO_HIT).map(|p| p[3] as f64).collect();
    let n = counts.len().max(1) as f64;
    (counts.iter().sum::<f64>() / n, counts.iter().copied().fold(0.0, f64::max))
}

/// How frames are timed: `GL_TIME_ELAPSED` queries on a GPU that has them; on llvmpipe,
/// whose timer queries are unreliable (about 1/70 of wall time), `glFinish` and the wall
/// clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clock {
    TimerQuery,
    WallClock,
}

impl Clock {
    pub fn for_context(info: &crate::gl::GlInfo, gl: &glow::Context) -> Clock {
        let timer = gl.supported_extensions().contains("GL_ARB_timer_query");
        if timer && !info.renderer.contains("llvmpipe") {
            Clock::TimerQuery
        } else {
            Clock::WallClock
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Clock::TimerQuery => "GL_TIME_ELAPSED queries",
            Clock::WallClock => "glFinish + wall clock",
        }
    }
}

/// The median time of `frames` frames of each effect, in milliseconds. The effects take
/// turns frame by frame, so that a change in the machine's load falls on all of them alike.
#[allow(clippy::too_many_arguments)]
fn median_frame_ms(
    renderer: &mut Renderer,
    entries: &[Entry],
    material: &Material,
    mesh: &Mesh,
    scene: &Scene,
    size: u32,
    frames: usize,
    clock: Clock,
) -> Result<Vec<f64>> {
    let prepared = entries
        .iter()
        .map(|e| renderer.prepare(e.effect, material, mesh, &e.values))
        .collect::<Result<Vec<_>, _>>()?;
    let target = Framebuffer::new(renderer.gl(), size, size, ColorFormat::Rgba8)?;
    target.bind();
    let mut times = vec![Vec::with_capacity(frames); entries.len()];
    let gl = renderer.gl().clone();
    // SAFETY: a query object of the current context, deleted below.
    let query = match clock {
        Clock::TimerQuery => Some(unsafe { gl.create_query() }.map_err(anyhow::Error::msg)?),
        Clock::WallClock => None,
    };
    for round in 0..=frames {
        for (k, (entry, prepared)) in entries.iter().zip(&prepared).enumerate() {
            let start = Instant::now();
            // SAFETY: a query around one frame's commands, then waiting for its result.
            let ms = unsafe {
                if let Some(q) = query {
                    gl.begin_query(glow::TIME_ELAPSED, q);
                }
                renderer.draw(prepared, scene, &entry.values, size, size)?;
                match query {
                    Some(q) => {
                        gl.end_query(glow::TIME_ELAPSED);
                        gl.get_query_parameter_u32(q, glow::QUERY_RESULT) as f64 / 1e6
                    }
                    None => {
                        gl.finish();
                        start.elapsed().as_secs_f64() * 1000.0
                    }
                }
            };
            // Round 0 warms up (first use of the program and its textures).
            if round > 0 {
                times[k].push(ms);
            }
        }
    }
    if let Some(q) = query {
        // SAFETY: ours, no longer in use.
        unsafe { gl.delete_query(q) };
    }
    // SAFETY: unbinding our target.
    unsafe { renderer.gl().bind_framebuffer(glow::FRAMEBUFFER, None) };
    Ok(times
        .into_iter()
        .map(|mut t| {
            t.sort_by(f64::total_cmp);
            t[t.len() / 2]
        })
        .collect())
}

fn to_csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "technique,view_deg,material,hit_mean_texels,hit_p95_texels,hit_over_1_texel,flip_mean,fetches_mean,fetches_max,time_ms,time_ratio\n",
    );
    let opt = |v: Option<f64>| v.map(|v| format!("{v:.6}")).unwrap_or_default();
    for r in rows {
        s.push_str(&format!(
            "{},{},{},{},{},{},{:.6},{},{},{:.4},{:.4}\n",
            r.technique,
            r.view,
            r.material,
            opt(r.hit.map(|h| h.mean)),
            opt(r.hit.map(|h| h.p95)),
            opt(r.hit.map(|h| h.over_one)),
            r.flip,
            opt(r.fetches.map(|f| f.0)),
            opt(r.fetches.map(|f| f.1)),
            r.time_ms,
            r.time_ratio
        ));
    }
    s
}

/// Upper bounds of the scores 5, 4, 3 and 2 (anything larger scores 1): for speed, the
/// frame-time ratio to texture mapping (geometric mean over views and materials); for
/// quality, the mean FLIP against the ground-truth picture (over views and materials).
pub const SPEED_BOUNDS: [f64; 4] = [1.5, 3.0, 6.0, 12.0];
pub const QUALITY_BOUNDS: [f64; 4] = [0.04, 0.07, 0.10, 0.14];

/// The 1–5 score of `value` against `bounds`: 5 below the first, 4 below the second, …
pub fn score(value: f64, bounds: [f64; 4]) -> u8 {
    5 - bounds.iter().take_while(|&&b| value >= b).count() as u8
}

/// "5 if x < 1.5, 4 if < 3, …, else 1".
fn rule(name: &str, bounds: [f64; 4]) -> String {
    let rest: Vec<String> = (1..4).map(|k| format!("{} if < {}", 5 - k, bounds[k])).collect();
    format!("5 if {name} < {}, {}, else 1", bounds[0], rest.join(", "))
}

/// Relief texture mapping pre-warps on the CPU once per new eye, which its frame time (the
/// GPU's, the eye held still) leaves out: the warp's own median time on the first material,
/// beside texture mapping's frame, as a line for the table.
fn prewarp_cost(effects: &[Effect], materials: &[&str], runs: usize) -> Result<Option<String>> {
    use crate::render::prewarp::Relief;
    if !effects.iter().any(|e| e.id == "relief_texture") {
        return Ok(None);
    }
    let material = Material::resolve(materials[0])?;
    let plane = assets::resolve_model("plane")?;
    let relief = Relief::new(&plane, &material).map_err(anyhow::Error::msg)?;
    let mut times = Vec::new();
    for k in 0..runs.max(3) {
        let eye = camera_at(45.0).eye() + glam::Vec3::X * (k as f32 * 0.01);
        let start = Instant::now();
        let warped = relief.warp(&[&relief.color, &relief.color], eye, 0.06);
        times.push(start.elapsed().as_secs_f64() * 1000.0);
        std::hint::black_box(warped);
    }
    times.sort_by(f64::total_cmp);
    Ok(Some(format!(
        "`relief_texture`'s frame time leaves out its CPU pre-warp, done once per new eye: {:.1} ms (median of {}) \
         for colour and normals at {}x{} on this machine's CPU, single-threaded.",
        times[times.len() / 2],
        times.len(),
        relief.width,
        relief.height
    )))
}

/// The techniques as the bench measures them, against the ground truth of the *material's*
/// height field: one whose relief is baked from a model (dual-depth relief's teapot) is
/// measured on the material instead — its baker's one-layer case, front = 1 − h over a
/// solid floor — and labelled so; one that reads nothing of the material (parallax
/// scrolling's procedural layers) has no truth to meet and is left out, with the reason.
pub fn bench_forms(effects: Vec<Effect>) -> (Vec<Effect>, Vec<(String, String)>) {
    let mut kept = Vec::new();
    let mut left_out = Vec::new();
    for mut effect in effects {
        let sources = || effect.passes.iter().flat_map(|p| &p.textures).map(|t| &t.source);
        let reads_material = sources().any(|s| {
            !matches!(
                s,
                TextureSource::File(_)
                    | TextureSource::Floats { .. }
                    | TextureSource::Baked { model: Some(_), .. }
            )
        });
        let from_model = sources().any(|s| matches!(s, TextureSource::Baked { model: Some(_), .. }));
        if from_model {
            for pass in &mut effect.passes {
                for t in &mut pass.textures {
                    if let TextureSource::Baked { model: model @ Some(_), .. } = &mut t.source {
                        // The material tiles, as the ground truth does.
                        *model = None;
                        t.sampler.wrap = Wrap::Repeat;
                    }
                }
            }
            // At the depth every other technique is measured at.
            for v in &mut effect.variables {
                if let (true, VariableKind::Editable(e)) = (v.name == "depth_scale", &mut v.kind) {
                    e.default = crate::effect::Value::Float(0.06);
                }
            }
            effect.name = format!("{} (on the height field, depth 0.06)", effect.name);
            kept.push(effect);
        } else if reads_material {
            kept.push(effect);
        } else {
            left_out.push((
                effect.id.clone(),
                "it reads nothing of the material (its picture is its own), so there is no ground truth to meet"
                    .to_owned(),
            ));
        }
    }
    (kept, left_out)
}

fn table1(entries: &[Entry], rows: &[Row], renderer: &str, quick: bool) -> String {
    let yes = |b: bool| if b { "yes" } else { "no" };
    let mut s = String::new();
    s.push_str(&format!(
        "Table 1, measured ({renderer}; {}). Thesis columns from §8; measured columns against the exact ground truth on the plane.\n\n",
        if quick { "--quick: 2 materials, 128²" } else { "5 materials, 256²" }
    ));
    s.push_str("| technique | per-fragment lighting | speed (thesis) | single pass | quality (thesis) | correct parallax | frame time ÷ texture | fetches / pixel | hit error 45° (texels) | hit error 80° (texels) | > 1 texel at 80° | FLIP vs truth | speed (measured) | quality (measured) |\n");
    s.push_str("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for entry in entries {
        let effect = entry.effect;
        let mine: Vec<&Row> = rows.iter().filter(|r| r.technique == entry.label).collect();
        if mine.is_empty() {
            continue;
        }
        let n = mine.len() as f64;
        let ratio = (mine.iter().map(|r| r.time_ratio.max(1e-9).ln()).sum::<f64>() / n).exp();
        let flip = mine.iter().map(|r| r.flip).sum::<f64>() / n;
        let at = |view: f32, f: &dyn Fn(&HitError) -> f64| -> Option<f64> {
            let v: Vec<f64> =
                mine.iter().filter(|r| r.view == view).filter_map(|r| r.hit.as_ref().map(f)).collect();
            (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
        };
        let fetches: Vec<f64> = mine.iter().filter_map(|r| r.fetches.map(|f| f.0)).collect();
        let fmt =
            |v: Option<f64>, digits: usize| v.map(|v| format!("{v:.digits$}")).unwrap_or_else(|| "—".into());
        let thesis = effect.table1;
        s.push_str(&format!(
            "| {}{} (§{}) | {} | {} | {} | {} | {} | {:.2} | {} | {} | {} | {} | {:.4} | {} | {} |\n",
            effect.name,
            entry.label.strip_prefix(effect.id.as_str()).unwrap_or(""),
            effect.section,
            thesis.map(|t| yes(t.lighting)).unwrap_or("—"),
            thesis.map(|t| t.speed.to_string()).unwrap_or_else(|| "—".into()),
            thesis.map(|t| yes(t.single_pass)).unwrap_or("—"),
            thesis.map(|t| t.quality.to_string()).unwrap_or_else(|| "—".into()),
            thesis.map(|t| yes(t.parallax)).unwrap_or("—"),
            ratio,
            fmt((!fetches.is_empty()).then(|| fetches.iter().sum::<f64>() / fetches.len() as f64), 1),
            fmt(at(45.0, &|h| h.mean), 2),
            fmt(at(80.0, &|h| h.mean), 2),
            at(80.0, &|h| h.over_one * 100.0).map(|v| format!("{v:.0} %")).unwrap_or_else(|| "—".into()),
            flip,
            score(ratio, SPEED_BOUNDS),
            score(flip, QUALITY_BOUNDS),
        ));
    }
    s.push_str(&format!(
        "\nMeasured scores: speed from the frame-time ratio r to texture mapping (geometric mean over views and \
         materials): {}. Quality from the mean FLIP f of the colour image against the ground-truth picture (over \
         views and materials): {}. Hit errors are means over materials of the per-picture mean distance, in texels, \
         between the texture coordinate a technique shades and the exact one; texture and bump mapping find no hit \
         and are scored on the picture alone.\n",
        rule("r", SPEED_BOUNDS),
        rule("f", QUALITY_BOUNDS)
    ));
    for (fast, reference) in COMPARISONS {
        if let Some(line) = compare(rows, fast, reference, 80.0) {
            s.push_str(&format!("\n{line}\n"));
        }
    }
    s
}

/// One technique against another at `view`, from the rows: mean hit error and mean fetches
/// per pixel (means over materials), and the fetch ratio.
pub fn compare(rows: &[Row], fast: &str, reference: &str, view: f32) -> Option<String> {
    let stats = |label: &str| -> Option<(f64, f64)> {
        let mine: Vec<&Row> = rows.iter().filter(|r| r.technique == label && r.view == view).collect();
        let n = mine.len() as f64;
        let hit = mine.iter().map(|r| r.hit.map(|h| h.mean)).sum::<Option<f64>>()? / n;
        let fetches = mine.iter().map(|r| r.fetches.map(|f| f.0)).sum::<Option<f64>>()? / n;
        (!mine.is_empty()).then_some((hit, fetches))
    };
    let ((fh, ff), (rh, rf)) = (stats(fast)?, stats(reference)?);
    Some(format!(
        "`{fast}` against `{reference}` at {view}°: hit error {fh:.2} vs {rh:.2} texels ({}), {ff:.1} vs {rf:.1} \
         fetches per pixel (ratio {:.2}).",
        if fh <= rh { "as accurate or better" } else { "less accurate" },
        ff / rf
    ))
}

/// Error against cost: one point per technique and view (mean over materials), log scales.
fn chart_image(rows: &[Row]) -> Result<RgbaImage> {
    use plotters::prelude::*;
    // No system fonts: the chart's text uses a font compiled into the program.
    let _ =
        plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
    let (w, h) = (900u32, 560u32);
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    let mut points: Vec<(String, f32, f64, f64)> = Vec::new();
    let mut techniques: Vec<String> = Vec::new();
    for r in rows {
        if !techniques.contains(&r.technique) {
            techniques.push(r.technique.clone());
        }
    }
    for t in &techniques {
        for &view in &VIEWS {
            let sel: Vec<&Row> =
                rows.iter().filter(|r| &r.technique == t && r.view == view && r.hit.is_some()).collect();
            if sel.is_empty() {
                continue;
            }
            let n = sel.len() as f64;
            let ratio = (sel.iter().map(|r| r.time_ratio.max(1e-9).ln()).sum::<f64>() / n).exp();
            let err = sel.iter().map(|r| r.hit.map(|h| h.mean).unwrap_or(0.0)).sum::<f64>() / n;
            points.push((t.clone(), view, ratio, err.max(1e-3)));
        }
    }
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        let fail = |e: &dyn std::fmt::Display| anyhow::anyhow!("cannot draw the chart: {e}");
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let x_max = points.iter().map(|p| p.2).fold(2.0, f64::max) * 1.3;
        let y_max = points.iter().map(|p| p.3).fold(1.0, f64::max) * 2.0;
        let mut chart = ChartBuilder::on(&root)
            .caption("Hit error against cost (one point per technique and view)", ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d((0.5f64..x_max).log_scale(), (1e-3f64..y_max).log_scale())
            .map_err(|e| fail(&e))?;
        chart
            .configure_mesh()
            .x_desc("frame time / texture mapping's")
            .y_desc("mean hit error (texels)")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| fail(&e))?;
        for (k, t) in techniques.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            let mine: Vec<(f64, f64, f32)> =
                points.iter().filter(|p| &p.0 == t).map(|p| (p.2, p.3, p.1)).collect();
            if mine.is_empty() {
                continue;
            }
            chart
                .draw_series(LineSeries::new(mine.iter().map(|p| (p.0, p.1)), color.stroke_width(1)))
                .map_err(|e| fail(&e))?
                .label(t.as_str())
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
            chart
                .draw_series(mine.iter().map(|p| {
                    EmptyElement::at((p.0, p.1))
                        + Circle::new((0, 0), 5, color.filled())
                        + Text::new(format!("{:.0}°", p.2), (7, -14), ("sans-serif", 12))
                }))
                .map_err(|e| fail(&e))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| fail(&e))?;
        root.present().map_err(|e| fail(&e))?;
    }
    let rgb = image::RgbImage::from_raw(w, h, buffer).context("chart buffer")?;
    Ok(image::DynamicImage::ImageRgb8(rgb).to_rgba8())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scores_follow_their_bounds_and_the_rule_says_so() {
        assert_eq!(score(1.0, SPEED_BOUNDS), 5);
        assert_eq!(score(1.5, SPEED_BOUNDS), 4);
        assert_eq!(score(5.9, SPEED_BOUNDS), 3);
        assert_eq!(score(100.0, SPEED_BOUNDS), 1);
        assert_eq!(score(0.033, QUALITY_BOUNDS), 5);
        assert_eq!(score(0.12, QUALITY_BOUNDS), 2);
        assert_eq!(rule("r", SPEED_BOUNDS), "5 if r < 1.5, 4 if < 3, 3 if < 6, 2 if < 12, else 1");
    }
}
