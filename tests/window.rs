//! The windowed path (glutin-winit) draws what the headless path (EGL device) draws: the
//! same `Renderer` on a window's framebuffer. Runs under the session's display, or under
//! `xvfb-run` when there is none (CI installs Xvfb for this). With neither, every test
//! here reports itself *ignored* (the closing line counts it), never passed; where `CI` is
//! set they run and fail instead, so a broken window path cannot hide behind a skip.

mod common;

use std::process::Command;

use relieflab::golden::{flip, Tolerance};
use relieflab::render::{OutputMode, Scene, Values, View};

/// Whether a window can be opened here: a display, or xvfb-run to make one.
fn can_open_windows() -> bool {
    std::env::var_os("DISPLAY").is_some()
        || std::env::var_os("WAYLAND_DISPLAY").is_some()
        || Command::new("xvfb-run").arg("--help").output().is_ok()
}

/// `relieflab show` with `args`, under the display or Xvfb; None when neither exists
/// outside CI (the test is then reported ignored, see `main`).
fn show_command(args: &[&str]) -> Option<Command> {
    let exe = env!("CARGO_BIN_EXE_relieflab");
    let has_display = std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    if has_display {
        let mut c = Command::new(exe);
        c.args(args);
        Some(c)
    } else if Command::new("xvfb-run").arg("--help").output().is_ok() {
        let mut c = Command::new("xvfb-run");
        c.args(["-a", "-s", "-screen 0 1920x1080x24", exe]).args(args);
        Some(c)
    } else if std::env::var_os("CI").is_some() {
        // .ci/run installs Xvfb: a skip there would hide a broken window path.
        panic!("CI is set but there is no display and no xvfb-run: the window test cannot run");
    } else {
        None
    }
}

/// Runs `relieflab show` with `args` to the end (see [`show_command`]).
fn show(args: &[&str]) -> Option<std::process::Output> {
    let output = show_command(args)?.output().unwrap();
    assert!(output.status.success(), "show failed: {}", String::from_utf8_lossy(&output.stderr));
    Some(output)
}

/// Runs `relieflab show` with `args`, calling `on_line` with each line it prints as it
/// prints it (the viewer's script echoes each command when done); returns its stdout and
/// stderr once it has exited successfully.
fn show_following(args: &[&str], mut on_line: impl FnMut(&str)) -> Option<(String, String)> {
    use std::io::{BufRead, Read};
    let mut child = show_command(args)?
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let errors = std::thread::spawn(move || {
        let mut text = String::new();
        stderr.read_to_string(&mut text).unwrap();
        text
    });
    let mut out = String::new();
    for line in std::io::BufReader::new(child.stdout.take().unwrap()).lines() {
        let line = line.unwrap();
        on_line(&line);
        out.push_str(&line);
        out.push('\n');
    }
    let status = child.wait().unwrap();
    let err = errors.join().unwrap();
    assert!(status.success(), "show failed:\n{out}\n{err}");
    Some((out, err))
}

/// `id` on `material` on the plane from `view` (framed as `show` frames it), offscreen.
fn offscreen(id: &str, material: &str, view: View, size: (u32, u32)) -> image::RgbaImage {
    offscreen_with(id, material, view, size, &Values::new(), OutputMode::Color)
}

/// [`offscreen`] with variables set and in an output mode, as the viewer shows it.
fn offscreen_with(
    id: &str,
    material: &str,
    view: View,
    (w, h): (u32, u32),
    values: &Values,
    mode: OutputMode,
) -> image::RgbaImage {
    let (_context, mut renderer) = common::renderer();
    let effect = common::technique(id);
    let material = relieflab::assets::Material::resolve(material).unwrap();
    // What the window draws: the technique's model at this view (the plane's steep views
    // draw the wall), framed for the picture's shape.
    let height = if mode.is_float() { h - relieflab::picture::LEGEND } else { h };
    let mesh = relieflab::assets::resolve_model(view.model_for(&effect, "plane")).unwrap();
    let scene = Scene { camera: view.framing_at(&mesh, w as f32 / height as f32), ..Scene::default() };
    if mode == OutputMode::Color {
        return renderer.render_image(&effect, &material, &mesh, &scene, values, (w, h)).unwrap();
    }
    let image = renderer.render_float(&effect, &material, &mesh, &scene, values, (w, height), mode).unwrap();
    relieflab::picture::picture(mode, &image, &format!("{id}: {}", mode.quantity()))
}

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
    // The 3D view keeps most of the window: the panels take at most a quarter of the width
    // and a bar at the top.
    assert!(w < 720 && h < 720 && w * h >= 720 * 720 * 6 / 10, "{w}x{h}");

    let offscreen = offscreen("bump", "tiles", View::Oblique, (w, h));
    let (stats, _) = flip(&offscreen, &window);
    eprintln!("window vs offscreen: {stats:?}");
    // The same driver draws both; allow for a different default-framebuffer format.
    let tolerance = Tolerance::flip(0.01, 0.1);
    assert!(stats.mean <= tolerance.mean && stats.p99 <= tolerance.p99, "window vs offscreen: {stats:?}");
    // The whole window holds the workspace panels beside the view, and the view itself.
    let whole = image::open(&whole).unwrap().to_rgba8();
    assert_eq!(whole.dimensions(), (720, 720));
    // Where the view sits (its edge pixels may carry the panels' border strokes: matched a
    // few pixels in).
    let (x0, y0) = (0..=720 - h)
        .flat_map(|y0| (0..=720 - w).map(move |x| (x, y0)))
        .find(|&(x, y0)| (4..h - 4).all(|y| whole.get_pixel(x + 4, y0 + y) == window.get_pixel(4, y)))
        .expect("the view is in the window");
    assert!(x0 > 100, "no panel to the left of the view ({x0})");
    let inside = image::imageops::crop_imm(&whole, x0 + 4, y0 + 4, w - 8, h - 8).to_image();
    let window = image::imageops::crop_imm(&window, 4, 4, w - 8, h - 8).to_image();
    assert_eq!(
        relieflab::picture::pixel_difference(&inside, &window).0,
        0,
        "the view in the window is the screenshot"
    );
}

fn show_without_arguments_opens_at_1280_by_720_with_most_of_it_the_view() {
    let dir = common::scratch("window-default");
    let (shot, whole) = (dir.join("view.png"), dir.join("whole.png"));
    let args = [
        "show",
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
    let whole = image::open(&whole).unwrap().to_rgba8();
    assert_eq!(whole.dimensions(), (1280, 720), "the default window");
    let (w, h) = image::open(&shot).unwrap().to_rgba8().dimensions();
    let share = (w * h) as f32 / (1280.0 * 720.0);
    assert!(share >= 0.6, "the 3D view is {w}x{h}: {:.0} % of the window", share * 100.0);
    // With the split on, the two views are the same size and the view still most of it.
    let split = dir.join("split.png");
    let args = ["show", "--split", "pom", "--frames", "3", "--screenshot", split.to_str().unwrap()];
    show(&args).unwrap();
    let (w, h) = image::open(&split).unwrap().to_rgba8().dimensions();
    let share = (w * h) as f32 / (1280.0 * 720.0);
    assert!(share >= 0.6, "with the split, the views are {w}x{h}: {:.0} % of the window", share * 100.0);
    // An empty script closes the window at once.
    let script = dir.join("empty.txt");
    std::fs::write(&script, "# nothing to do\n").unwrap();
    let started = std::time::Instant::now();
    show(&["show", "--script", script.to_str().unwrap()]).unwrap();
    assert!(started.elapsed().as_secs() < 60, "an empty script took {:?}", started.elapsed());
}

fn every_technique_draws_in_the_window() {
    let dir = common::scratch("window-all");
    let glsl = common::root().join("glsl");
    let catalog = relieflab::effect::catalog::catalog(&glsl).unwrap();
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
        let (_, spread) = relieflab::picture::luminance_stats(&img, 0, 96);
        assert!(spread > 5.0, "{}: the window shows a blank picture", effect.id);
    }
}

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
        "oblique",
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
    for (id, x, hw) in [("relief", 0, w / 2), ("pom", w / 2, w / 2)] {
        let half = image::imageops::crop_imm(&view, x, 0, hw, h).to_image();
        let offscreen = offscreen(id, "bricks", View::Oblique, (hw, h));
        let (stats, _) = flip(&offscreen, &half);
        assert!(stats.mean <= 0.01 && stats.p99 <= 0.1, "{id} half vs offscreen: {stats:?}");
    }
}

fn the_grid_shows_four_techniques_with_one_camera_and_one_scale() {
    // A with three more panels: a 2 × 2 grid, each panel the offscreen picture of its
    // technique at the panel's size; in the steps view all four on one colour scale.
    let dir = common::scratch("window-grid");
    let (color, steps) = (dir.join("color.png"), dir.join("steps.png"));
    let script = dir.join("grid.txt");
    let text = format!(
        "split pom relaxed_cone parallax\nframes 4\nscreenshot {}\ndebug steps\nframes 3\nscreenshot {}\n",
        color.display(),
        steps.display()
    );
    std::fs::write(&script, text).unwrap();
    let args =
        ["show", "-t", "relief", "--view", "oblique", "--size", "900", "--script", script.to_str().unwrap()];
    if show(&args).is_none() {
        return;
    }
    let ids = ["relief", "pom", "relaxed_cone", "parallax"];
    let view = image::open(&color).unwrap().to_rgba8();
    // Panels of even sizes from the top-left corner (what is left over is background).
    let (cw, ch) = ((view.width() / 2) & !1, (view.height() / 2) & !1);
    let cell = |img: &image::RgbaImage, k: u32| {
        image::imageops::crop_imm(img, (k % 2) * cw, (k / 2) * ch, cw, ch).to_image()
    };
    for (k, id) in ids.iter().enumerate() {
        let expected = offscreen(id, "bricks", View::Oblique, (cw, ch));
        let got = cell(&view, k as u32);
        let (stats, _) = flip(&expected, &got);
        if stats.mean > 0.01 || stats.p99 > 0.1 {
            expected.save(dir.join(format!("{id}-expected.png"))).unwrap();
            got.save(dir.join(format!("{id}-window.png"))).unwrap();
        }
        assert!(
            stats.mean <= 0.01 && stats.p99 <= 0.1,
            "{id}'s panel vs offscreen: {stats:?} (in {})",
            dir.display()
        );
    }
    // The steps view: the offscreen fetch counts of all four pictured on their one scale.
    let view = image::open(&steps).unwrap().to_rgba8();
    let mode = OutputMode::Steps;
    let height = ch - relieflab::picture::LEGEND;
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("bricks").unwrap();
    let floats: Vec<_> = ids
        .iter()
        .map(|id| {
            let effect = common::technique(id);
            let mesh = relieflab::assets::resolve_model(View::Oblique.model_for(&effect, "plane")).unwrap();
            let scene =
                Scene { camera: View::Oblique.framing_at(&mesh, cw as f32 / ch as f32), ..Scene::default() };
            renderer
                .render_float(&effect, &material, &mesh, &scene, &Values::new(), (cw, height), mode)
                .unwrap()
        })
        .collect();
    let top = relieflab::picture::shared_top(mode, &floats);
    let own = relieflab::picture::shared_top(mode, &floats[3..]);
    assert_ne!(top, own, "parallax alone would have another scale: the test would not see a shared one");
    for (k, (id, image)) in ids.iter().zip(&floats).enumerate() {
        let title = format!("{}: {id}: {}", ["A", "B", "C", "D"][k], mode.quantity());
        let expected = relieflab::picture::picture_on_scale(mode, image, &title, top);
        let got = cell(&view, k as u32);
        let (stats, _) = flip(&expected, &got);
        assert!(
            stats.mean <= 0.01 && stats.p99 <= 0.1,
            "{id}'s steps panel vs offscreen on one scale: {stats:?}"
        );
    }
}

fn the_inspector_in_the_window_reports_what_the_probe_reports_offscreen() {
    // A click's pixel (the script's `inspect`): the window's summary for A and B is the
    // offscreen probe's at the same pixel of a picture the panel's size; a slider moved
    // draws it again. (Some frames first: the inspector's panel opening reshapes the view.)
    let dir = common::scratch("window-inspect");
    let shot = dir.join("view.png");
    let script = dir.join("inspect.txt");
    let text = format!(
        "split pom\nframes 2\ninspect 90,120\nframes 6\nprint inspection\nscreenshot {}\nset-b depth_scale=0.12\nframes 2\nprint inspection\n",
        shot.display()
    );
    std::fs::write(&script, text).unwrap();
    let args =
        ["show", "-t", "relief", "--view", "oblique", "--size", "900", "--script", script.to_str().unwrap()];
    let Some(output) = show(&args) else { return };
    let stdout = String::from_utf8_lossy(&output.stdout);
    let lines: Vec<&str> = stdout.lines().filter_map(|l| l.strip_prefix("inspection: ")).collect();
    assert_eq!(lines.len(), 4, "two panels, twice: {stdout}");
    let view = image::open(&shot).unwrap().to_rgba8();
    let (w, h) = ((view.width() / 2) & !1, view.height());
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("bricks").unwrap();
    let mut expected = |id: &str, values: &Values| {
        let effect = common::technique(id);
        let mesh = relieflab::assets::resolve_model(View::Oblique.model_for(&effect, "plane")).unwrap();
        let scene =
            Scene { camera: View::Oblique.framing_at(&mesh, w as f32 / h as f32), ..Scene::default() };
        relieflab::inspect::inspect(
            &mut renderer,
            &effect,
            &material,
            &mesh,
            &scene,
            values,
            (w, h),
            (90, 120),
        )
        .unwrap()
        .summary()
    };
    assert_eq!(lines[0], expected("relief", &Values::new()), "A");
    assert_eq!(lines[1], expected("pom", &Values::new()), "B");
    let pom = common::technique("pom");
    let deeper: Values = [pom.parse_assignment("depth_scale=0.12").unwrap()].into_iter().collect();
    assert_eq!(lines[3], expected("pom", &deeper), "B after its slider moved");
    assert_ne!(lines[1], lines[3], "moving B's slider did not change its ray");
}

fn hot_reload_in_the_window_keeps_the_last_good_program_and_the_panel_values() {
    // A copy of `bump`, driven by a script: a slider moved, then the fragment shader broken
    // on disk (the error is reported with its line, the last good program keeps drawing),
    // then fixed (the new program draws; the slider's value survived both reloads).
    let dir = common::scratch("window-reload");
    let tech = dir.join("bump");
    std::fs::create_dir_all(&tech).unwrap();
    for f in ["technique.toml", "bump.vert", "bump.frag"] {
        std::fs::copy(common::root().join("glsl/bump").join(f), tech.join(f)).unwrap();
    }
    let [good, broken, fixed] = ["good", "broken", "fixed"].map(|n| dir.join(format!("{n}.png")));
    let script = dir.join("session.txt");
    let text = format!(
        "frames 2\nset depth_scale=0.2\nframes 1\nscreenshot {}\nwait error 60\nframes 1\nscreenshot {}\n\
         wait reload 60\nframes 1\nscreenshot {}\nprint values\n",
        good.display(),
        broken.display(),
        fixed.display()
    );
    std::fs::write(&script, text).unwrap();
    let frag = tech.join("bump.frag");
    let source = std::fs::read_to_string(&frag).unwrap();
    let bad = source.replacen("void main()", "void main()\n{ this is not glsl; }\nvoid unused()", 1);
    let line = bad.lines().position(|l| l.contains("this is not glsl")).unwrap() + 1;
    let red = source.replace("gl_FragColor = vec4(", "gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0) + 0.0 * vec4(");
    let args = [
        "show",
        "-t",
        tech.to_str().unwrap(),
        "--material",
        "tiles",
        "--view",
        "oblique",
        "--size",
        "720",
        "--script",
        script.to_str().unwrap(),
    ];
    let (good_done, broken_done) = (
        format!("script: screenshot {}", good.display()),
        format!("script: screenshot {}", broken.display()),
    );
    let followed = show_following(&args, |l| {
        if l == good_done {
            std::fs::write(&frag, &bad).unwrap();
        } else if l == broken_done {
            std::fs::write(&frag, &red).unwrap();
        }
    });
    let Some((out, err)) = followed else { return };
    assert!(
        err.contains(&format!("bump.frag:{line}: fragment shader")),
        "the error names file, line, stage:\n{err}"
    );
    assert!(out.contains("values: depth_scale=0.2"), "the slider's value survived:\n{out}");
    let [good, broken, fixed] = [good, broken, fixed].map(|p| image::open(p).unwrap().to_rgba8());
    // The slider changed the picture: it is the offscreen render with that value.
    let effect = common::technique("bump");
    let deep: Values = [effect.parse_assignment("depth_scale=0.2").unwrap()].into_iter().collect();
    let expected =
        offscreen_with("bump", "tiles", View::Oblique, good.dimensions(), &deep, OutputMode::Color);
    let (stats, _) = flip(&expected, &good);
    assert!(stats.mean <= 0.01 && stats.p99 <= 0.1, "window vs offscreen at depth_scale 0.2: {stats:?}");
    let (moved, _) = flip(&offscreen("bump", "tiles", View::Oblique, good.dimensions()), &good);
    assert!(moved.mean > 0.02, "depth_scale 0.2 differs from the default: {moved:?}");
    // Broken: the last good program still draws, with the slider's value (the error pane
    // under the view makes it shorter).
    let expected =
        offscreen_with("bump", "tiles", View::Oblique, broken.dimensions(), &deep, OutputMode::Color);
    let (stats, _) = flip(&expected, &broken);
    assert!(stats.mean <= 0.01 && stats.p99 <= 0.1, "the last good program keeps drawing: {stats:?}");
    // Fixed: the new program (everything red) is used.
    let reds = fixed.pixels().filter(|p| p[0] == 255 && p[1] == 0 && p[2] == 0).count();
    assert!(reds > fixed.pixels().count() / 3, "the fixed shader draws: {reds} red pixels");
}

fn the_debug_views_in_the_window_are_the_offscreen_debug_outputs() {
    let dir = common::scratch("window-debug");
    let modes = [OutputMode::Normal, OutputMode::Steps, OutputMode::Shadow, OutputMode::Hit];
    let mut text = String::new();
    for mode in modes {
        text += &format!(
            "debug {}\nframes 2\nscreenshot {}\n",
            mode.name(),
            dir.join(format!("{}.png", mode.name())).display()
        );
    }
    let script = dir.join("debug.txt");
    std::fs::write(&script, text).unwrap();
    let args =
        ["show", "-t", "relief", "--view", "oblique", "--size", "720", "--script", script.to_str().unwrap()];
    if show(&args).is_none() {
        return;
    }
    let picture = offscreen("relief", "bricks", View::Oblique, (64, 64));
    for mode in modes {
        let shot = image::open(dir.join(format!("{}.png", mode.name()))).unwrap().to_rgba8();
        let expected =
            offscreen_with("relief", "bricks", View::Oblique, shot.dimensions(), &Values::new(), mode);
        let (stats, _) = flip(&expected, &shot);
        assert!(stats.mean <= 0.01 && stats.p99 <= 0.1, "{}: window vs offscreen {stats:?}", mode.name());
        let small = image::imageops::resize(&shot, 64, 64, image::imageops::FilterType::Triangle);
        let (differs, _) = flip(&picture, &small);
        assert!(differs.mean > 0.05, "{}: the debug view is not the picture: {differs:?}", mode.name());
    }
}

/// Each test, ignored (and said so) where no window can be opened outside CI.
fn main() {
    let args = libtest_mimic::Arguments::from_args();
    let ignored = !can_open_windows() && std::env::var_os("CI").is_none();
    if ignored {
        eprintln!("no display and no xvfb-run (apt-get install xvfb): the window tests are ignored");
    }
    let tests: [(&str, fn()); 8] = [
        (
            "show_without_arguments_opens_at_1280_by_720_with_most_of_it_the_view",
            show_without_arguments_opens_at_1280_by_720_with_most_of_it_the_view,
        ),
        (
            "a_window_shows_the_same_picture_as_offscreen_rendering",
            a_window_shows_the_same_picture_as_offscreen_rendering,
        ),
        ("every_technique_draws_in_the_window", every_technique_draws_in_the_window),
        (
            "the_split_view_shows_two_techniques_with_one_camera",
            the_split_view_shows_two_techniques_with_one_camera,
        ),
        (
            "the_grid_shows_four_techniques_with_one_camera_and_one_scale",
            the_grid_shows_four_techniques_with_one_camera_and_one_scale,
        ),
        (
            "the_inspector_in_the_window_reports_what_the_probe_reports_offscreen",
            the_inspector_in_the_window_reports_what_the_probe_reports_offscreen,
        ),
        (
            "hot_reload_in_the_window_keeps_the_last_good_program_and_the_panel_values",
            hot_reload_in_the_window_keeps_the_last_good_program_and_the_panel_values,
        ),
        (
            "the_debug_views_in_the_window_are_the_offscreen_debug_outputs",
            the_debug_views_in_the_window_are_the_offscreen_debug_outputs,
        ),
    ];
    let trials = tests
        .into_iter()
        .map(|(name, f)| {
            libtest_mimic::Trial::test(name, move || {
                std::panic::catch_unwind(f)
                    .map_err(|_| libtest_mimic::Failed::from("the test panicked (above)"))
            })
            .with_ignored_flag(ignored)
        })
        .collect();
    libtest_mimic::run(&args, trials).exit();
}
