//! The command line as a user meets it.

mod common;

use std::process::Command;

fn relieflab(args: &[&str]) -> (bool, String, String) {
    relieflab_with(args, &[])
}

fn relieflab_with(args: &[&str], env: &[(&str, &std::path::Path)]) -> (bool, String, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_relieflab"));
    for (k, v) in env {
        command.env(k, v);
    }
    let out = command.args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn unknown_names_fail_with_the_valid_ones() {
    let (ok, _, err) = relieflab(&["render", "--technique", "nope"]);
    assert!(!ok);
    assert!(
        err.contains("unknown technique `nope`") && err.contains("texture") && err.contains("bump"),
        "{err}"
    );
    let (ok, _, err) = relieflab(&["render", "--technique", "bump", "--material", "marble"]);
    assert!(!ok && err.contains("unknown material `marble`") && err.contains("fieldstone"), "{err}");
    let (ok, _, err) = relieflab(&["render", "--technique", "bump", "--model", "donut"]);
    assert!(!ok && err.contains("unknown model `donut`") && err.contains("torus"), "{err}");
    let (ok, _, err) = relieflab(&["render", "--technique", "bump", "--view", "side"]);
    assert!(!ok && err.contains("front, oblique, steep, grazing"), "{err}");
    let (ok, _, err) = relieflab(&["render", "--technique", "bump", "--set", "gloss=2"]);
    assert!(!ok && err.contains("no variable `gloss`") && err.contains("shininess"), "{err}");
}

#[test]
fn render_writes_the_picture_it_was_asked_for() {
    let dir = common::scratch("cli-render");
    let out = dir.join("teapot.png");
    let (ok, stdout, err) = relieflab(&[
        "render",
        "--technique",
        "bump",
        "--material",
        "emblem",
        "--model",
        "teapot",
        "--view",
        "oblique",
        "--yaw",
        "30",
        "--light",
        "-2,3,2",
        "--set",
        "shininess=48",
        "--size",
        "96",
        "--aspect",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("wrote"), "{stdout}");
    let img = image::open(&out).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (96, 96));
    let (_, spread) = relieflab::picture::luminance_stats(&img, 0, 96);
    assert!(spread > 10.0, "blank picture");
}

#[test]
fn a_users_own_material_folder_works_and_a_broken_one_is_named() {
    let dir = common::scratch("cli-material");
    let material = dir.join("mine");
    std::fs::create_dir_all(&material).unwrap();
    std::fs::copy(common::root().join("media/materials/tiles/color.png"), material.join("color.png"))
        .unwrap();
    std::fs::copy(common::root().join("media/materials/bricks/height.png"), material.join("height.png"))
        .unwrap();
    let out = dir.join("mine.png");
    let render = || {
        relieflab(&[
            "render",
            "-t",
            "bump",
            "-m",
            material.to_str().unwrap(),
            "--size",
            "32",
            "-o",
            out.to_str().unwrap(),
        ])
    };
    let (ok, _, err) = render();
    assert!(ok, "{err}");
    std::fs::write(material.join("height.png"), b"not a png").unwrap();
    let (ok, _, err) = render();
    assert!(!ok && err.contains("height.png") && err.contains("cannot read image"), "{err}");
}

#[test]
fn list_shows_variables_with_defaults_and_ranges() {
    let (ok, stdout, err) = relieflab(&["list"]);
    assert!(ok, "{err}");
    assert!(stdout.contains("bump") && stdout.contains("§4.2–4.3"), "{stdout}");
    assert!(stdout.contains("shininess") && stdout.contains("= 24 in [1, 128]"), "{stdout}");
    assert!(stdout.contains("(predefined: WorldViewProjection)"), "{stdout}");
    assert!(stdout.contains("materials: bricks, emblem, fieldstone, testpattern, tiles"), "{stdout}");
}

#[test]
fn the_main_job_writes_a_sheet() {
    let dir = common::scratch("cli-sheet");
    let out = dir.join("out");
    let (ok, stdout, err) = relieflab(&["sheet", "--out", out.to_str().unwrap(), "--size", "64"]);
    assert!(ok, "{err}");
    assert!(stdout.contains("sheet.png"), "{stdout}");
    let sheet = image::open(out.join("sheet.png")).unwrap().to_rgba8();
    assert!(sheet.width() > 3 * 64 && sheet.height() > 2 * 64);
    let (_, spread) = relieflab::picture::luminance_stats(&sheet, 0, sheet.width());
    assert!(spread > 10.0, "the sheet looks blank");
    for id in ["texture", "bump"] {
        for view in ["front", "oblique", "grazing"] {
            assert!(out.join(format!("{id}_{view}.png")).is_file());
        }
    }
}

#[test]
fn show_without_a_display_is_a_clear_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_relieflab"))
        .args(["show", "--technique", "bump", "--frames", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("cannot open a window"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bake_writes_the_normal_map_the_renderer_uses() {
    let dir = common::scratch("cli-bake");
    let out = dir.join("normal.png");
    let (ok, _, err) =
        relieflab(&["bake", "normal", "tiles", "--set", "depth_scale=0.1", "-o", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    let written = image::open(&out).unwrap().to_rgba8();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    assert!(written == relieflab::assets::bakers::normal::normal_depth_map(&material.height, 0.1));
    // The middle of a glazed tile is flat and high: normal (0, 0, 1), depth near 0.
    let p = written.get_pixel(64, 64);
    assert!(p[0].abs_diff(128) <= 3 && p[1].abs_diff(128) <= 3 && p[2] >= 253 && p[3] < 40, "{p:?}");
    // A height-map image works as input too, and gives the same map.
    let image_out = dir.join("from_image.png");
    let height = relieflab::assets::root().join("media/materials/tiles/height.png");
    let (ok, _, err) = relieflab(&[
        "bake",
        "normal",
        height.to_str().unwrap(),
        "--set",
        "depth_scale=0.1",
        "-o",
        image_out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(image::open(&image_out).unwrap().to_rgba8() == written);
    // `list` shows the bakers with their parameters.
    let (_, stdout, _) = relieflab(&["list"]);
    assert!(stdout.contains("bakers:") && stdout.contains("depth_scale = 0.06 in [0, 10]"), "{stdout}");
}

#[test]
fn the_cone_bakers_take_16_bit_non_square_and_one_pixel_wide_maps_and_cache_them() {
    let dir = common::scratch("cli-cone-bake");
    let cache = dir.join("cache");
    let env = [("RELIEFLAB_CACHE", cache.as_path())];
    // A 16-bit, non-square height map (two bumps), a one-pixel-wide and a one-pixel-tall one.
    let bumps = image::ImageBuffer::from_fn(40, 24, |x, y| {
        let (u, v) = (x as f32 / 40.0, y as f32 / 24.0);
        let h = ((u * 4.0 * std::f32::consts::PI).sin() * (v * std::f32::consts::TAU).sin()).max(0.0);
        image::Luma([(h * 65535.0) as u16])
    });
    let wide = dir.join("bumps16.png");
    bumps.save(&wide).unwrap();
    let column = dir.join("column.png");
    image::GrayImage::from_fn(1, 9, |_, y| image::Luma([(y * 28) as u8])).save(&column).unwrap();
    let row = dir.join("row.png");
    image::GrayImage::from_fn(9, 1, |x, _| image::Luma([(x * 28) as u8])).save(&row).unwrap();
    for baker in ["cone", "relaxed_cone"] {
        for (input, (w, h)) in [(&wide, (40, 24)), (&column, (1, 9)), (&row, (9, 1))] {
            let out = dir.join(format!("{baker}_{w}x{h}.png"));
            let args = ["bake", baker, input.to_str().unwrap(), "-o", out.to_str().unwrap()];
            let (ok, stdout, err) = relieflab_with(&args, &env);
            assert!(ok, "{baker} {w}x{h}: {err}");
            assert!(!stdout.contains("from the bake cache"), "{stdout}");
            let map = image::open(&out).unwrap().to_rgba8();
            assert_eq!(map.dimensions(), (w, h), "{baker}");
            // R is the depth the normal map stores in alpha (16-bit input rounded to 8 bits).
            let height = relieflab::assets::image_io::load_height(input).unwrap();
            let normal = relieflab::assets::bakers::normal::normal_depth_map(&height, 0.06);
            assert!(map.pixels().zip(normal.pixels()).all(|(c, n)| c[0] == n[3]), "{baker} {w}x{h}: depth");
            // The shallowest texel has nothing above it: the widest cone.
            let top = map.pixels().min_by_key(|p| p[0]).unwrap();
            assert_eq!(top[1], 255, "{baker} {w}x{h}: {top:?}");
            // Baked again: from the cache, the same bytes.
            let again = dir.join(format!("{baker}_{w}x{h}_again.png"));
            let args = ["bake", baker, input.to_str().unwrap(), "--output", again.to_str().unwrap()];
            let (ok, stdout, err) = relieflab_with(&args, &env);
            assert!(ok && stdout.contains("from the bake cache"), "{stdout} {err}");
            assert!(image::open(&again).unwrap().to_rgba8() == map);
        }
    }
    // A damaged cache entry is baked again (with a warning), not trusted.
    for entry in std::fs::read_dir(&cache).unwrap() {
        std::fs::write(entry.unwrap().path(), b"garbage").unwrap();
    }
    let out = dir.join("rebuilt.png");
    let (ok, stdout, err) =
        relieflab_with(&["bake", "cone", wide.to_str().unwrap(), "-o", out.to_str().unwrap()], &env);
    assert!(ok && err.contains("damaged") && !stdout.contains("from the bake cache"), "{stdout} {err}");
    assert!(
        image::open(&out).unwrap().to_rgba8() == image::open(dir.join("cone_40x24.png")).unwrap().to_rgba8()
    );
    // A technique bakes its cone map from a one-pixel-wide material too.
    let material = dir.join("thin");
    std::fs::create_dir_all(&material).unwrap();
    std::fs::copy(&column, material.join("height.png")).unwrap();
    image::RgbaImage::from_pixel(1, 9, image::Rgba([200, 120, 80, 255]))
        .save(material.join("color.png"))
        .unwrap();
    let picture = dir.join("thin.png");
    let args = [
        "render",
        "-t",
        "relaxed_cone",
        "-m",
        material.to_str().unwrap(),
        "--size",
        "64",
        "-o",
        picture.to_str().unwrap(),
    ];
    let (ok, _, err) = relieflab_with(&args, &env);
    assert!(ok, "{err}");
    assert_eq!(image::open(&picture).unwrap().to_rgba8().dimensions(), (64, 64));
}

#[test]
fn compare_writes_a_and_b_and_their_flip_map_and_a_technique_matches_itself() {
    let dir = common::scratch("cli-compare");
    let same = dir.join("same.png");
    let (ok, stdout, err) =
        relieflab(&["compare", "-t", "relief", "--size", "64", "-o", same.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(stdout.contains("FLIP mean 0.0000, p99 0.0000"), "{stdout}");
    let img = image::open(&same).unwrap().to_rgba8();
    assert!(img.width() >= 3 * 64 && img.height() > 64, "{:?}", img.dimensions());
    // Two parameter sets of one technique, and two techniques, differ.
    let steps = dir.join("steps.png");
    let args =
        ["compare", "-t", "relief", "--set-b", "linear_steps=4", "--view", "grazing", "--size", "64", "-o"];
    let (ok, stdout, err) = relieflab(&[&args[..], &[steps.to_str().unwrap()]].concat());
    assert!(ok, "{err}");
    let mean: f32 =
        stdout.split("FLIP mean ").nth(1).and_then(|r| r.split(',').next()).unwrap().parse().unwrap();
    assert!(mean > 0.005, "{stdout}");
    let two = dir.join("two.png");
    let (ok, stdout, err) =
        relieflab(&["compare", "-t", "bump", "-t", "relief", "--size", "64", "-o", two.to_str().unwrap()]);
    assert!(ok && !stdout.contains("FLIP mean 0.0000"), "{stdout} {err}");
    // Up to four techniques in a row; five, or a variable B lacks, are errors that say so.
    let four = dir.join("four.png");
    let (ok, _, err) = relieflab(&[
        "compare",
        "-t",
        "bump",
        "-t",
        "relief",
        "-t",
        "pom",
        "-t",
        "cone_step",
        "--size",
        "64",
        "-o",
        four.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(image::open(&four).unwrap().width() >= 4 * 64);
    let (ok, _, err) = relieflab(&[
        "compare",
        "-t",
        "bump",
        "-t",
        "relief",
        "-t",
        "pom",
        "-t",
        "cone_step",
        "-t",
        "texture",
        "-o",
        two.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("one to four --technique"), "{err}");
    let (ok, _, err) = relieflab(&[
        "compare",
        "-t",
        "bump",
        "-t",
        "relief",
        "--set-b",
        "shine=3",
        "-o",
        two.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("--set-b shine=3"), "{err}");
}

#[test]
fn the_hit_output_is_an_exr_whose_hits_lie_on_the_height_field() {
    let dir = common::scratch("cli-hit");
    let out = dir.join("hit.exr");
    let (ok, stdout, err) = relieflab(&[
        "render",
        "-t",
        "relief",
        "--output",
        "hit",
        "--size",
        "96",
        "--set",
        "linear_steps=32",
        "--set",
        "binary_steps=8",
        "--set",
        "self_shadow=false",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok && stdout.contains("wrote"), "{err}");
    let img = image::open(&out).unwrap().to_rgba32f();
    assert_eq!(img.dimensions(), (96, 96));
    let material = relieflab::assets::Material::resolve("bricks").unwrap();
    // The depth field as the GPU samples it (bilinear, texel centres, v up, repeat).
    let field = relieflab::assets::DepthField::from_height(&material.height);
    let mut gaps = Vec::new();
    let mut background = 0;
    for p in img.pixels() {
        if p[0] == relieflab::render::NO_HIT {
            background += 1;
            assert!(p.0.iter().all(|&c| c == relieflab::render::NO_HIT));
            continue;
        }
        assert!((0.0..=1.0).contains(&p[2]) && p[3] >= 1.0, "{p:?}");
        let surface = field.sample(glam::DVec2::new(p[0] as f64, p[1] as f64));
        gaps.push((p[2] as f64 - surface).abs());
    }
    // The plane fills the picture at every view: every pixel is a hit.
    assert!(background == 0 && gaps.len() == 96 * 96, "{background} background, {} hits", gaps.len());
    gaps.sort_by(f64::total_cmp);
    let (median, p90) = (gaps[gaps.len() / 2], gaps[gaps.len() * 9 / 10]);
    eprintln!("|hit depth - height field depth|: median {median:.5}, p90 {p90:.5}");
    assert!(median < 0.005 && p90 < 0.03, "median {median}, p90 {p90}");
}

#[test]
fn the_steps_output_is_a_heat_map_with_its_scale() {
    let dir = common::scratch("cli-steps");
    let out = dir.join("steps.png");
    let (ok, _, err) = relieflab(&[
        "render",
        "-t",
        "pom",
        "--output",
        "steps",
        "--size",
        "96",
        "--aspect",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let img = image::open(&out).unwrap().to_rgba8();
    assert!(img.width() == 96 && img.height() > 96, "the scale is drawn under the picture");
    let (_, spread) = relieflab::picture::luminance_stats(&img, 0, 96);
    assert!(spread > 10.0);
    // The scale bar runs from the colour of 0 to the colour of the maximum.
    let bar_y = 96 + 8;
    assert_eq!(*img.get_pixel(4, bar_y), relieflab::picture::heat(0.0));
    assert_eq!(*img.get_pixel(91, bar_y), relieflab::picture::heat(1.0));
}

#[test]
fn the_normal_and_shadow_outputs_are_pictures_and_an_unknown_output_lists_them() {
    let dir = common::scratch("cli-debug-outputs");
    for mode in ["normal", "shadow"] {
        let out = dir.join(format!("{mode}.png"));
        let args = ["render", "-t", "relief", "--output", mode, "--size", "64", "-o", out.to_str().unwrap()];
        let (ok, _, err) = relieflab(&args);
        assert!(ok, "{mode}: {err}");
        let img = image::open(&out).unwrap().to_rgba8();
        assert_eq!(img.dimensions(), (64, 64));
        let (_, spread) = relieflab::picture::luminance_stats(&img, 0, 64);
        assert!(spread > 5.0, "{mode} looks blank");
    }
    let (ok, _, err) = relieflab(&["render", "-t", "relief", "--output", "depth", "-o", "x.png"]);
    assert!(!ok && err.contains("possible values: color, hit, steps, normal, shadow"), "{err}");
}

#[test]
fn the_readme_figures_are_what_figure_draws() {
    // docs/figure_<n>.png, shown in the README, must be today's output of `relieflab figure`
    // (regenerate with `cargo run --release -- figure all --out docs`).
    let (_context, mut renderer) = common::renderer();
    for (n, _) in relieflab::figures::FIGURES {
        let drawn = relieflab::figures::draw(&mut renderer, n, 320).unwrap();
        let path = common::root().join(format!("docs/figure_{n}.png"));
        let shown = image::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgba8();
        assert_eq!(shown.dimensions(), drawn.dimensions(), "{}", path.display());
        let (stats, _) = relieflab::golden::flip(&shown, &drawn);
        assert!(stats.mean <= 0.01 && stats.p99 <= 0.15, "{}: {stats:?}", path.display());
        let (_, spread) = relieflab::picture::luminance_stats(&drawn, 0, drawn.width());
        assert!(spread > 10.0, "figure {n} looks blank");
    }
}

#[test]
fn bake_dual_depth_renders_an_obj_front_and_back_and_a_height_baker_refuses_one() {
    let dir = common::scratch("cli-dual-depth");
    // A cube seen face-on: a square of constant front and back depth in the middle.
    let obj = common::root().join("media/models/cube.obj");
    let out = dir.join("layers.png");
    let args = ["bake", "dual_depth", obj.to_str().unwrap(), "--set", "size=64", "-o", out.to_str().unwrap()];
    let (ok, stdout, err) = relieflab(&args);
    assert!(ok, "{err}");
    assert!(stdout.contains("depth_scale"), "it says the depth scale that keeps proportions: {stdout}");
    let img = image::open(&out).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (64, 64));
    let depth = |x: u32, y: u32| {
        let p = img.get_pixel(x, y).0;
        (
            relieflab::assets::bakers::dual_depth::join(p[0], p[1]),
            relieflab::assets::bakers::dual_depth::join(p[2], p[3]),
        )
    };
    let (front, back) = depth(32, 32);
    assert!(front < 0.01 && back > 0.99, "the cube's front face at depth 0, back at 1: {front}, {back}");
    let (front, back) = depth(0, 0);
    assert!(front > back, "outside the cube nothing is inside: {front}, {back}");
    let (ok, _, err) = relieflab(&["bake", "cone", obj.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(!ok && err.contains("bakes height maps, not models"), "{err}");
}

#[test]
fn new_makes_a_technique_that_renders_and_bench_grades_it_alone() {
    let dir = common::scratch("cli-new");
    let (ok, stdout, err) =
        relieflab(&["new", "homework", "--from", "relief", "--dir", dir.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(stdout.contains("wrote"), "{stdout}");
    let folder = dir.join("homework");
    for f in ["homework.vert", "homework.frag", "technique.toml"] {
        assert!(folder.join(f).is_file(), "{f} missing");
    }
    // Never over a folder that is there.
    let (ok, _, err) = relieflab(&["new", "homework", "--dir", dir.to_str().unwrap()]);
    assert!(!ok && err.contains("exists already"), "{err}");
    let (ok, _, err) = relieflab(&["new", "../up", "--dir", dir.to_str().unwrap()]);
    assert!(!ok && err.contains("letters, digits"), "{err}");
    // It renders at once, and bench -t measures it against the ground truth, its row alone.
    let png = dir.join("homework.png");
    let (ok, _, err) =
        relieflab(&["render", "-t", folder.to_str().unwrap(), "--size", "64", "-o", png.to_str().unwrap()]);
    assert!(ok, "{err}");
    let out = dir.join("bench");
    let (ok, stdout, err) =
        relieflab(&["bench", "-t", folder.to_str().unwrap(), "--quick", "--out", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    let rows: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| technique") && !l.starts_with("| ---"))
        .collect();
    assert_eq!(rows.len(), 1, "one row, the homework's:\n{stdout}");
    assert!(rows[0].starts_with("| homework"), "{}", rows[0]);
    // What a subcommand does not use is refused.
    let (ok, _, err) = relieflab(&["bench", "--material", "nosuch"]);
    assert!(!ok && err.contains("--material is for `bench bake` and `bench scale`"), "{err}");
    let (ok, _, err) = relieflab(&["bench", "bake", "--out", "x"]);
    assert!(!ok && err.contains("--out"), "{err}");
}

#[test]
fn bench_scale_measures_the_users_own_height_map() {
    // A field the project never saw: low waves with a ridge, as a greyscale PNG. `bench
    // scale --material` resamples it to three sizes and says, at each, how the
    // hierarchical tracers stand against relief 64 + 8.
    let dir = common::scratch("cli-scale");
    let png = dir.join("ridges.png");
    image::GrayImage::from_fn(96, 80, |x, y| {
        let (u, v) = (x as f32 / 96.0, y as f32 / 80.0);
        let tau = std::f32::consts::TAU;
        let h =
            0.5 + 0.3 * (u * 2.0 * tau).sin() * (v * tau).cos() + 0.2 * (1.0 - (2.0 * u - 1.0).abs()).powi(4);
        image::Luma([(h.clamp(0.0, 1.0) * 255.0) as u8])
    })
    .save(&png)
    .unwrap();
    let (ok, stdout, err) = relieflab(&["bench", "scale", "--quick", "--material", png.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(stdout.contains("The tracers on `ridges.png`"), "{stdout}");
    for tracer in ["max_mip", "qdm"] {
        for n in [64, 128, 256] {
            let line = format!("`{tracer}` against `relief 64+8` at {n}²: hit error");
            assert!(stdout.contains(&line), "no line `{line}`:\n{stdout}");
        }
    }
    // A file that is no image: its name and the problem, nothing measured.
    let bad = dir.join("broken.png");
    std::fs::write(&bad, b"not a picture").unwrap();
    let (ok, stdout, err) = relieflab(&["bench", "scale", "--quick", "--material", bad.to_str().unwrap()]);
    assert!(!ok && err.contains("broken.png") && stdout.is_empty(), "{err}");
}

#[test]
fn orbit_and_sweep_write_animated_gifs_of_the_frames_asked_for() {
    use image::AnimationDecoder;
    let dir = common::scratch("cli-gif");
    for (args, frames) in [(vec!["--orbit", "4"], 4usize), (vec!["--sweep", "depth_scale=0..0.1:3"], 3)] {
        let out = dir.join("a.gif");
        let mut all = vec!["render", "-t", "relief", "--size", "64", "-o", out.to_str().unwrap()];
        all.extend(args.iter().copied());
        let (ok, _, err) = relieflab(&all);
        assert!(ok, "{args:?}: {err}");
        let file = std::io::BufReader::new(std::fs::File::open(&out).unwrap());
        let decoded =
            image::codecs::gif::GifDecoder::new(file).unwrap().into_frames().collect_frames().unwrap();
        assert_eq!(decoded.len(), frames, "{args:?}");
        // The frames differ: the animation moves.
        let (a, b) = (decoded[0].buffer(), decoded[frames - 1].buffer());
        assert!(relieflab::picture::pixel_difference(a, b).1 > 100, "{args:?}: the frames are alike");
    }
    let (ok, _, err) = relieflab(&["render", "-t", "relief", "--sweep", "depth_scale=0..1", "-o", "x.gif"]);
    assert!(!ok && err.contains("VAR=A..B:N"), "{err}");
}

#[test]
fn a_blank_picture_says_its_real_cause() {
    let dir = common::scratch("cli-causes");
    let out = dir.join("x.png");
    let o = out.to_str().unwrap();
    let (ok, _, err) = relieflab(&["render", "-t", "relief", "--pitch", "90", "--size", "32", "-o", o]);
    assert!(!ok && err.contains("edge-on"), "{err}");
    let (ok, _, err) =
        relieflab(&["render", "-t", "bump", "--yaw", "180", "--pitch", "0", "--size", "32", "-o", o]);
    assert!(!ok && err.contains("behind the flat model"), "{err}");
    // Relief texture mapping on a material of 2×2 texels.
    let m = dir.join("tiny");
    std::fs::create_dir_all(&m).unwrap();
    for f in ["color.png", "height.png"] {
        image::RgbaImage::from_pixel(2, 2, image::Rgba([120, 90, 60, 255])).save(m.join(f)).unwrap();
    }
    let (ok, _, err) =
        relieflab(&["render", "-t", "relief_texture", "--material", m.to_str().unwrap(), "-o", o]);
    assert!(!ok && err.contains("2×2, too few texels"), "{err}");
    assert!(!out.exists());
    // A picture too large for memory is refused before anything is drawn, saying its cost.
    let exr = dir.join("h.exr");
    let (ok, _, err) = relieflab(&[
        "render",
        "-t",
        "relief",
        "--output",
        "hit",
        "--size",
        "8192",
        "-o",
        exr.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("2048 MiB"), "{err}");
}

/// `relieflab goldens DIR`: the golden images themselves pass; one technique's picture in
/// another's place (nearer that technique's golden image), a picture of the wrong size and
/// a missing one fail, each named.
#[test]
fn goldens_holds_pictures_made_elsewhere_to_the_golden_images() {
    let dir = common::scratch("goldens");
    let golden = common::root().join("tests/golden");
    let views = ["front", "oblique", "grazing"];
    let mut copied = 0;
    for entry in std::fs::read_dir(&golden).unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.ends_with(".png")
            && views.iter().any(|v| name.ends_with(&format!("_{v}.png")))
            && !name.contains(".actual")
            && !name.contains(".diff")
        {
            std::fs::copy(entry.path(), dir.join(&name)).unwrap();
            copied += 1;
        }
    }
    assert!(copied >= 60, "{copied} golden images");
    let (ok, out, err) = relieflab(&["goldens", dir.to_str().unwrap()]);
    assert!(ok, "{out}{err}");
    assert!(out.contains(&format!("{copied} of {copied} cases within their bounds and nearest")), "{out}");
    // Bump mapping where relief mapping belongs; a small picture; one missing.
    std::fs::copy(golden.join("bump_plane_front.png"), dir.join("relief_plane_front.png")).unwrap();
    image::RgbaImage::new(64, 64).save(dir.join("pom_sphere_oblique.png")).unwrap();
    std::fs::remove_file(dir.join("cone_step_plane_grazing.png")).unwrap();
    let (ok, out, err) = relieflab(&["goldens", dir.to_str().unwrap()]);
    assert!(!ok, "{out}");
    let relief = out.lines().find(|l| l.starts_with("relief_plane_front")).unwrap_or_default();
    assert!(relief.contains("NEARER TO bump's golden image (0.0000)"), "{out}");
    assert!(out.contains("pom_sphere_oblique.png is (64, 64), its golden image (256, 256)"), "{out}");
    assert!(
        out.lines().any(|l| l.starts_with("cone_step_plane_grazing") && l.contains("cannot read")),
        "{out}"
    );
    assert!(err.contains("3 cases missing, beyond their bounds or nearer another"), "{err}");
    let (ok, _, err) = relieflab(&["goldens", dir.join("nope").to_str().unwrap()]);
    assert!(!ok && err.contains("no such folder"), "{err}");
}

/// Output into a pipe already closed (`relieflab list | head -1`) ends the program as any
/// Unix tool ends, without a panic's message.
#[cfg(unix)]
#[test]
fn a_closed_pipe_ends_the_program_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_relieflab"))
        .arg("list")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
}
