//! `relieflab bench bake`: the cone bakers' speed — the fast search against the brute force
//! on the same inputs in one run (the speed-up is a ratio, robust to a shared machine), and
//! the fast bakers at the sizes the targets name.

use std::time::Instant;

use anyhow::{bail, Result};
use image::{imageops, ImageBuffer, Luma};

use crate::assets::bakers::cells::stored;
use crate::assets::bakers::cone::{cone_map_brute_force, cone_ratios};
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

/// Runs the measurements on `material` (`quick`: smaller sizes, for tests).
pub fn run(material: &str, quick: bool) -> Result<(Vec<BakeRow>, String)> {
    let material = Material::resolve(material)?;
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
                same: Some(reference.iter().zip(&found).all(|(r, f)| stored(*r) == stored(*f))),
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
    let text = table(&material.name, &rows);
    Ok((rows, text))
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
