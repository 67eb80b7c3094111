//! The windowed path (glutin-winit) draws what the headless path (EGL device) draws: the
//! same `Renderer` on a window's framebuffer. Runs under the session's display, or under
//! `xvfb-run` when there is none (CI installs Xvfb for this).

mod common;

use std::process::Command;

use relieflab::golden::{self, flip, Tolerance};
use relieflab::render::{Scene, Values, View};

/// Runs `relieflab show` with `args` under the display or Xvfb; None when neither exists
/// outside CI (a skip).
fn show(args: &[&str]) -> Option<std::process::Output> {
    let exe = env!("CARGO_BIN_EXE_relieflab");
    let has_display = std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    let output = if has_display {
        Command::new(exe).args(args).output().unwrap()
    } else if Command::new("xvfb-run").arg("--help").output().is_ok() {
        Command::new("xvfb-run").args(["-a", "-s", "-screen 0 640x480x24", exe]).args(args).output().unwrap()
    } else if std::env::var_os("CI").is_some() {
        // .ci/run installs Xvfb: a skip there would hide a broken window path.
        panic!("CI is set but there is no display and no xvfb-run: the window test cannot run");
    } else {
        eprintln!("SKIPPED: no display and no xvfb-run (apt-get install xvfb); .ci/run installs it");
        return None;
    };
    assert!(output.status.success(), "show failed: {}", String::from_utf8_lossy(&output.stderr));
    Some(output)
}

/// `id` on `material` on the plane from `view` (framed as `show` frames it), offscreen.
fn offscreen(id: &str, material: &str, view: View, size: (u32, u32)) -> image::RgbaImage {
    let (_context, mut renderer) = common::renderer();
    let effect = common::technique(id);
    let material = relieflab::assets::Material::resolve(material).unwrap();
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    let scene = Scene { camera: view.framing(&mesh), ..Scene::default() };
    renderer.render_image(&effect, &material, &mesh, &scene, &Values::new(), size).unwrap()
}

#[test]
fn a_window_shows_the_same_picture_as_offscreen_rendering() {
    let dir = common::scratch("window");
    let shot = dir.join("window.png");
    let whole = dir.join("whole.png");
    let args = [
        "show",
        "--technique",
        "bump",
        "--material",
        "tiles",
        "--view",
        "oblique",
        "--size",
        "720",
        "--frames",
        "3",
        "--screenshot",
        shot.to_str().unwrap(),
        "--window-screenshot",
        whole.to_str().unwrap(),
    ];
    if show(&args).is_none() {
        return;
    }
    // The screenshot is the 3D view: what the panels leave of the window.
    let window = image::open(&shot).unwrap().to_rgba8();
    let (w, h) = window.dimensions();
    assert!(w > 100 && w < 720 && h == 720, "{w}x{h}");

    let offscreen = offscreen("bump", "tiles", View::Oblique, (w, h));
    let (stats, _) = flip(&offscreen, &window);
    eprintln!("window vs offscreen: {stats:?}");
    // The same driver draws both; allow for a different default-framebuffer format.
    let tolerance = Tolerance::flip(0.01, 0.1);
    assert!(stats.mean <= tolerance.mean && stats.p99 <= tolerance.p99, "window vs offscreen: {stats:?}");
    // The whole window holds the workspace panels beside the view, and the view itself.
    let whole = image::open(&whole).unwrap().to_rgba8();
    assert_eq!(whole.dimensions(), (720, 720));
    let x0 = (0..720 - w)
        .find(|&x| (0..h).all(|y| whole.get_pixel(x, y) == window.get_pixel(0, y)))
        .expect("the view is in the window");
    assert!(x0 > 100, "no panel to the left of the view ({x0})");
    let inside = image::imageops::crop_imm(&whole, x0, 0, w, h).to_image();
    assert_eq!(golden::pixel_difference(&inside, &window).0, 0, "the view in the window is the screenshot");
}

#[test]
fn every_technique_draws_in_the_window() {
    let dir = common::scratch("window-all");
    let glsl = common::root().join("glsl");
    let catalog = relieflab::effect::manifest::catalog(&glsl).unwrap();
    for effect in &catalog.effects {
        let shot = dir.join(format!("{}.png", effect.id));
        let args = [
            "show",
            "-t",
            &effect.id,
            "--size",
            "96",
            "--frames",
            "3",
            "--screenshot",
            shot.to_str().unwrap(),
        ];
        if show(&args).is_none() {
            return;
        }
        let img = image::open(&shot).unwrap().to_rgba8();
        let (_, spread) = relieflab::golden::luminance_stats(&img, 0, 96);
        assert!(spread > 5.0, "{}: the window shows a blank picture", effect.id);
    }
}

#[test]
fn the_split_view_shows_two_techniques_with_one_camera() {
    let dir = common::scratch("window-split");
    let shot = dir.join("split.png");
    let args = [
        "show",
        "-t",
        "relief",
        "--split",
        "pom",
        "--view",
        "grazing",
        "--size",
        "900",
        "--frames",
        "3",
        "--screenshot",
        shot.to_str().unwrap(),
    ];
    if show(&args).is_none() {
        return;
    }
    let view = image::open(&shot).unwrap().to_rgba8();
    let (w, h) = view.dimensions();
    for (id, x, hw) in [("relief", 0, w / 2), ("pom", w / 2, w - w / 2)] {
        let half = image::imageops::crop_imm(&view, x, 0, hw, h).to_image();
        let offscreen = offscreen(id, "bricks", View::Grazing, (hw, h));
        let (stats, _) = flip(&offscreen, &half);
        assert!(stats.mean <= 0.01 && stats.p99 <= 0.1, "{id} half vs offscreen: {stats:?}");
    }
}
