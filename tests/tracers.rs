//! The ray tracers (parallax, steep parallax, POM, relief, cone step, relaxed cone) checked by relations that hold
//! on any driver, mostly through the `hit` and `steps` outputs: parallax with s = b = 0 is
//! bump mapping; more steps converge; a flat relief is hit where geometry says; the step
//! counts are what the loops make; shadows fall where the light says; depth correction
//! puts the relief's occlusion boundary where the geometry's is.

mod common;

use std::path::PathBuf;

use glam::{Mat4, Vec3};
use image::{Rgba, RgbaImage};
use relieflab::assets::{self, Material};
use relieflab::effect::Effect;
use relieflab::golden;
use relieflab::render::{Camera, FloatImage, Layer, OutputMode, Renderer, Scene, Values, View, NO_HIT};

const SIZE: u32 = 128;

/// Relief mapping with steps enough to be the reference the other techniques are held to.
const RELIEF_64_8: [(&str, &str); 2] = [("linear_steps", "64"), ("binary_steps", "8")];

fn values(effect: &Effect, set: &[(&str, &str)]) -> Values {
    set.iter()
        .map(|(k, v)| effect.parse_assignment(&format!("{k}={v}")).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

/// A material folder with one colour and one height everywhere.
fn flat_material(name: &str, color: [u8; 3], height: f32) -> Material {
    let dir: PathBuf = common::scratch(name);
    RgbaImage::from_pixel(16, 16, Rgba([color[0], color[1], color[2], 255]))
        .save(dir.join("color.png"))
        .unwrap();
    let h = (height * 255.0).round() as u8;
    RgbaImage::from_pixel(16, 16, Rgba([h, h, h, 255])).save(dir.join("height.png")).unwrap();
    Material::load(&dir).unwrap()
}

fn hit(
    renderer: &mut Renderer,
    id: &str,
    material: &Material,
    model: &str,
    scene: &Scene,
    set: &[(&str, &str)],
    mode: OutputMode,
) -> FloatImage {
    let effect = common::technique(id);
    let mesh = assets::resolve_model(model).unwrap();
    let values = values(&effect, set);
    renderer
        .render_float(&effect, material, &mesh, scene, &values, (SIZE, SIZE), mode)
        .unwrap_or_else(|e| panic!("{e}"))
}

fn oblique() -> Scene {
    Scene { camera: View::Oblique.camera(), ..Scene::default() }
}

/// Per pixel drawn in both, the distance between two hits' (u, v) in texels of an
/// `n`-texel map; sorted.
fn uv_errors(a: &FloatImage, b: &FloatImage, n: f32) -> Vec<f32> {
    let mut e: Vec<f32> = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p[0] != NO_HIT && q[0] != NO_HIT)
        .map(|(p, q)| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt() * n)
        .collect();
    e.sort_by(f32::total_cmp);
    assert!(e.len() > 1000, "too few pixels drawn: {}", e.len());
    e
}

fn percentile(sorted: &[f32], p: f32) -> f32 {
    sorted[((sorted.len() - 1) as f32 * p) as usize]
}

fn mean(v: &[f32]) -> f32 {
    v.iter().sum::<f32>() / v.len() as f32
}

#[test]
fn parallax_with_no_scale_and_no_bias_is_bump_mapping() {
    let (_c, mut renderer) = common::renderer();
    for model in ["plane", "sphere"] {
        let bump = common::render(&mut renderer, "bump", "bricks", model, oblique(), &Values::new(), SIZE);
        for id in ["parallax", "parallax_limited"] {
            let effect = common::technique(id);
            let v = values(&effect, &[("scale", "0"), ("bias", "0")]);
            let p = common::render(&mut renderer, id, "bricks", model, oblique(), &v, SIZE);
            assert_eq!(relieflab::picture::pixel_difference(&bump, &p), (0, 0), "{id} on {model}");
            // And with its defaults it is not: the offset moves the texture.
            let moved = common::render(&mut renderer, id, "bricks", model, oblique(), &Values::new(), SIZE);
            assert!(
                relieflab::picture::pixel_difference(&bump, &moved).1 > 1000,
                "{id} on {model} did not move"
            );
        }
    }
}

#[test]
fn relief_with_more_steps_converges() {
    // 64 + 8 and 256 + 16 steps find the same hits to within a small fraction of a texel
    // (the bricks are 512 texels wide), except where 64 linear steps jump over a feature
    // that 256 see: at most 1 % of the pixels.
    let (_c, mut renderer) = common::renderer();
    let bricks = Material::resolve("bricks").unwrap();
    let off = [("self_shadow", "false")];
    let fine = hit(
        &mut renderer,
        "relief",
        &bricks,
        "plane",
        &oblique(),
        &[("linear_steps", "64"), ("binary_steps", "8"), off[0]],
        OutputMode::Hit,
    );
    let finer = hit(
        &mut renderer,
        "relief",
        &bricks,
        "plane",
        &oblique(),
        &[("linear_steps", "256"), ("binary_steps", "16"), off[0]],
        OutputMode::Hit,
    );
    let e = uv_errors(&fine, &finer, 512.0);
    eprintln!(
        "64+8 vs 256+16: mean {:.4} texels, p95 {:.4}, p99 {:.4}",
        mean(&e),
        percentile(&e, 0.95),
        percentile(&e, 0.99)
    );
    assert!(percentile(&e, 0.95) < 0.25, "p95 {}", percentile(&e, 0.95));
    assert!(percentile(&e, 0.99) < 1.0, "p99 {}", percentile(&e, 0.99));
}

#[test]
fn too_few_steps_make_stair_steps_and_enough_steps_do_not() {
    // Fig. 52: at a low angle, 6 + 2 is far from the converged hit, 11 + 5 much nearer, and
    // 11 + 5 differs from 64 + 8 by little.
    let (_c, mut renderer) = common::renderer();
    let bricks = Material::resolve("bricks").unwrap();
    let scene =
        Scene { camera: Camera { pitch: 65.0, distance: 2.2, ..Camera::default() }, ..Scene::default() };
    let run = |r: &mut Renderer, l: &str, b: &str| {
        hit(
            r,
            "relief",
            &bricks,
            "plane",
            &scene,
            &[("linear_steps", l), ("binary_steps", b), ("self_shadow", "false")],
            OutputMode::Hit,
        )
    };
    let reference = run(&mut renderer, "256", "16");
    let coarse = uv_errors(&run(&mut renderer, "6", "2"), &reference, 512.0);
    let thesis = uv_errors(&run(&mut renderer, "11", "5"), &reference, 512.0);
    let fine = uv_errors(&run(&mut renderer, "64", "8"), &reference, 512.0);
    let (c, t, f) = (mean(&coarse), mean(&thesis), mean(&fine));
    eprintln!("mean hit error vs 256+16 (texels): 6+2 {c:.3}, 11+5 {t:.3}, 64+8 {f:.3}");
    assert!(c > 2.0, "6 + 2 should be visibly wrong: {c}");
    assert!(c > 3.0 * t, "11 + 5 should be much better than 6 + 2: {t} vs {c}");
    assert!(f < 0.5 * t && f < 0.5, "64 + 8 should be close to converged: {f}");
    // Stair steps: at 6 + 2 many pixels are off by more than a texel.
    let off = coarse.iter().filter(|&&e| e > 1.0).count() as f32 / coarse.len() as f32;
    assert!(off > 0.2, "{off}");
}

#[test]
fn a_flat_relief_is_hit_at_its_depth_by_every_tracer() {
    // Height 0.5 everywhere: depth 1 - 128/255 in the map. Every tracer must find a hit at
    // that depth, at the coordinate the ray reaches there; relief and POM to within their
    // precision, steep parallax to within one of its steps.
    let (_c, mut renderer) = common::renderer();
    let flat = flat_material("flat-half", [128, 128, 128], 0.5);
    let depth = 1.0 - 128.0 / 255.0;
    let scene = oblique();
    let relief = hit(&mut renderer, "relief", &flat, "plane", &scene, &[], OutputMode::Hit);
    // The cone tracers: over a flat field every cone is the widest (nothing rises), each step
    // closes most of the gap, the binary search the rest.
    let cases = [
        ("relief", 1.0 / (11.0 * 32.0)),
        ("pom", 1e-3),
        ("steep_parallax", 1.0 / 32.0),
        ("cone_step", 1.0 / 32.0 / 64.0),
        ("relaxed_cone", 1.0 / 64.0),
    ];
    for (id, tolerance) in cases {
        let h = hit(&mut renderer, id, &flat, "plane", &scene, &[], OutputMode::Hit);
        let mut drawn = 0;
        for p in h.pixels().filter(|p| p[0] != NO_HIT) {
            assert!((p[2] - depth).abs() <= tolerance + 1e-4, "{id}: depth {} vs {depth}", p[2]);
            drawn += 1;
        }
        assert!(drawn > 4000, "{id}: {drawn} pixels");
        // The same (u, v) as relief, to within what the depth tolerance moves it: at 45°
        // the ray moves depth_scale = 0.06 per unit of depth, 0.06 * 512 = 31 texels.
        let e = uv_errors(&h, &relief, 512.0);
        let allowed = (tolerance + 1.0 / (11.0 * 32.0)) * 0.06 * 512.0 * 1.5 + 0.01;
        assert!(percentile(&e, 1.0) <= allowed, "{id}: {} texels (allowed {allowed})", percentile(&e, 1.0));
    }
}

#[test]
fn the_steps_output_counts_linear_then_binary_fetches() {
    let (_c, mut renderer) = common::renderer();
    let scene = oblique();
    let no_shadow = [("self_shadow", "false")];
    // At the top (height 1, depth 0) the first linear sample is already inside: 1 + 5.
    let top = flat_material("flat-top", [128, 128, 128], 1.0);
    let s = hit(&mut renderer, "relief", &top, "plane", &scene, &no_shadow, OutputMode::Steps);
    let counts: Vec<f32> = s.pixels().filter(|p| p[0] != NO_HIT).map(|p| p[0]).collect();
    assert!(counts.len() > 4000);
    assert!(counts.iter().all(|&c| c == 1.0 + 5.0), "{:?}", &counts[..8]);
    // At depth 1 - 128/255 = 0.498: the first sample inside is the 6th of 11 (6/11 = 0.545),
    // then 5 binary steps: 11. With 7 + 3: 4th of 7 (0.571), 4 + 3 = 7.
    let half = flat_material("flat-half-steps", [128, 128, 128], 0.5);
    for (l, b, want) in [("11", "5", 11.0), ("7", "3", 7.0)] {
        let s = hit(
            &mut renderer,
            "relief",
            &half,
            "plane",
            &scene,
            &[("linear_steps", l), ("binary_steps", b), no_shadow[0]],
            OutputMode::Steps,
        );
        let drawn: Vec<f32> = s.pixels().filter(|p| p[0] != NO_HIT).map(|p| p[0]).collect();
        assert!(drawn.len() > 4000, "{l} + {b}: only {} pixels drawn", drawn.len());
        assert!(drawn.iter().all(|&c| c == want), "{l} + {b}");
    }
    // The hit output carries the same count in its alpha.
    let h = hit(&mut renderer, "relief", &half, "plane", &scene, &no_shadow, OutputMode::Hit);
    let drawn: Vec<f32> = h.pixels().filter(|p| p[0] != NO_HIT).map(|p| p[3]).collect();
    assert!(drawn.len() > 4000, "only {} pixels drawn", drawn.len());
    assert!(drawn.iter().all(|&c| c == 11.0));
    // The cone tracers count their cone-map reads the same way: at the top the first read
    // is already inside, then the binary search: 1 + 6, or 1 + 3.
    for id in ["cone_step", "relaxed_cone"] {
        for (b, want) in [("6", 7.0), ("3", 4.0)] {
            let set = [("binary_steps", b), no_shadow[0]];
            let s = hit(&mut renderer, id, &top, "plane", &scene, &set, OutputMode::Steps);
            let counts: Vec<f32> = s.pixels().filter(|p| p[0] != NO_HIT).map(|p| p[0]).collect();
            assert!(counts.len() > 4000 && counts.iter().all(|&c| c == want), "{id} {b}: {:?}", &counts[..4]);
        }
        // With the shadow ray on, its reads are counted too.
        let s = hit(&mut renderer, id, &half, "plane", &scene, &[], OutputMode::Steps);
        let n = hit(&mut renderer, id, &half, "plane", &scene, &no_shadow, OutputMode::Steps);
        let more = s.pixels().zip(n.pixels()).filter(|(a, b)| a[0] != NO_HIT && a[0] > b[0]).count();
        assert!(more > 4000, "{id}: the shadow ray's reads are not counted ({more} pixels)");
    }
}

#[test]
fn a_grazing_light_shadows_the_bricks_and_an_overhead_light_shadows_nothing_flat() {
    let (_c, mut renderer) = common::renderer();
    let front = Scene { camera: View::Front.camera(), ..Scene::default() };
    let bricks = "bricks";
    for id in ["relief", "pom", "cone_step", "relaxed_cone"] {
        let effect = common::technique(id);
        let shadow = values(&effect, &[("self_shadow", "true")]);
        let open = values(&effect, &[("self_shadow", "false")]);
        // A low light from the left: bricks shadow the mortar to their right.
        let low = Scene { light: Vec3::new(-6.0, 0.0, 0.9), ..front };
        let with = common::render(&mut renderer, id, bricks, "plane", low, &shadow, SIZE);
        let without = common::render(&mut renderer, id, bricks, "plane", low, &open, SIZE);
        let darker = with
            .pixels()
            .zip(without.pixels())
            .filter(|(a, b)| {
                (a[0] as i32 + a[1] as i32 + a[2] as i32) + 30 < (b[0] as i32 + b[1] as i32 + b[2] as i32)
            })
            .count() as f32
            / (SIZE * SIZE) as f32;
        eprintln!("{id}: {:.1} % of the pixels darkened by self-shadowing", darker * 100.0);
        assert!(darker > 0.02, "{id}: {darker}");
        // A flat material under an overhead light: nothing to cast a shadow.
        let flat = flat_material(&format!("flat-{id}"), [180, 90, 60], 0.6);
        let mesh = assets::resolve_model("plane").unwrap();
        let high = Scene { light: Vec3::new(0.0, 0.0, 5.0), ..front };
        let a = renderer.render_image(&effect, &flat, &mesh, &high, &shadow, (SIZE, SIZE)).unwrap();
        let b = renderer.render_image(&effect, &flat, &mesh, &high, &open, (SIZE, SIZE)).unwrap();
        assert_eq!(relieflab::picture::pixel_difference(&a, &b), (0, 0), "{id}");
    }
}

#[test]
fn depth_correction_puts_the_occlusion_boundary_where_the_geometry_is() {
    // A relief plane (red, flat at depth 1: its surface lies depth_scale texture units =
    // 0.1 * 2 = 0.2 object units behind the polygon, as the plane is 2 units per tile)
    // crossed by a real polygon (blue) tilted 30° about x, so that its z = y * tan 30°.
    // With depth correction the polygon disappears behind the relief where its z < -0.2;
    // without, where z < 0. Seen from the front, the boundary is a row of the picture.
    let (_c, mut renderer) = common::renderer();
    for id in ["relief", "cone_step", "relaxed_cone"] {
        let relief = common::technique(id);
        let texture = common::technique("texture");
        let red = flat_material("depth-red", [220, 20, 20], 0.0);
        let blue = flat_material("depth-blue", [20, 20, 220], 0.0);
        let plane = assets::resolve_model("plane").unwrap();
        let camera = Camera { distance: 3.0, ..View::Front.camera() };
        let scene = Scene { camera, light: Vec3::new(0.0, 0.0, 5.0), ..Scene::default() };
        let tilt = Mat4::from_rotation_x(30f32.to_radians());
        let size = 256u32;
        let boundary_row = |renderer: &mut Renderer, correct: &str| -> i32 {
            let v = values(
                &relief,
                &[("depth_scale", "0.1"), ("depth_correction", correct), ("self_shadow", "false")],
            );
            let none = Values::new();
            let layers = [
                Layer { effect: &relief, material: &red, mesh: &plane, values: &v, world: Mat4::IDENTITY },
                Layer { effect: &texture, material: &blue, mesh: &plane, values: &none, world: tilt },
            ];
            let img = renderer.render_layers(&layers, &scene, (size, size)).unwrap();
            // Down the middle column: blue (polygon in front) above, red (relief) below.
            let column: Vec<bool> = (0..size)
                .map(|y| {
                    let p = img.get_pixel(size / 2, y);
                    p[2] > p[0]
                })
                .collect();
            let first_red = column.iter().position(|&blue| !blue).expect("no relief visible");
            assert!(column[..first_red].iter().all(|&b| b) && first_red > 10, "not one boundary");
            first_red as i32
        };
        // Where geometry puts the boundary: the point of the tilted polygon at z = z0, x = 0.
        let row_of = |z0: f32| -> i32 {
            let y_local = z0 / 30f32.to_radians().sin();
            let p = tilt.transform_point3(Vec3::new(0.0, y_local, 0.0));
            let clip = camera.projection(1.0) * camera.view() * p.extend(1.0);
            let ndc_y = clip.y / clip.w;
            ((1.0 - ndc_y) * 0.5 * size as f32) as i32
        };
        let on = boundary_row(&mut renderer, "true");
        let off = boundary_row(&mut renderer, "false");
        eprintln!(
            "{id}: boundary row: correction on {on} (geometry {}), off {off} (geometry {})",
            row_of(-0.2),
            row_of(0.0)
        );
        assert!((on - row_of(-0.2)).abs() <= 2, "{id}: on: {on} vs {}", row_of(-0.2));
        assert!((off - row_of(0.0)).abs() <= 2, "{id}: off: {off} vs {}", row_of(0.0));
        assert!((on - off).abs() > 10, "{id}: depth correction should move the boundary");
    }
}

#[test]
fn an_off_by_one_in_the_search_fails_the_golden() {
    // The tracers' golden tolerance must catch one binary step too few.
    let (_c, mut renderer) = common::renderer();
    let effect = common::technique("relief");
    let mesh = assets::resolve_model("plane").unwrap();
    let scene = Scene { camera: View::Oblique.framing(&mesh), ..Scene::default() };
    let v = values(&effect, &[("binary_steps", "4")]);
    let image = common::render(&mut renderer, "relief", &effect.material, "plane", scene, &v, 256);
    let reference =
        image::open(common::root().join("tests/golden/relief_plane_oblique.png")).unwrap().to_rgba8();
    let (worst, differing) = relieflab::picture::pixel_difference(&reference, &image);
    eprintln!("binary_steps 4 vs 5: {differing} pixels differ, by up to {worst}");
    // The bound relief's golden cases use: its manifest's [check].
    let fuzzy =
        relieflab::golden::Tolerance::of(&effect.check).fuzzy.expect("relief's [check] has a fuzzy bound");
    assert!(worst > fuzzy.max_diff || differing > fuzzy.pixels, "the golden bound would not notice");
}

#[test]
fn dual_depth_shows_the_background_through_the_teapot_where_single_layer_relief_cannot() {
    // Front view, a shallow relief (little parallax), so a pixel's ray stays near the texel
    // its polygon point has: where the teapot covers that texel (well inside its outline)
    // the ray must hit; where it does not (well outside, or in the handle's hole) it must
    // pass through to the background. Single-layer relief of the front layer hits everywhere.
    let (_context, mut renderer) = common::renderer();
    let scene = Scene { camera: View::Front.camera(), ..Scene::default() };
    let tiles = Material::resolve("tiles").unwrap();
    let where_uv = hit(&mut renderer, "texture", &tiles, "plane", &scene, &[], OutputMode::Hit);
    let shallow = [("depth_scale", "0.04")];
    let dual = hit(&mut renderer, "dual_depth", &tiles, "plane", &scene, &shallow, OutputMode::Hit);
    let teapot = assets::resolve_model("teapot").unwrap();
    let front = assets::bakers::dual_depth::front_material(&teapot, 512, 0.05, [200, 150, 80]);
    let single = hit(
        &mut renderer,
        "relief",
        &front,
        "plane",
        &scene,
        &[("depth_scale", "0.04"), ("linear_steps", "48")],
        OutputMode::Hit,
    );
    // The CPU's layers at 128², with a margin of 4 texels around the outline left out.
    let n = 128i64;
    let cover = assets::bakers::dual_depth::layers(&teapot, n as u32, 0.05);
    let covered =
        |x: i64, y: i64| x >= 0 && y >= 0 && x < n && y < n && cover[(y * n + x) as usize].is_some();
    let sure = |u: f32, v: f32, inside: bool| {
        let (x, y) = ((u * n as f32) as i64, ((1.0 - v) * n as f32) as i64);
        (-4..=4).all(|dy| (-4..=4).all(|dx| covered(x + dx, y + dy) == inside))
    };
    let (mut hits_inside, mut misses_outside, mut inside, mut outside, mut single_misses) = (0, 0, 0, 0, 0);
    for ((p, d), s) in where_uv.pixels().zip(dual.pixels()).zip(single.pixels()) {
        if p[0] == NO_HIT {
            continue; // not on the plane
        }
        single_misses += (s[0] == NO_HIT) as u32;
        if sure(p[0], p[1], true) {
            inside += 1;
            hits_inside += (d[0] != NO_HIT) as u32;
        } else if sure(p[0], p[1], false) {
            outside += 1;
            misses_outside += (d[0] == NO_HIT) as u32;
        }
    }
    assert!(inside > 1000 && outside > 1000, "{inside} inside, {outside} outside");
    assert_eq!(hits_inside, inside, "every ray into the teapot hits it");
    assert_eq!(misses_outside, outside, "every ray past it (outline, handle's hole) reaches the background");
    assert_eq!(single_misses, 0, "single-layer relief draws every pixel of the plane");
}

#[test]
fn displacement_of_a_flat_height_map_is_bump_mapping_and_of_bricks_has_a_silhouette() {
    let (_context, mut renderer) = common::renderer();
    let mesh = assets::resolve_model("plane").unwrap();
    let scene = oblique();
    let render = |renderer: &mut Renderer, id: &str, material: &Material| {
        let effect = common::technique(id);
        renderer.render_image(&effect, material, &mesh, &scene, &Values::new(), (SIZE, SIZE)).unwrap()
    };
    // Flat at the top (h = 1): nothing moves, the lighting is bump mapping's.
    let flat = flat_material("displacement-flat", [180, 120, 90], 1.0);
    let (stats, _) =
        golden::flip(&render(&mut renderer, "bump", &flat), &render(&mut renderer, "displacement", &flat));
    assert!(stats.mean < 0.002 && stats.p99 < 0.02, "flat displacement vs bump: {stats:?}");
    // Bricks: the geometry moves, so the outline does; the hit depth is the relief's own
    // (within what the grid's linear pieces and the bilinear field allow).
    let bricks = Material::resolve("bricks").unwrap();
    let d = hit(&mut renderer, "displacement", &bricks, "plane", &scene, &[], OutputMode::Hit);
    let r = hit(&mut renderer, "relief", &bricks, "plane", &scene, &RELIEF_64_8, OutputMode::Hit);
    let errors = uv_errors(&d, &r, bricks.height.width as f32);
    let median = errors[errors.len() / 2];
    assert!(median < 1.0, "displacement and relief 64 + 8 hit the same texels: median {median}");
    let drawn = |img: &FloatImage| img.pixels().filter(|p| p[0] != NO_HIT).count();
    assert_ne!(drawn(&d), drawn(&r), "the displaced outline differs from the polygon's");
}

#[test]
fn the_prewarp_without_depth_is_texture_mapping_and_with_depth_agrees_with_relief() {
    let (_context, mut renderer) = common::renderer();
    let bricks = Material::resolve("bricks").unwrap();
    let texels = bricks.height.width as f32;
    let scene = oblique();
    // depth_scale 0: every texel stays where it is; what each pixel shows is the texel
    // under its own texture coordinate (within half a texel's diagonal: nearest lookup of
    // the source coordinates).
    let flat = hit(
        &mut renderer,
        "relief_texture",
        &bricks,
        "plane",
        &scene,
        &[("depth_scale", "0")],
        OutputMode::Hit,
    );
    let plain = hit(&mut renderer, "texture", &bricks, "plane", &scene, &[], OutputMode::Hit);
    let drawn = |img: &FloatImage| img.pixels().filter(|p| p[0] != NO_HIT).count();
    let (a, b) = (drawn(&flat), drawn(&plain));
    assert!(a.abs_diff(b) <= b / 100, "the same pixels are drawn: {a} vs {b}");
    let e = uv_errors(&flat, &plain, texels);
    let worst = e[e.len() * 99 / 100];
    assert!(worst <= 0.75, "flat pre-warp vs texture mapping: p99 {worst} texels");
    // The colour without light is the texture's (linear vs trilinear filtering aside).
    let unlit =
        [("depth_scale", "0"), ("ambient", "1,1,1,1"), ("diffuse", "0,0,0,1"), ("specular", "0,0,0,1")];
    let effect = common::technique("relief_texture");
    let mesh = assets::resolve_model("plane").unwrap();
    let warped = renderer
        .render_image(&effect, &bricks, &mesh, &scene, &values(&effect, &unlit), (SIZE, SIZE))
        .unwrap();
    let texture = renderer
        .render_image(&common::technique("texture"), &bricks, &mesh, &scene, &Values::new(), (SIZE, SIZE))
        .unwrap();
    let (stats, _) = golden::flip(&texture, &warped);
    assert!(stats.mean < 0.06, "unlit flat pre-warp vs texture mapping: {stats:?}");
    // With the bricks' depth, at 45°, the pre-warp shows what relief mapping hits.
    let warped = hit(&mut renderer, "relief_texture", &bricks, "plane", &scene, &[], OutputMode::Hit);
    let relief = hit(&mut renderer, "relief", &bricks, "plane", &scene, &RELIEF_64_8, OutputMode::Hit);
    let e = uv_errors(&warped, &relief, texels);
    let (median, p90) = (e[e.len() / 2], e[e.len() * 9 / 10]);
    eprintln!("pre-warp vs relief 64 + 8 at 45°: median {median:.2}, p90 {p90:.2} texels");
    assert!(median < 0.75 && p90 < 1.5, "pre-warp vs relief: median {median}, p90 {p90} texels");
}

#[test]
fn parallax_scrolling_moves_each_layer_by_its_depth_and_holds_the_pivot_still() {
    // At time t the viewer is at x = speed·t; a layer at distance z shows, at the picture's u,
    // its own u - x(1 - z_p/z). So the trees' mask at t is the mask at 0 moved by that much,
    // the hills (the pivot) do not move, and the frames differ.
    let (_context, mut renderer) = common::renderer();
    let tiles = Material::resolve("tiles").unwrap();
    let effect = common::technique("parallax_scroll");
    let default = |name: &str| effect.editable().find(|(n, _)| *n == name).unwrap().1.default.as_f32();
    let (speed, pivot) = (default("speed"), default("pivot_depth"));
    let frame = |renderer: &mut Renderer, t: f32| {
        let scene = Scene { camera: View::Front.camera(), time: t, ..Scene::default() };
        hit(renderer, "parallax_scroll", &tiles, "plane", &scene, &[], OutputMode::Hit)
    };
    let (f0, t) = (frame(&mut renderer, 0.0), 1.5);
    let ft = frame(&mut renderer, t);
    // The distance of the layer a pixel shows: the hit output's depth times the mountains'.
    let mountains = default("mountains_depth");
    let z_of = |p: [f32; 4]| p[2] * mountains;
    let n = SIZE as usize;
    let cell = |u: f32, v: f32| {
        (((u.rem_euclid(1.0)) * n as f32) as usize).min(n - 1) + n * ((v * n as f32) as usize).min(n - 1)
    };
    let mut at0 = vec![None; n * n];
    for p in f0.pixels().filter(|p| p[0] != NO_HIT) {
        at0[cell(p[0], p[1])] = Some(z_of(p));
    }
    // A layer seen at time t is, at its shifted place in frame 0, the same layer or hidden
    // by a nearer one; the trees, in front of everything, are exactly where they were.
    for (name, z) in
        [("trees", default("trees_depth")), ("hills", default("hills_depth")), ("mountains", mountains)]
    {
        let agreement = |s: f32| {
            let (mut ok, mut total) = (0, 0);
            for p in ft.pixels().filter(|p| p[0] != NO_HIT && (z_of(*p) - z).abs() < 1e-3) {
                if let Some(was) = at0[cell(p[0] - s, p[1])] {
                    total += 1;
                    ok += (was <= z + 1e-3) as usize;
                }
            }
            (ok as f64 / total as f64, total)
        };
        let s = speed * t * (1.0 - pivot / z);
        let (agree, total) = agreement(s);
        // Pixel edges (one texture cell per pixel) account for the rest.
        assert!(total > n * n / 40 && agree > 0.94, "{name}: moved by {s:.3}, {agree:.3} of {total} agree");
        // Any other motion agrees less (the check can tell); the mountains, mostly behind
        // the hills, pass either way.
        for wrong in [s - 0.05, s + 0.05].into_iter().filter(|_| name != "mountains") {
            let (other, _) = agreement(wrong);
            assert!(
                other < agree - 0.005,
                "{name}: a shift of {wrong:.3} agrees as well ({other:.3} vs {agree:.3})"
            );
        }
    }
    let moved = f0.pixels().zip(ft.pixels()).filter(|(a, b)| a[2] != b[2]).count();
    assert!(moved > n * n / 20, "the layers moved: {moved} pixels changed layer");
}

#[test]
fn steep_parallax_reads_the_level_of_detail_it_is_given() {
    // §6.3: every fetch of the search at the level `lod`. Level 0 is the full-resolution
    // field; level 4 averages 16 × 16 texels: the picture changes, and the probe's reads
    // follow the level-4 field, not the full one.
    let (_context, mut renderer) = common::renderer();
    let material = Material::resolve("bricks").unwrap();
    let scene = oblique();
    let picture = |renderer: &mut Renderer, lod: &str| {
        common::render(
            renderer,
            "steep_parallax",
            "bricks",
            "plane",
            scene,
            &values(&common::technique("steep_parallax"), &[("lod", lod)]),
            SIZE,
        )
    };
    let (sharp, blurred) = (picture(&mut renderer, "0"), picture(&mut renderer, "4"));
    let (stats, _) = golden::flip(&sharp, &blurred);
    assert!(stats.mean > 0.01, "lod 4 looks like lod 0: {stats:?}");
    let field = relieflab::truth::DepthField::from_height(&material.height);
    // The level-4 field as glGenerateMipmap makes it: 16 × 16 blocks averaged.
    let k = 16;
    let (w, h) = (field.width / k, field.height / k);
    let mut level4 = relieflab::truth::DepthField { width: w, height: h, data: vec![0.0; w * h] };
    for j in 0..h {
        for i in 0..w {
            let mut sum = 0.0;
            for y in 0..k {
                for x in 0..k {
                    sum += field.data[(j * k + y) * field.width + i * k + x];
                }
            }
            level4.data[j * w + i] = sum / (k * k) as f64;
        }
    }
    let effect = common::technique("steep_parallax");
    let plane = assets::resolve_model("plane").unwrap();
    for (lod, own, other) in [("0", &field, &level4), ("4", &level4, &field)] {
        let values = values(&effect, &[("lod", lod)]);
        let mut near = Vec::new();
        let mut far = Vec::new();
        for pixel in [(40, 60), (64, 64), (90, 80), (30, 100)] {
            let i = relieflab::inspect::inspect(
                &mut renderer,
                &effect,
                &material,
                &plane,
                &scene,
                &values,
                (SIZE, SIZE),
                pixel,
            )
            .unwrap();
            for f in &i.probed.fetches {
                let uv = f.uv.as_dvec2();
                near.push((f.map_depth as f64 - own.sample(uv)).abs());
                far.push((f.map_depth as f64 - other.sample(uv)).abs());
            }
        }
        let (near, far) =
            (near.iter().sum::<f64>() / near.len() as f64, far.iter().sum::<f64>() / far.len() as f64);
        assert!(near < 3.0 / 255.0, "lod {lod}: the reads are {near:.4} from their own level's field");
        assert!(far > 3.0 * near, "lod {lod}: the reads are as near the other level ({far:.4} vs {near:.4})");
    }
}

#[test]
fn cone_step_refined_after_its_steps_run_out_is_at_least_as_accurate() {
    // §6.4.1: when the cone steps run out before a crossing, a binary search to depth 1.
    // At 80° with fewer steps than the default many rays run out; refined, they end nearer
    // relief 64 + 8; at the default (32) none runs out and the two are the same. (With very
    // few steps, 6, the bracket from the last point above to depth 1 holds several
    // crossings and the search can land on a later one, Fig. 39's failure: the README says
    // so, and this test does not hide it behind a chosen count.)
    let (_context, mut renderer) = common::renderer();
    let material = Material::resolve("bricks").unwrap();
    let scene =
        Scene { camera: View::Grazing.framing(&assets::resolve_model("plane").unwrap()), ..Scene::default() };
    let reference = hit(&mut renderer, "relief", &material, "plane", &scene, &RELIEF_64_8, OutputMode::Hit);
    let texels = material.height.width as f32;
    let error = |renderer: &mut Renderer, steps: &str, refine: &str| {
        let set = [("cone_steps", steps), ("refine_exhausted", refine)];
        mean(&uv_errors(
            &hit(renderer, "cone_step", &material, "plane", &scene, &set, OutputMode::Hit),
            &reference,
            texels,
        ))
    };
    for steps in ["12", "20", "32"] {
        let (refined, unrefined) =
            (error(&mut renderer, steps, "true"), error(&mut renderer, steps, "false"));
        assert!(refined <= unrefined, "{steps} steps: refined {refined:.3} texels, unrefined {unrefined:.3}");
        if steps == "12" {
            assert!(
                refined < 0.9 * unrefined,
                "12 steps: refined {refined:.3} is not better than {unrefined:.3}"
            );
        }
    }
}
