//! The windowed path (glutin-winit) draws what the headless path (EGL device) draws: the
//! same `Renderer` on a window's framebuffer. Runs under the session's display, or under
//! `xvfb-run` when there is none (CI installs Xvfb for this).

mod common;

use std::process::Command;

use relieflab::golden::{flip, Tolerance};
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
        "128",
        "--frames",
        "2",
        "--screenshot",
        shot.to_str().unwrap(),
        "--window-screenshot",
        whole.to_str().unwrap(),
    ];
    if show(&args).is_none() {
        return;
    }
    let window = image::open(&shot).unwrap().to_rgba8();
    assert_eq!(window.dimensions(), (128, 128));

    let (_context, mut renderer) = common::renderer();
    let scene = Scene { camera: View::Oblique.camera(), ..Scene::default() };
    let offscreen = common::render(&mut renderer, "bump", "tiles", "plane", scene, &Values::new(), 128);
    let (stats, _) = flip(&offscreen, &window);
    eprintln!("window vs offscreen: {stats:?}");
    // The same driver draws both; allow for a different default-framebuffer format.
    let tolerance = Tolerance::flip(0.01, 0.1);
    assert!(stats.mean <= tolerance.mean && stats.p99 <= tolerance.p99, "window vs offscreen: {stats:?}");
    // The whole window has the workspace panel over the left of the view.
    let whole = image::open(&whole).unwrap().to_rgba8();
    let differs = (0..128).filter(|&y| whole.get_pixel(8, y) != window.get_pixel(8, y)).count();
    assert!(differs > 64, "no panel on the left of the window ({differs} rows differ)");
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
