//! `relieflab bench bake`: the cone bakers' speed — the fast search against the brute force
//! on the same inputs in one run (the speed-up is a ratio, robust to a shared machine), and
//! the fast bakers at the sizes the targets name.

use std::time::Instant;

use anyhow::{bail, Result};
use image::{imageops, ImageBuffer, Luma};

use crate::assets::bakers::cells::stored;
use crate::assets::bakers::cone::{cone_map_brute_force, cone_ratios, cone_ratios_by_search};
use crate::assets::bakers::relaxed_cone::{relaxed_cone_brute_force, relaxed_cone_ratios};
use crate::assets::bakers::Progress;
use crate::assets::{HeightMap, Material};

/// One measurement.
#[derive(Debug, Clone)]
pub struct BakeRow {
    pub baker: &'static str,
    pub size: u32,
    /// Seconds; None where the brute force was not run.
    pub brute_force: Option<f64>,
    pub fast: f64,
    /// Whether both gave the same stored map (None: only the fast one ran).
    pub same: Option<bool>,
    /// The time the issue allows the fast baker at this size, if it names one.
    pub target: Option<f64>,
}

/// The material's height field resampled to `size`² (bilinear), as a baker input.
pub fn resized(height: &HeightMap, size: u32) -> HeightMap {
    let img: ImageBuffer<Luma<f32>, Vec<f32>> =
        ImageBuffer::from_raw(height.width, height.height, height.data.clone())
            .expect("sized by its own fields");
    let out = imageops::resize(&img, size, size, imageops::FilterType::Triangle);
    HeightMap { width: size, height: size, data: out.into_raw() }
}

fn time<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let start = Instant::now();
    let value = f();
    (value, start.elapsed().as_secs_f64())
}

type Ratios = fn(&HeightMap, &Progress) -> Vec<f64>;

/// Whether two bakes of cone ratios store the same map (byte for byte once encoded).
fn same_maps(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(r, f)| stored(*r) == stored(*f))
}

/// Runs the measurements on `material` (a height-map image, a material folder or a
/// built-in's name: [`Material::resolve_field`]; `quick`: smaller sizes, for tests).
pub fn run(material: &str, quick: bool) -> Result<(Vec<BakeRow>, String)> {
    let (material, _) = Material::resolve_field(material)?;
    let bakers: [(&'static str, Ratios, Ratios); 2] = [
        ("cone", |h, _| cone_map_brute_force(h), cone_ratios),
        ("relaxed_cone", |h, _| relaxed_cone_brute_force(h), relaxed_cone_ratios),
    ];
    let compared: &[u32] = if quick { &[32, 64] } else { &[128, 256] };
    let mut rows = Vec::new();
    for &size in compared {
        let input = resized(&material.height, size);
        for (baker, brute, fast) in bakers {
            let (reference, brute_s) = time(|| brute(&input, &Progress::quiet()));
            let (found, fast_s) = time(|| fast(&input, &Progress::quiet()));
            rows.push(BakeRow {
                baker,
                size,
                brute_force: Some(brute_s),
                fast: fast_s,
                same: Some(same_maps(&reference, &found)),
                target: None,
            });
        }
    }
    // The targets: conservative 1024² in 3 s, relaxed 512² in 10 s.
    // (A quick run times smaller sizes and claims no target.)
    let targets: [(usize, u32, Option<f64>); 2] =
        if quick { [(0, 128, None), (1, 128, None)] } else { [(0, 1024, Some(3.0)), (1, 512, Some(10.0))] };
    for (k, size, target) in targets {
        let (baker, _, fast) = bakers[k];
        let input = resized(&material.height, size);
        let (_, fast_s) = time(|| fast(&input, &Progress::quiet()));
        rows.push(BakeRow { baker, size, brute_force: None, fast: fast_s, same: None, target });
    }
    if rows.iter().any(|r| r.same == Some(false)) {
        bail!("the fast and brute-force bakers disagree:\n{}", table(&material.name, &rows));
    }
    let mut text = table(&material.name, &rows);
    text.push('\n');
    text.push_str(&shapes(quick)?);
    Ok((rows, text))
}

/// Height fields of every shape a student may bring, generated at `n`²: the built-in
/// materials, a hemisphere, low waves, white noise, a single spike, a constant, a ramp,
/// terraces, and six the issue did not name that measured slower than all of those: one low
/// bump per quarter of the tile and a pyramid (README, "On fields the bench does not
/// hold"), and one wave along the diagonal, rings about the centre, an egg crate and a wide
/// Gaussian blob (README, "Four fields the bench had not seen"). A baker's time
/// should depend on the size, not the shape: the worst of these is what the table shows.
pub fn shaped_fields(n: u32) -> Result<Vec<(&'static str, HeightMap)>> {
    use std::f32::consts::TAU;
    let field = |f: &dyn Fn(f32, f32) -> f32| HeightMap {
        width: n,
        height: n,
        data: (0..n * n)
            .map(|k| {
                let (x, y) = ((k % n) as f32 + 0.5, (k / n) as f32 + 0.5);
                f(x / n as f32, y / n as f32).clamp(0.0, 1.0)
            })
            .collect(),
    };
    // A fixed generator, so that the noise is the same in every run.
    let noise = |u: f32, v: f32| {
        let (i, j) = ((u * n as f32) as u32, (v * n as f32) as u32);
        let mut h = i.wrapping_mul(0x9E37_79B1) ^ j.wrapping_mul(0x85EB_CA77);
        h ^= h >> 15;
        h = h.wrapping_mul(0x2C1B_3C6D);
        h ^= h >> 12;
        (h & 0xFFFF) as f32 / 65535.0
    };
    Ok(vec![
        ("emblem", resized(&Material::resolve("emblem")?.height, n)),
        ("bricks", resized(&Material::resolve("bricks")?.height, n)),
        ("hemisphere", field(&|u, v| (0.16 - (u - 0.5).powi(2) - (v - 0.5).powi(2)).max(0.0).sqrt() / 0.4)),
        ("waves", field(&|u, v| 0.5 + 0.25 * (u * TAU * 3.0).sin() * (v * TAU * 2.0).cos())),
        ("white noise", field(&noise)),
        (
            "spike",
            field(&|u, v| {
                if (u - 0.5).abs() < 0.5 / n as f32 && (v - 0.5).abs() < 0.5 / n as f32 {
                    1.0
                } else {
                    0.0
                }
            }),
        ),
        ("constant", field(&|_, _| 0.5)),
        ("ramp", field(&|u, _| u)),
        ("terraces", field(&|u, v| ((u + v) * 4.0).floor() / 8.0)),
        ("low bumps", field(&|u, v| 0.5 + 0.45 * (u * TAU).sin() * (v * TAU).sin())),
        ("pyramid", field(&|u, v| 1.0 - 2.0 * (u - 0.5).abs().max((v - 0.5).abs()))),
        ("diagonal wave", field(&|u, v| 0.5 + 0.45 * ((u + v) * TAU).sin())),
        ("rings", field(&|u, v| 0.5 + 0.45 * ((u - 0.5).hypot(v - 0.5) * TAU).cos())),
        ("egg crate", field(&|u, v| 0.5 + 0.225 * ((u * TAU).sin() + (v * TAU).sin()))),
        ("blob", field(&|u, v| (-((u - 0.5).powi(2) + (v - 0.5).powi(2)) / 0.08).exp())),
    ])
}

/// The fast bakers on every shape of [`shaped_fields`] (1024², or 128² quick), with the
/// median and the worst beside the targets; first checked against the brute force on the
/// same shapes at a size it can run (128², or 32² quick).
fn shapes(quick: bool) -> Result<String> {
    // `cone by search`: the pyramid search the cone baker used before, beside the one
    // transform per level it runs now on square fields (the same map), to show the
    // difference a shape makes to each.
    let bakers: [(&'static str, Ratios, Ratios, f64); 3] = [
        ("cone", |h, _| cone_map_brute_force(h), cone_ratios, 1.0),
        ("cone by search", |h, _| cone_map_brute_force(h), cone_ratios_by_search, 1.0),
        ("relaxed_cone", |h, _| relaxed_cone_brute_force(h), relaxed_cone_ratios, 3.0),
    ];
    let (small, n, rounds) = if quick { (32, 128, 1) } else { (128, 1024, 3) };
    let runs =
        if rounds == 1 { "one run each".to_string() } else { format!("the least of {rounds} runs each") };
    for (name, field) in shaped_fields(small)? {
        for (baker, brute, fast, _) in bakers {
            let (a, b) = (brute(&field, &Progress::quiet()), fast(&field, &Progress::quiet()));
            if !same_maps(&a, &b) {
                bail!("the fast and brute-force {baker} bakers disagree on `{name}` at {small}²");
            }
        }
    }
    let fields = shaped_fields(n)?;
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); bakers.len()];
    let mut s = format!(
        "The fast bakers on fields of every shape at {n}² (seconds, wall clock, {runs}; the same maps as \
         the brute force on each shape at {small}²):\n\n| field |"
    );
    for (baker, ..) in &bakers {
        s += &format!(" {baker} |");
    }
    s += "\n|---|";
    s += &"---:|".repeat(bakers.len());
    s += "\n";
    for (name, field) in &fields {
        s += &format!("| {name} |");
        for (k, (_, _, fast, _)) in bakers.iter().enumerate() {
            // The least of a few runs: on a shared machine one run's time is the shape's
            // plus whatever ran beside it, and the worst of eleven such would show the noise.
            let t =
                (0..rounds).map(|_| time(|| fast(field, &Progress::quiet())).1).fold(f64::INFINITY, f64::min);
            times[k].push(t);
            s += &format!(" {t:.3} |");
        }
        s += "\n";
    }
    for (label, pick) in [("median", 0usize), ("worst", 1)] {
        s += &format!("| **{label}** |");
        for t in &times {
            let mut sorted = t.clone();
            sorted.sort_by(f64::total_cmp);
            let v = if pick == 0 { sorted[sorted.len() / 2] } else { sorted[sorted.len() - 1] };
            s += &format!(" **{v:.3}** |");
        }
        s += "\n";
    }
    if !quick {
        s += "| target (worst) |";
        for (k, (_, _, _, target)) in bakers.iter().enumerate() {
            let worst = times[k].iter().copied().fold(0.0, f64::max);
            s += &format!(" ≤ {target:.0} s: {} |", if worst <= *target { "met" } else { "missed" });
        }
        s += "\n";
    }
    Ok(s)
}

/// The rows as a Markdown table.
pub fn table(material: &str, rows: &[BakeRow]) -> String {
    let mut s = format!(
        "Cone bakers on `{material}` resampled to N², {} threads (seconds, wall clock):\n\n",
        rayon::current_num_threads()
    );
    s += "| baker | N² | brute force | fast | speed-up | same map | target |\n";
    s += "|---|---:|---:|---:|---:|---|---|\n";
    for r in rows {
        let brute = r.brute_force.map_or("–".to_owned(), |b| format!("{b:.2}"));
        let speedup = r.brute_force.map_or("–".to_owned(), |b| format!("{:.0}×", b / r.fast));
        let same = r.same.map_or("–", |s| if s { "yes" } else { "NO" });
        let target = r.target.map_or("–".to_owned(), |t| {
            format!("≤ {t:.0} s: {}", if r.fast <= t { "met" } else { "missed" })
        });
        s += &format!(
            "| {} | {} | {brute} | {:.3} | {speedup} | {same} | {target} |\n",
            r.baker, r.size, r.fast
        );
    }
    s
}
