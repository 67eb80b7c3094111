//! The probe and `relieflab inspect`: what the shaders themselves report at a pixel, on a
//! height field made here (no built-in material), checked against the `hit` output of the
//! same pixel and against the geometry of the ray.

mod common;

use glam::Vec2;
use image::{Rgba, RgbaImage};
use relieflab::assets::{self, Material};
use relieflab::render::{FetchKind, OutputMode, Scene, Values, View};

/// A field of this test's own: low waves, a ridge and a narrow spike (a thin feature a
/// linear search can step over), 128².
fn material(dir: &std::path::Path) -> Material {
    let n = 128;
    let height = RgbaImage::from_fn(n, n, |x, y| {
        let (u, v) = (x as f32 / n as f32, y as f32 / n as f32);
        let waves = 0.35 + 0.2 * (u * 9.0).sin() * (v * 7.0).cos();
        let ridge = if (u - 0.62).abs() < 0.05 { 0.4 } else { 0.0 };
        let spike = if (u - 0.3).abs() < 0.012 && (v - 0.5).abs() < 0.3 { 0.55 } else { 0.0 };
        let h = ((waves + ridge + spike).clamp(0.0, 1.0) * 255.0) as u8;
        Rgba([h, h, h, 255])
    });
    let color = RgbaImage::from_fn(n, n, |x, y| Rgba([(x * 2) as u8, (y * 2) as u8, 120, 255]));
    std::fs::create_dir_all(dir).unwrap();
    height.save(dir.join("height.png")).unwrap();
    color.save(dir.join("color.png")).unwrap();
    Material::load(dir).unwrap()
}

#[test]
fn the_probe_reports_what_the_hit_output_counts_and_every_sample_lies_on_the_ray() {
    let dir = common::scratch("probe");
    let material = material(&dir.join("waves"));
    let plane = assets::resolve_model("plane").unwrap();
    let (_context, mut renderer) = common::renderer();
    let size = (96, 96);
    for (id, view) in [
        ("relief", View::Oblique),
        ("relief", View::Grazing),
        ("pom", View::Oblique),
        ("cone_step", View::Grazing),
        ("relaxed_cone", View::Oblique),
        ("steep_parallax", View::Oblique),
        ("max_mip", View::Grazing),
        ("qdm", View::Oblique),
    ] {
        let effect = common::technique(id);
        let mut values = Values::new();
        if let Ok((name, value)) = effect.parse_assignment("self_shadow=true") {
            values.insert(name, value);
        }
        let scene = Scene { camera: view.framing_at(&plane, 1.0), ..Scene::default() };
        let hits = renderer
            .render_float(&effect, &material, &plane, &scene, &values, size, OutputMode::Hit)
            .unwrap();
        for pixel in [(48, 48), (20, 70), (75, 30), (60, 90)] {
            let at = format!("{id} at {view:?}, pixel {pixel:?}");
            let i = relieflab::inspect::inspect(
                &mut renderer,
                &effect,
                &material,
                &plane,
                &scene,
                &values,
                size,
                pixel,
            )
            .unwrap();
            let k = ((pixel.1 * size.0 + pixel.0) * 4) as usize;
            let exr = &hits.data[k..k + 4];
            let hit = i.probed.hit.unwrap_or_else(|| panic!("{at}: nothing drawn"));
            // The same pixel as the hit output, and as many fetches as it counts.
            assert_eq!(&hit[..], exr, "{at}: the probe's hit is not the hit output's");
            assert_eq!(i.probed.fetches.len(), hit[3] as usize, "{at}: fetches reported vs counted");
            let ray = i.probed.ray.unwrap();
            // Every view-ray sample on the ray, every shadow sample on the light's ray
            // through the hit.
            let on_view = |uv: Vec2, d: f32| (uv - (ray.entry + ray.step * d)).length();
            for f in &i.probed.fetches {
                if f.kind == FetchKind::Shadow {
                    continue;
                }
                assert!(on_view(f.uv, f.ray_depth) < 1e-4, "{at}: {f:?} is not on the ray {ray:?}");
            }
            let hit_uv = Vec2::new(hit[0], hit[1]);
            assert!(on_view(hit_uv, hit[2]) < 1e-4, "{at}: the hit is not on the ray");
            let shadow: Vec<_> = i.probed.fetches.iter().filter(|f| f.kind == FetchKind::Shadow).collect();
            if shadow.len() >= 2 {
                // On one line through the hit (at the hit's depth, the hit's uv).
                let (a, b) = (shadow[0], shadow[shadow.len() - 1]);
                let per_depth = (b.uv - a.uv) / (b.ray_depth - a.ray_depth);
                for f in &shadow {
                    let expect = a.uv + per_depth * (f.ray_depth - a.ray_depth);
                    assert!((f.uv - expect).length() < 1e-4, "{at}: shadow sample off the light's ray");
                }
                let at_hit = a.uv + per_depth * (hit[2] - a.ray_depth);
                assert!((at_hit - hit_uv).length() < 1e-3, "{at}: the light's ray misses the hit");
            }
            // The CSV: a header, one row per fetch, then the hit and the truth.
            let csv = i.csv();
            let rows: Vec<&str> = csv.lines().collect();
            assert_eq!(rows[0], "index,kind,u,v,ray_depth,map_depth");
            assert_eq!(rows.len(), 1 + i.probed.fetches.len() + 2, "{at}");
            assert!(rows[rows.len() - 2].split(',').nth(1) == Some("hit"));
            assert!(rows[rows.len() - 1].split(',').nth(1) == Some("truth"));
            check_search(id, &at, &i.probed.fetches, hit[2], &effect);
        }
    }
}

/// The search's own shape: relief's linear samples evenly spaced in depth, its binary
/// halvings halving; the reported hit one of the depths sampled (relief, cones) or between
/// the last two (POM's secant).
fn check_search(
    id: &str,
    at: &str,
    fetches: &[relieflab::render::probe::Fetch],
    hit: f32,
    effect: &relieflab::effect::Effect,
) {
    let view: Vec<_> = fetches.iter().filter(|f| f.kind != FetchKind::Shadow).collect();
    let int =
        |name: &str| effect.editable().find(|(n, _)| *n == name).map(|(_, e)| e.default.as_f32()).unwrap();
    match id {
        "relief" => {
            let n = int("linear_steps");
            let linear: Vec<f32> =
                view.iter().filter(|f| f.kind == FetchKind::Linear).map(|f| f.ray_depth).collect();
            for (k, d) in linear.iter().enumerate() {
                assert!(
                    (d - (k + 1) as f32 / n).abs() < 1e-6,
                    "{at}: linear sample {k} at depth {d}, not {}/{n}",
                    k + 1
                );
            }
            let binary: Vec<f32> =
                view.iter().filter(|f| f.kind == FetchKind::Binary).map(|f| f.ray_depth).collect();
            assert_eq!(binary.len() as f32, int("binary_steps"), "{at}: binary steps");
            let last = *linear.last().unwrap();
            assert!(
                (binary[0] - (last - 0.5 / n)).abs() < 1e-6,
                "{at}: the first halving is not mid-bracket"
            );
            for k in 1..binary.len() {
                let step = (binary[k] - binary[k - 1]).abs();
                let expected = 0.5 / n / 2f32.powi(k as i32);
                assert!((step - expected).abs() < 1e-6, "{at}: halving {k} moved {step}, not {expected}");
            }
            assert!(
                view.iter().any(|f| (f.ray_depth - hit).abs() < 1e-7),
                "{at}: the hit is no sampled depth"
            );
        }
        "cone_step" | "relaxed_cone" => {
            assert!(view.iter().any(|f| f.kind == FetchKind::Cone), "{at}: no cone step");
            assert!(
                view.iter().any(|f| (f.ray_depth - hit).abs() < 1e-7),
                "{at}: the hit is no sampled depth"
            );
            // Cone steps only ever go down.
            let cones: Vec<f32> =
                view.iter().filter(|f| f.kind == FetchKind::Cone).map(|f| f.ray_depth).collect();
            assert!(cones.windows(2).all(|w| w[1] >= w[0]), "{at}: cone steps went back up: {cones:?}");
        }
        "max_mip" | "qdm" => {
            // The walk only ever goes down, one node read per step.
            let nodes: Vec<f32> =
                view.iter().filter(|f| f.kind == FetchKind::Cone).map(|f| f.ray_depth).collect();
            assert!(!nodes.is_empty(), "{at}: no node read");
            assert!(nodes.windows(2).all(|w| w[1] >= w[0]), "{at}: the walk went back up: {nodes:?}");
            // The hit is at or after the last node read (the patch, or the halvings, below it).
            assert!(hit >= *nodes.last().unwrap() - 1e-6, "{at}: hit {hit} above the last node {nodes:?}");
            // Neither reads the height map: max_mip solves the cell's patch, QDM's halvings
            // (Drobot's refinement) evaluate it from the corners its node read brought.
            assert!(view.iter().all(|f| f.kind == FetchKind::Cone), "{at}: a read that is no node's");
        }
        "pom" => {
            let last = view.len() - 1;
            let (before, now) = (view[last.saturating_sub(1)].ray_depth, view[last].ray_depth);
            assert!(
                hit >= before - 1e-6 && hit <= now + 1e-6,
                "{at}: the secant's hit {hit} is not between {before} and {now}"
            );
        }
        _ => {
            // Steep parallax shades where its last step stopped.
            let last = view.last().unwrap();
            assert!((last.ray_depth - hit).abs() < 1e-5, "{at}: the hit is not the last step");
        }
    }
}

#[test]
fn inspect_writes_a_plot_and_the_csv_and_refuses_what_it_cannot_probe() {
    let dir = common::scratch("inspect-cli");
    let bin = env!("CARGO_BIN_EXE_relieflab");
    let (plot, csv) = (dir.join("ray.png"), dir.join("ray.csv"));
    let out = std::process::Command::new(bin)
        .args(["inspect", "-t", "relief", "--view", "80", "--size", "128", "--pixel", "64,64", "-o"])
        .arg(&plot)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let picture = image::open(&plot).unwrap().to_rgba8();
    let (_, spread) = relieflab::picture::luminance_stats(&picture, 0, picture.width());
    assert!(spread > 20.0, "the plot looks blank");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("index,kind,u,v,ray_depth,map_depth\n") && text.contains(",linear,"));
    for (args, says) in [
        (vec!["inspect", "-t", "bump", "--pixel", "10,10"], "reports no fetches"),
        (vec!["inspect", "-t", "relief", "--size", "64", "--pixel", "64,3"], "outside the 64×64 picture"),
        (vec!["inspect", "-t", "relief", "--pixel", "x"], "--pixel takes X,Y"),
    ] {
        let out = std::process::Command::new(bin).args(&args).current_dir(&dir).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && stderr.contains(says), "{args:?}: {stderr}");
    }
}
