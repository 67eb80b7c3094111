//! RenderMonkey import (`effect::rfx`) on the project's own small `.rfx` fixtures, one per
//! feature (tests/fixtures/rfx/): passes in PASS_INDEX order with the disabled one and the
//! one without shaders left out, variables from three scopes, a dynamic matrix, semantics,
//! a stream map, a model by name, a texture beside the workspace and a missing one, legacy
//! built-ins, an ES effect with a cube map, DirectX refused, malformed XML named. The real
//! corpus (../shared/rfx, GPL) is run by .ci/run, not here.

mod common;

use relieflab::effect::rfx;
use relieflab::render::{Scene, Values, View};

fn fixture(name: &str) -> std::path::PathBuf {
    common::root().join("tests/fixtures/rfx").join(name)
}

fn file<'a>(e: &'a rfx::Imported, name: &str) -> &'a str {
    let bytes = &e.files.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no {name}")).1;
    std::str::from_utf8(bytes).unwrap()
}

#[test]
fn a_workspace_imports_its_opengl_effects_and_refuses_directx() {
    let ws = rfx::read(&fixture("features.rfx")).unwrap();
    let names: Vec<&str> = ws.effects.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names, ["Two Passes", "ES Quad"]);
    assert_eq!(ws.refused.len(), 1);
    assert!(ws.refused[0].0 == "HLSL Only" && ws.refused[0].1.contains("DirectX"), "{:?}", ws.refused);
    let two = &ws.effects[0];
    assert_eq!(two.id, "two_passes");
    let toml = file(two, "technique.toml");
    // PASS_INDEX order, the disabled pass and the one without shaders left out (and said).
    let background = toml.find("name = \"Background\"").expect("pass 0");
    let object = toml.find("name = \"Object\"").expect("pass 1");
    assert!(background < object, "{toml}");
    assert!(!toml.contains("Switched Off") && !toml.contains("No Shaders"));
    assert!(two.warnings.iter().any(|w| w.contains("`Switched Off` is disabled")));
    assert!(two.warnings.iter().any(|w| w.contains("`No Shaders` has no vertex and fragment shader")));
    // Variables: the effect's Tint over the group's, the workspace's Gain with its range,
    // an int, a bool, a 2×2 dynamic matrix column by column, a semantic.
    assert!(toml.contains("[variables.Tint]\ntype = \"color\"\ndefault = [0.0, 1.0, 0.0, 1.0]"), "{toml}");
    assert!(toml.contains("[variables.Gain]\ntype = \"float\"\ndefault = 0.25\nmin = 0.0\nmax = 1.0"));
    assert!(toml.contains("[variables.Steps]\ntype = \"int\"\ndefault = 3"));
    assert!(toml.contains("[variables.Flip]\ntype = \"bool\"\ndefault = true"));
    assert!(toml.contains("[variables.Scale]\ntype = \"mat2\"\ndefault = [1.0, 0.0, 0.5, 1.0]"));
    assert!(toml.contains("[variables.Clock]\nsemantic = \"Time0_X\""));
    // The stream map, the model, the textures (one copied, one a named stand-in).
    assert!(toml.contains("inPosition = \"position\"") && toml.contains("inUV = \"texcoord0\""));
    assert!(toml.contains("inColor = \"color\""), "the colour channel: {toml}");
    // An attribute no stream feeds reads a constant; a sampler with no texture a stand-in.
    assert!(toml.contains("inQuality = \"constant\""), "{toml}");
    assert!(two.warnings.iter().any(|w| w.contains("`inQuality` has no stream")));
    assert!(toml.contains("[passes.textures.Lonely]\nfile = \"lonely.standin.png\""), "{toml}");
    assert!(toml.contains("model = \"teapot\""));
    assert!(two.files.iter().any(|(n, _)| n == "checker.png"));
    assert!(two.warnings.iter().any(|w| w.contains("Missing.tga") && w.contains("stand-in")));
    // Shaders: one file per shader, the import named after `#version`; 1.10 is compiled as
    // 1.20 (what RenderMonkey's drivers accepted), saying so.
    let vert = file(two, "two_passes.background.vert");
    assert!(vert.starts_with("#version 120\n// Imported by relieflab from features.rfx"), "{vert}");
    assert!(vert.contains("the workspace says `#version 110`"), "{vert}");
    assert!(
        file(two, "two_passes.object.frag").starts_with("#version 120\n"),
        "no #version: compiled as 1.20"
    );
    // The ES effect: its cube map is a cube stand-in.
    let es = &ws.effects[1];
    assert!(file(es, "technique.toml").contains("kind = \"cube\""));
    assert!(es.warnings.iter().any(|w| w.contains("Snow.dds") && w.contains("cube")));
}

#[test]
fn an_imported_effect_renders_its_passes_in_order_and_the_es_one_samples_its_cube() {
    let (_context, mut renderer) = common::renderer();
    let glsl = common::root().join("glsl");
    let arg = format!("{}:Two Passes", fixture("features.rfx").display());
    let effect = relieflab::effect::catalog::find(&glsl, &arg).unwrap();
    assert_eq!(effect.passes.len(), 2);
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let teapot = relieflab::assets::resolve_model(&effect.model).unwrap();
    let scene = Scene { camera: View::Oblique.framing(&teapot), ..Scene::default() };
    let img = renderer.render_image(&effect, &material, &teapot, &scene, &Values::new(), (64, 64)).unwrap();
    // Pass 0 paints the teapot red, pass 1 (less-or-equal depth) green over it.
    let green = img.pixels().filter(|p| p[1] > 150 && p[0] < 80).count();
    let red = img.pixels().filter(|p| p[0] > 200 && p[1] < 50).count();
    assert!(green > 400 && red == 0, "{green} green, {red} red pixels");
    // The ES effect (#version 100, precision qualifiers) on the screen-aligned quad.
    let arg = format!("{}:es_quad", fixture("features.rfx").display());
    let es = relieflab::effect::catalog::find(&glsl, &arg).unwrap();
    let quad = relieflab::assets::resolve_model(&es.model).unwrap();
    let img = renderer.render_image(&es, &material, &quad, &scene, &Values::new(), (32, 32)).unwrap();
    let (_, spread) = relieflab::picture::luminance_stats(&img, 0, 32);
    assert!(spread > 5.0, "the cube stand-in's grid shows");
    let centre = img.get_pixel(16, 16).0;
    assert!(centre[1] > centre[0] && centre[1] > centre[2], "+Z face (green) ahead: {centre:?}");
}

#[test]
fn bad_workspaces_name_the_file_and_what_is_wrong() {
    let e = rfx::read(&fixture("malformed.rfx")).unwrap_err().to_string();
    assert!(e.contains("malformed.rfx") && e.contains("line 6"), "{e}");
    let ws = rfx::read(&fixture("directx_only.rfx")).unwrap();
    assert!(ws.effects.is_empty() && ws.refused.len() == 2);
    let glsl = common::root().join("glsl");
    let e = relieflab::effect::catalog::find(&glsl, &fixture("directx_only.rfx").display().to_string())
        .unwrap_err()
        .to_string();
    assert!(e.contains("no OpenGL effect") && e.contains("Bumpy HLSL: a DirectX"), "{e}");
    let arg = format!("{}:Nope", fixture("features.rfx").display());
    let e = relieflab::effect::catalog::find(&glsl, &arg).unwrap_err().to_string();
    assert!(e.contains("no OpenGL effect `Nope`") && e.contains("Two Passes (two_passes)"), "{e}");
    let e = rfx::read(&fixture("absent.rfx")).unwrap_err().to_string();
    assert!(e.contains("absent.rfx") && e.contains("cannot read"), "{e}");
    // Not XML at all, and XML that is not RenderMonkey's.
    let dir = common::scratch("rfx-bad");
    std::fs::write(dir.join("binary.rfx"), [0u8, 159, 146, 150]).unwrap();
    assert!(rfx::read(&dir.join("binary.rfx")).unwrap_err().to_string().contains("line 1"));
    std::fs::write(dir.join("other.rfx"), "<svg></svg>").unwrap();
    assert!(rfx::read(&dir.join("other.rfx"))
        .unwrap_err()
        .to_string()
        .contains("not a RenderMonkey workspace"));
}

#[test]
fn export_then_import_gives_back_the_same_picture() {
    // Every technique a workspace can hold, written as .rfx with its textures beside it and
    // read back: the render equals the direct one. Relief texture mapping, whose maps are
    // made on the CPU per camera, is refused with that reason.
    let exe = env!("CARGO_BIN_EXE_relieflab");
    let dir = common::scratch("rfx-export");
    let (_context, mut renderer) = common::renderer();
    let glsl = common::root().join("glsl");
    let catalog = relieflab::effect::catalog::catalog(&glsl).unwrap();
    for direct in &catalog.effects {
        let out = dir.join(format!("{}.rfx", direct.id));
        let run = std::process::Command::new(exe)
            .args(["export", "-t", &direct.id, "-o", out.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&run.stderr);
        if direct.id == "relief_texture" {
            assert!(!run.status.success() && err.contains("pre-warped map"), "{err}");
            continue;
        }
        assert!(run.status.success(), "{}: {err}", direct.id);
        if direct.subdivide.is_some() {
            // RenderMonkey cannot cut the model: said, and not compared.
            assert!(err.contains("no subdivision"), "{err}");
            continue;
        }
        let back = relieflab::effect::catalog::find(&glsl, out.to_str().unwrap()).unwrap();
        let material = relieflab::assets::Material::resolve(&direct.material).unwrap();
        let mesh = relieflab::assets::resolve_model(&direct.model).unwrap();
        assert_eq!(back.model, direct.model, "{}: the model survives", direct.id);
        let scene = Scene { camera: View::Oblique.framing(&mesh), ..Scene::default() };
        let a = renderer.render_image(direct, &material, &mesh, &scene, &Values::new(), (64, 64)).unwrap();
        let b = renderer.render_image(&back, &material, &mesh, &scene, &Values::new(), (64, 64)).unwrap();
        let (stats, _) = relieflab::golden::flip(&a, &b);
        assert!(stats.mean < 0.002, "{}: round trip FLIP {stats:?}", direct.id);
    }
}

#[test]
fn a_pass_renders_into_a_texture_that_a_later_pass_samples() {
    let (_context, mut renderer) = common::renderer();
    let glsl = common::root().join("glsl");
    let effect =
        relieflab::effect::catalog::find(&glsl, fixture("render_target.rfx").to_str().unwrap()).unwrap();
    assert_eq!(effect.targets.len(), 1);
    assert_eq!((effect.targets[0].width, effect.targets[0].height), (64, 64));
    assert_eq!(
        effect.targets[0].clear_color,
        [0.0, 0.0, 1.0, 1.0],
        "CLEAR_COLOR_VALUE 16711680 = 0xFF0000: blue, red in the low byte"
    );
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    // Pass 0 drew a white disc on blue into the target; pass 1 shows the target on the
    // screen-aligned quad (the plane), filling the picture: blue corners, a white centre.
    let quad = relieflab::assets::resolve_model(&effect.model).unwrap();
    let scene = Scene { camera: View::Front.framing(&quad), ..Scene::default() };
    let img = renderer.render_image(&effect, &material, &quad, &scene, &Values::new(), (64, 64)).unwrap();
    let is_blue = |p: &image::Rgba<u8>| p[2] > 200 && p[0] < 40;
    let is_white = |p: &image::Rgba<u8>| p[0] > 200 && p[1] > 200 && p[2] > 200;
    assert!(
        is_white(img.get_pixel(32, 32)) && is_blue(img.get_pixel(2, 2)) && is_blue(img.get_pixel(61, 61))
    );
    // The disc covers π/16 of the target.
    let white = img.pixels().filter(|p| is_white(p)).count() as f64 / (64.0 * 64.0);
    assert!((white - std::f64::consts::PI / 16.0).abs() < 0.03, "white share {white}");
}

/// The share of pixels whose colour is not `background` (within 12 of 255 per channel).
fn covered(img: &image::RgbaImage, background: [u8; 3]) -> Vec<bool> {
    img.pixels().map(|p| (0..3).any(|k| (p[k] as i32 - background[k] as i32).abs() > 12)).collect()
}

#[test]
fn a_pass_draws_its_own_model_into_a_target_that_the_quad_shows() {
    let (_context, mut renderer) = common::renderer();
    let glsl = common::root().join("glsl");
    let arg = format!("{}:Teapot Through A Target", fixture("states.rfx").display());
    let effect = relieflab::effect::catalog::find(&glsl, &arg).unwrap();
    assert_eq!(effect.model, "plane", "the picture's model: the last pass's quad");
    assert_eq!(effect.passes[0].model.as_deref(), Some("teapot"), "pass 0 draws the teapot");
    assert_eq!(effect.passes[1].model, None);
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let quad = relieflab::assets::resolve_model(&effect.model).unwrap();
    let teapot = relieflab::assets::resolve_model("teapot").unwrap();
    let scene = Scene { camera: View::Oblique.framing(&teapot), ..Scene::default() };
    let img = renderer.render_image(&effect, &material, &quad, &scene, &Values::new(), (64, 64)).unwrap();
    // Independently: the teapot drawn by a built-in technique from the same camera, into a
    // frame of the target's size; its silhouette is the white of the imported picture.
    let plain = relieflab::effect::catalog::find(&glsl, "texture").unwrap();
    let direct = renderer.render_image(&plain, &material, &teapot, &scene, &Values::new(), (64, 64)).unwrap();
    let white = covered(&img, [0, 0, 255]);
    let teapot_mask = covered(&direct, [26, 26, 31]);
    let both = white.iter().zip(&teapot_mask).filter(|(a, b)| **a && **b).count() as f64;
    let either = white.iter().zip(&teapot_mask).filter(|(a, b)| **a || **b).count() as f64;
    assert!(either > 200.0, "the teapot covers part of the picture ({either} pixels)");
    assert!(both / either > 0.9, "silhouettes agree: IoU {}", both / either);
    assert!(img.pixels().all(|p| p[2] > 200), "white or the target's blue, nothing else");
}

#[test]
fn numbered_render_states_alpha_test_and_blend_as_rendermonkey_stores_them() {
    use relieflab::effect::{BlendFactor, Compare};
    let (_context, mut renderer) = common::renderer();
    let glsl = common::root().join("glsl");
    let arg = format!("{}:Alpha Test And Blend", fixture("states.rfx").display());
    let effect = relieflab::effect::catalog::find(&glsl, &arg).unwrap();
    let st = effect.passes[0].states;
    assert_eq!((st.alpha_func, st.alpha_ref), (Some(Compare::Greater), 0.5));
    assert_eq!(st.blend_factors, Some([BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha]));
    // GL_ClearColor 8421376 = 0x808000: red 0, green 0x80, blue 0x80.
    let bg = [0.0, 128.0 / 255.0, 128.0 / 255.0];
    assert!(st.clear_color.iter().zip(bg).all(|(a, b)| (a - b).abs() < 1e-6), "{:?}", st.clear_color);
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let quad = relieflab::assets::resolve_model(&effect.model).unwrap();
    let scene = Scene { camera: View::Front.framing(&quad), ..Scene::default() };
    let img = renderer.render_image(&effect, &material, &quad, &scene, &Values::new(), (64, 64)).unwrap();
    for x in 0..64u32 {
        let a = (x as f32 + 0.5) / 64.0;
        let p = img.get_pixel(x, 32);
        let expect = if a > 0.5 {
            // red · a + background · (1 − a)
            [a, bg[1] * (1.0 - a), bg[2] * (1.0 - a)]
        } else {
            bg
        };
        for k in 0..3 {
            let want = expect[k] * 255.0;
            assert!((p[k] as f32 - want).abs() <= 3.0, "column {x} (alpha {a}): {p:?} against {expect:?}");
        }
    }
}

#[test]
fn predefined_variables_are_fed_and_arrays_keep_their_initialiser() {
    let (_context, mut renderer) = common::renderer();
    let ws = rfx::read(&fixture("states.rfx")).unwrap();
    let imported = ws.effects.iter().find(|e| e.name == "Predefined And Arrays").unwrap();
    assert!(
        imported.warnings.iter().any(|w| w.contains("`colours` is an array of 2")),
        "{:?}",
        imported.warnings
    );
    let toml = file(imported, "technique.toml");
    assert!(
        toml.contains("semantic = \"ViewportWidthInverse\"")
            && toml.contains("semantic = \"Time0_1_Packed\"")
    );
    let glsl = common::root().join("glsl");
    let arg = format!("{}:Predefined And Arrays", fixture("states.rfx").display());
    let effect = relieflab::effect::catalog::find(&glsl, &arg).unwrap();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let quad = relieflab::assets::resolve_model(&effect.model).unwrap();
    // At 60 s of RenderMonkey's 120 s cycle Time0_1 is 0.5; 1/64 × 64 = 1.
    let scene = Scene { time: 180.0, ..Scene::default() };
    let img = renderer.render_image(&effect, &material, &quad, &scene, &Values::new(), (64, 64)).unwrap();
    let p = img.get_pixel(10, 10);
    assert!(p[0] == 255 && (p[1] as i32 - 128).abs() <= 1 && p[2] == 255, "{p:?}");
}

#[test]
fn a_workspace_opened_live_is_imported_again_when_it_changes() {
    // `show -t file.rfx:Effect` follows the workspace itself: editing the shader inside
    // the .rfx imports it again; a broken edit keeps the last good program.
    let (context, mut renderer) = common::renderer();
    let dir = common::scratch("rfx-live");
    std::fs::create_dir_all(&dir).unwrap();
    let rfx = dir.join("states.rfx");
    let text = std::fs::read_to_string(fixture("states.rfx")).unwrap();
    std::fs::write(&rfx, &text).unwrap();
    let spec = std::path::PathBuf::from(format!("{}:Alpha Test And Blend", rfx.display()));
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let quad = relieflab::assets::resolve_model("plane").unwrap();
    let values = Values::new();
    let mut live =
        relieflab::render::live::LiveEffect::open(&mut renderer, &spec, &material, &quad, &values).unwrap();
    live.on_change(std::sync::Arc::new(|| {}));
    assert!(live.files().any(|f| f == rfx), "the workspace is followed");
    let scene = Scene { camera: View::Front.framing(&quad), ..Scene::default() };
    let right_pixel = |renderer: &mut relieflab::render::Renderer,
                       live: &relieflab::render::live::LiveEffect| {
        let target =
            relieflab::gl::Framebuffer::new(&context.gl, 64, 64, relieflab::gl::ColorFormat::Rgba8).unwrap();
        target.bind();
        renderer.draw(&live.prepared, &scene, &values, 64, 64).unwrap();
        let px = target.read_rgba8();
        let at = (32 * 64 + 62) * 4;
        [px[at], px[at + 1], px[at + 2]]
    };
    let wait = |renderer: &mut relieflab::render::Renderer,
                live: &mut relieflab::render::live::LiveEffect| {
        let start = std::time::Instant::now();
        loop {
            if let Some(result) = live.poll(renderer, &material, &quad, &values) {
                return result;
            }
            assert!(start.elapsed().as_secs() < 10, "no change reported 10 s after a save");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
    };
    let red = right_pixel(&mut renderer, &live);
    assert!(red[0] > 200 && red[1] < 40, "{red:?}");
    // Broken: the error names the imported shader; the old program draws on.
    std::fs::write(&rfx, text.replace("vec4(1.0, 0.0, 0.0, uv.x)", "vec4(1.0, 0.0, 0.0, uv.x) +")).unwrap();
    let err = wait(&mut renderer, &mut live).unwrap_err();
    assert!(err.contains("fragment shader"), "{err}");
    assert_eq!(right_pixel(&mut renderer, &live), red);
    // Fixed, now green: the workspace is imported again and drawn.
    std::fs::write(&rfx, text.replace("vec4(1.0, 0.0, 0.0, uv.x)", "vec4(0.0, 1.0, 0.0, uv.x)")).unwrap();
    wait(&mut renderer, &mut live).unwrap();
    let green = right_pixel(&mut renderer, &live);
    assert!(green[1] > 200 && green[0] < 40, "{green:?}");
}

/// A deterministic stream of choices (SplitMix64), for the mutations below.
struct Choices(u64);

impl Choices {
    fn next(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut x = self.0;
        x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((x ^ (x >> 31)) % n as u64) as usize
    }
}

#[test]
fn damaged_workspaces_are_imported_refused_or_named_never_a_panic() {
    // Every fixture with attribute values replaced by what real files get wrong (empty,
    // negative, huge, not numbers, paths) or attributes dropped: each import either
    // succeeds, refuses an effect with a reason, or fails naming the file; what imports is
    // loaded and drawn.
    const VALUES: [&str; 12] =
        ["", "-1", "999999999", "abc", "1e40", "NaN", "0", "3.5", "TRUE", "..\\x.3ds", "-2147483648", "65"];
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let dir = common::scratch("rfx-damaged");
    let mut choices = Choices(11);
    let (mut imported, mut drawn) = (0, 0);
    for name in ["features.rfx", "render_target.rfx", "states.rfx", "directx_only.rfx"] {
        let text = std::fs::read_to_string(fixture(name)).unwrap();
        for round in 0..12 {
            let mut t = text.clone();
            for _ in 0..1 + choices.next(6) {
                let quotes: Vec<usize> = t.match_indices("=\"").map(|(i, _)| i + 2).collect();
                let start = quotes[choices.next(quotes.len())];
                let end = start + t[start..].find('"').unwrap();
                t.replace_range(start..end, VALUES[choices.next(VALUES.len())]);
            }
            let path = dir.join(format!("{round}-{name}"));
            std::fs::write(&path, &t).unwrap();
            let Ok(ws) = rfx::read(&path) else { continue };
            for (effect, reason) in &ws.refused {
                assert!(!reason.is_empty(), "{}: {effect} refused without a reason", path.display());
            }
            let out = dir.join(format!("out-{round}-{name}"));
            for folder in rfx::write(&ws, &out).unwrap() {
                imported += 1;
                let Ok(effect) = relieflab::effect::manifest::load(&folder) else { continue };
                let Ok(mesh) = relieflab::assets::resolve_model_in(&effect.model, &effect.dir()) else {
                    continue;
                };
                let scene = Scene { camera: View::Oblique.framing(&mesh), ..Scene::default() };
                if renderer.render_image(&effect, &material, &mesh, &scene, &Values::new(), (16, 16)).is_ok()
                {
                    drawn += 1;
                }
            }
        }
    }
    assert!(
        imported > 20 && drawn > 10,
        "most damage leaves something to draw: {imported} imported, {drawn} drawn"
    );
}

#[test]
fn dds_textures_beside_the_workspace_are_decoded_a_cube_map_as_six_faces() {
    use ddsfile::{Caps2, D3DFormat, Dds, NewD3dParams};
    let dir = common::scratch("rfx-dds");
    std::fs::create_dir_all(dir.join("Textures")).unwrap();
    let params =
        |format, caps2| NewD3dParams { height: 4, width: 4, depth: None, format, mipmap_levels: None, caps2 };
    // A8R8G8B8, stored B, G, R, A: a 4×4 of orange.
    let mut flat = Dds::new_d3d(params(D3DFormat::A8R8G8B8, None)).unwrap();
    flat.data = [0u8, 128, 255, 255].repeat(16);
    flat.write(&mut std::fs::File::create(dir.join("Textures/Stone.dds")).unwrap()).unwrap();
    // A DXT1 cube map, one colour per face.
    let mut cube =
        Dds::new_d3d(params(D3DFormat::DXT1, Some(Caps2::CUBEMAP | Caps2::CUBEMAP_ALLFACES))).unwrap();
    let faces: [u16; 6] = [0xf800, 0x07e0, 0x001f, 0xffff, 0x0000, 0xf81f];
    cube.data =
        faces.iter().flat_map(|c| [c.to_le_bytes(), c.to_le_bytes(), [0, 0], [0, 0]].concat()).collect();
    cube.write(&mut std::fs::File::create(dir.join("Textures/Sky.dds")).unwrap()).unwrap();
    let fs = "uniform sampler2D stone;\nuniform samplerCube sky;\nvarying vec3 n;\nvoid main() { gl_FragColor = texture2D(stone, vec2(0.5)) * 0.5 + textureCube(sky, n) * 0.5; }";
    let rfx = format!(
        r#"<?xml version="1.0"?><RENDER_MONKEY><RmEffectWorkspace NAME="W" API="">
<Rm2DTextureVariable NAME="StoneTex" API="" FILE_NAME="Textures\Stone.dds"/>
<RmCubemapVariable NAME="SkyTex" API="" FILE_NAME="Textures\Sky.dds"/>
<RmOpenGLEffect NAME="Dds" API="OpenGL"><RmGLPass NAME="P" API="OpenGL" PASS_INDEX="0" ENABLED="TRUE">
<RmGLShader NAME="V" API="OpenGL" PIXEL_SHADER="FALSE"><RmShaderCode TYPE="TEXT"><![CDATA[varying vec3 n;
void main() {{ gl_Position = ftransform(); n = gl_Normal; }}]]></RmShaderCode></RmGLShader>
<RmGLShader NAME="F" API="OpenGL" PIXEL_SHADER="TRUE"><RmShaderCode TYPE="TEXT"><![CDATA[{fs}]]></RmShaderCode></RmGLShader>
<RmTextureObject NAME="stone" API="OpenGL"><RmTextureReference NAME="StoneTex" API=""/></RmTextureObject>
<RmTextureObject NAME="sky" API="OpenGL"><RmTextureReference NAME="SkyTex" API=""/></RmTextureObject>
</RmGLPass></RmOpenGLEffect></RmEffectWorkspace></RENDER_MONKEY>"#
    );
    let path = dir.join("dds.rfx");
    std::fs::write(&path, rfx).unwrap();
    let ws = rfx::read(&path).unwrap();
    let e = &ws.effects[0];
    assert!(!e.warnings.iter().any(|w| w.contains("stand-in")), "{:?}", e.warnings);
    let toml = file(e, "technique.toml");
    assert!(
        toml.contains("file = \"stone.png\"") && toml.contains("file = \"sky.cube.png\"\nkind = \"cube\""),
        "{toml}"
    );
    let png = |name: &str| {
        let bytes = &e.files.iter().find(|(n, _)| n == name).unwrap().1;
        image::load_from_memory(bytes).unwrap().into_rgba8()
    };
    assert_eq!(png("stone.png").get_pixel(2, 2).0, [255, 128, 0, 255]);
    let strip = png("sky.cube.png");
    assert_eq!(strip.dimensions(), (24, 4));
    let want = [[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255], [0, 0, 0], [255, 0, 255]];
    for (k, c) in want.iter().enumerate() {
        assert_eq!(&strip.get_pixel(k as u32 * 4 + 1, 1).0[..3], c, "face {k}");
    }
    // And it renders (the cube map loads from the strip).
    let (_context, mut renderer) = common::renderer();
    let effect =
        relieflab::effect::catalog::find(&common::root().join("glsl"), path.to_str().unwrap()).unwrap();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let sphere = relieflab::assets::resolve_model("sphere").unwrap();
    let scene = Scene { camera: View::Oblique.framing(&sphere), ..Scene::default() };
    renderer.render_image(&effect, &material, &sphere, &scene, &Values::new(), (32, 32)).unwrap();
}

#[test]
fn a_float_target_the_frames_size_accumulates_passes_that_do_not_clear_it() {
    let (_context, mut renderer) = common::renderer();
    let glsl = common::root().join("glsl");
    let arg = format!("{}:Float Target Accumulates", fixture("states.rfx").display());
    let effect = relieflab::effect::catalog::find(&glsl, &arg).unwrap();
    assert!(effect.targets[0].float && effect.targets[0].viewport);
    assert_eq!(effect.targets[0].viewport_scale, [0.5, 1.0]);
    assert_eq!(effect.passes[1].target_clear, relieflab::effect::TargetClear::Depth);
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let quad = relieflab::assets::resolve_model(&effect.model).unwrap();
    let scene = Scene::default();
    // 48 wide: the target follows at half the width (its x = 12 is the picture's middle),
    // not its 64 nor the full 48.
    let img = renderer.render_image(&effect, &material, &quad, &scene, &Values::new(), (48, 48)).unwrap();
    for x in [2u32, 12, 22, 26, 36, 46] {
        let want = if x < 24 { 0.75 * 255.0 } else { 0.25 * 255.0 };
        let got = img.get_pixel(x, 24)[0] as f32;
        assert!((got - want).abs() <= 2.0, "column {x}: {got}, want {want}");
    }
}

#[test]
fn a_3ds_model_beside_the_workspace_is_drawn_and_a_broken_one_is_said() {
    let dir = common::scratch("rfx-3ds");
    std::fs::create_dir_all(dir.join("Models")).unwrap();
    // A tetrahedron, as 3D Studio wrote it.
    let points = [[0.0, 0.0, 1.0], [0.94, 0.0, -0.33], [-0.47, 0.82, -0.33], [-0.47, -0.82, -0.33]];
    let uvs = [[0.5, 1.0], [1.0, 0.0], [0.0, 0.0], [0.5, 0.5]];
    let tris = [[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]];
    std::fs::write(
        dir.join("Models/Tetra.3ds"),
        relieflab::assets::three_ds::write("Tetra", &points, Some(&uvs), &tris),
    )
    .unwrap();
    std::fs::write(dir.join("Models/Broken.3ds"), b"MM\x06\x00").unwrap();
    let workspace = |model: &str| {
        format!(
            r#"<?xml version="1.0"?><RENDER_MONKEY><RmEffectWorkspace NAME="W" API="">
<RmModelData NAME="M" API="" FILE_NAME="{model}"/>
<RmOpenGLEffect NAME="Model" API="OpenGL"><RmGLPass NAME="P" API="OpenGL" PASS_INDEX="0" ENABLED="TRUE">
<RmModelReference NAME="M" API=""/>
<RmGLShader NAME="V" API="OpenGL" PIXEL_SHADER="FALSE"><RmShaderCode TYPE="TEXT"><![CDATA[void main() {{ gl_Position = ftransform(); }}]]></RmShaderCode></RmGLShader>
<RmGLShader NAME="F" API="OpenGL" PIXEL_SHADER="TRUE"><RmShaderCode TYPE="TEXT"><![CDATA[void main() {{ gl_FragColor = vec4(1.0); }}]]></RmShaderCode></RmGLShader>
</RmGLPass></RmOpenGLEffect></RmEffectWorkspace></RENDER_MONKEY>"#
        )
    };
    let path = dir.join("tetra.rfx");
    std::fs::write(&path, workspace("Models\\Tetra.3ds")).unwrap();
    let ws = rfx::read(&path).unwrap();
    let toml = file(&ws.effects[0], "technique.toml");
    assert!(toml.contains("Tetra.3ds"), "{toml}");
    let effect =
        relieflab::effect::catalog::find(&common::root().join("glsl"), path.to_str().unwrap()).unwrap();
    let mesh = relieflab::assets::resolve_model_in(&effect.model, &effect.dir()).unwrap();
    assert_eq!(mesh.triangle_count(), 4);
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let scene = Scene { camera: View::Oblique.framing(&mesh), ..Scene::default() };
    let img = renderer.render_image(&effect, &material, &mesh, &scene, &Values::new(), (32, 32)).unwrap();
    let white = img.pixels().filter(|p| p[0] == 255 && p[1] == 255 && p[2] == 255).count();
    assert!(white > 50, "the tetrahedron is drawn ({white} white pixels)");
    // A broken model: the sphere, with the reason.
    std::fs::write(&path, workspace("Models\\Broken.3ds")).unwrap();
    let ws = rfx::read(&path).unwrap();
    assert!(file(&ws.effects[0], "technique.toml").contains("model = \"sphere\""));
    assert!(
        ws.effects[0].warnings.iter().any(|w| w.contains("Broken.3ds") && w.contains("not a 3DS")),
        "{:?}",
        ws.effects[0].warnings
    );
}

#[test]
fn media_named_by_a_windows_path_are_found_by_name_near_the_workspace() {
    // RenderMonkey saved absolute or install-relative paths; repositories keep the file
    // somewhere near the workspace, often in another letter case.
    let root = common::scratch("rfx-media");
    std::fs::create_dir_all(root.join("workspaces")).unwrap();
    std::fs::create_dir_all(root.join("Media/Textures")).unwrap();
    std::fs::copy(fixture("textures/checker.png"), root.join("Media/Textures/stone.png")).unwrap();
    let rfx = r#"<?xml version="1.0"?><RENDER_MONKEY><RmEffectWorkspace NAME="W" API="">
<Rm2DTextureVariable NAME="StoneTex" API="" FILE_NAME="C:\Program Files\ATI Research Inc\RenderMonkey 1.82\Examples\Media\Textures\Stone.PNG"/>
<RmOpenGLEffect NAME="Found" API="OpenGL"><RmGLPass NAME="P" API="OpenGL" PASS_INDEX="0" ENABLED="TRUE">
<RmGLShader NAME="V" API="OpenGL" PIXEL_SHADER="FALSE"><RmShaderCode TYPE="TEXT"><![CDATA[void main() { gl_Position = ftransform(); gl_TexCoord[0] = gl_MultiTexCoord0; }]]></RmShaderCode></RmGLShader>
<RmGLShader NAME="F" API="OpenGL" PIXEL_SHADER="TRUE"><RmShaderCode TYPE="TEXT"><![CDATA[uniform sampler2D stone;
void main() { gl_FragColor = texture2D(stone, gl_TexCoord[0].st); }]]></RmShaderCode></RmGLShader>
<RmTextureObject NAME="stone" API="OpenGL"><RmTextureReference NAME="StoneTex" API=""/></RmTextureObject>
</RmGLPass></RmOpenGLEffect></RmEffectWorkspace></RENDER_MONKEY>"#;
    let path = root.join("workspaces/found.rfx");
    std::fs::write(&path, rfx).unwrap();
    let ws = rfx::read(&path).unwrap();
    let e = &ws.effects[0];
    assert!(!e.warnings.iter().any(|w| w.contains("stand-in")), "{:?}", e.warnings);
    // Decoded and written again as PNG (never a byte copy): the same pixels.
    let copied = &e.files.iter().find(|(n, _)| n == "stone.png").expect("the texture written").1;
    let written = image::load_from_memory(copied).unwrap().to_rgba8();
    let original = image::open(fixture("textures/checker.png")).unwrap().to_rgba8();
    assert_eq!(written, original);
}

#[test]
fn the_stencil_test_masks_a_later_pass() {
    let (_context, mut renderer) = common::renderer();
    let glsl = common::root().join("glsl");
    let arg = format!("{}:Stencil Mask", fixture("states.rfx").display());
    let effect = relieflab::effect::catalog::find(&glsl, &arg).unwrap();
    assert!(effect.passes.iter().all(|p| p.states.stencil.is_some()));
    assert_eq!(effect.passes[0].states.color_write, [false; 4]);
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let quad = relieflab::assets::resolve_model(&effect.model).unwrap();
    let img = renderer
        .render_image(&effect, &material, &quad, &Scene::default(), &Values::new(), (64, 64))
        .unwrap();
    let red = img.pixels().filter(|p| p[0] > 200 && p[1] < 40 && p[2] < 40).count() as f64 / (64.0 * 64.0);
    let green = img.pixels().filter(|p| p[1] > 200).count();
    assert_eq!(green, 0, "pass 0 writes no colour");
    assert!((red - std::f64::consts::PI / 16.0).abs() < 0.03, "red only inside the disc: share {red}");
    assert!(img.get_pixel(32, 32)[0] > 200 && img.get_pixel(2, 2)[0] < 60);
}

#[test]
fn light_and_material_objects_feed_the_legacy_built_ins() {
    let (_context, mut renderer) = common::renderer();
    let glsl = common::root().join("glsl");
    let arg = format!("{}:Light And Material Objects", fixture("states.rfx").display());
    let effect = relieflab::effect::catalog::find(&glsl, &arg).unwrap();
    assert_eq!(effect.lights.len(), 2);
    let sun = effect.lights.iter().find(|(k, _)| *k == 1).unwrap().1;
    assert_eq!(sun.position, [0.0, 1.0, 0.0, 0.0], "towards the light, as OpenGL's directional position");
    assert_eq!(effect.front_material.unwrap().shininess, 16.0);
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let quad = relieflab::assets::resolve_model(&effect.model).unwrap();
    let img = renderer
        .render_image(&effect, &material, &quad, &Scene::default(), &Values::new(), (16, 16))
        .unwrap();
    // (1, 0.5, 0) · (0.5, 1, 1) = (0.5, 0.5, 0); blue from the directional light 1.
    let p = img.get_pixel(8, 8).0;
    assert!((p[0] as i32 - 128).abs() <= 1 && (p[1] as i32 - 128).abs() <= 1 && p[2] == 255, "{p:?}");
}

#[test]
fn the_depth_range_moves_a_pass_nearer() {
    let (_context, mut renderer) = common::renderer();
    let glsl = common::root().join("glsl");
    let arg = format!("{}:Depth Range", fixture("states.rfx").display());
    let effect = relieflab::effect::catalog::find(&glsl, &arg).unwrap();
    assert_eq!(effect.passes[0].states.depth_range, [0.5, 1.0]);
    assert_eq!(effect.passes[1].states.depth_range, [0.0, 0.5]);
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let quad = relieflab::assets::resolve_model(&effect.model).unwrap();
    let img = renderer
        .render_image(&effect, &material, &quad, &Scene::default(), &Values::new(), (16, 16))
        .unwrap();
    // Same geometry, less test: only the range lets the green pass through.
    assert_eq!(img.get_pixel(8, 8).0, [0, 255, 0, 255]);
}

/// The effect `name` of the generality fixture, its picture at 64², and its import.
fn generality(
    renderer: &mut relieflab::render::Renderer,
    name: &str,
) -> (relieflab::effect::Effect, image::RgbaImage) {
    let glsl = common::root().join("glsl");
    let arg = format!("{}:{name}", fixture("generality.rfx").display());
    let effect = relieflab::effect::catalog::find(&glsl, &arg).unwrap_or_else(|e| panic!("{name}: {e}"));
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let model = relieflab::assets::resolve_model(&effect.model).unwrap();
    let scene = Scene { camera: View::Oblique.framing(&model), ..Scene::default() };
    let img = renderer
        .render_image(&effect, &material, &model, &scene, &Values::new(), (64, 64))
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    (effect, img)
}

#[test]
fn es_shaders_without_a_version_and_es_syntax_in_a_desktop_effect_compile_as_glsl_es() {
    let ws = rfx::read(&fixture("generality.rfx")).unwrap();
    for name in ["ES Without Version", "ES Syntax In A GL Effect"] {
        let e = ws.effects.iter().find(|e| e.name == name).unwrap();
        for (file, bytes) in e.files.iter().filter(|(n, _)| n.ends_with(".vert") || n.ends_with(".frag")) {
            let text = String::from_utf8_lossy(bytes);
            assert!(text.starts_with("#version 100\n"), "{name}: {file}:\n{text}");
        }
    }
    let (_context, mut renderer) = common::renderer();
    // Stripes of the tint (0.2, 0.6, 1.0) and half of it, by fwidth (GL_OES_standard_derivatives).
    let (_, img) = generality(&mut renderer, "ES Without Version");
    let blue = img.pixels().filter(|p| p[2] > 100 && p[2] > p[0] + 40).count();
    let (_, spread) = relieflab::picture::luminance_stats(&img, 0, 64);
    assert!(blue > 1000 && spread > 10.0, "{blue} blue pixels, spread {spread}");
    // Desktop built-ins beside an ES precision statement: the normals as colours.
    let (_, img) = generality(&mut renderer, "ES Syntax In A GL Effect");
    let (_, spread) = relieflab::picture::luminance_stats(&img, 0, 64);
    assert!(spread > 10.0, "the teapot's normals show: spread {spread}");
}

#[test]
fn the_stream_map_a_pass_names_binds_its_attributes_by_usage() {
    let ws = rfx::read(&fixture("generality.rfx")).unwrap();
    let e = ws.effects.iter().find(|e| e.name == "Stream Maps").unwrap();
    let manifest = file(e, "technique.toml");
    for line in [
        "Vertex = \"position\"",
        "Normal = \"normal\"",
        "rm_MultiTexCoord0 = \"texcoord0\"",
        "Tan = \"tangent\"",
    ] {
        assert!(manifest.contains(line), "{line} missing from:\n{manifest}");
    }
    // The other map (which would bind Normal to the position) is not the pass's.
    assert!(!manifest.contains("Normal = \"position\""), "{manifest}");
    assert!(
        e.warnings.iter().any(|w| w.contains("`Second`") && w.contains("texture coordinates 1")),
        "{:?}",
        e.warnings
    );
    assert!(e.warnings.iter().all(|w| !w.contains("no stream")), "{:?}", e.warnings);
    let (_context, mut renderer) = common::renderer();
    let (_, img) = generality(&mut renderer, "Stream Maps");
    let (_, spread) = relieflab::picture::luminance_stats(&img, 0, 64);
    assert!(spread > 10.0, "the texture coordinates show: spread {spread}");
}

#[test]
fn uniform_arrays_sized_by_macros_are_filled_from_the_workspace() {
    let (_context, mut renderer) = common::renderer();
    let (effect, img) = generality(&mut renderer, "Arrays By Macro");
    let weights = effect.variables.iter().find(|v| v.name == "weights").unwrap();
    assert!(
        matches!(&weights.kind, relieflab::effect::VariableKind::Array { count: 4, values: Some(v), .. } if v.len() == 4),
        "{weights:?}"
    );
    let offsets = effect.variables.iter().find(|v| v.name == "offsets").unwrap();
    assert!(
        matches!(&offsets.kind, relieflab::effect::VariableKind::Array { count: 3, values: None, .. }),
        "{offsets:?}"
    );
    // Four bands at twice their weights: 0.2, 0.4, 0.6, 0.8.
    for (band, want) in [0.2f32, 0.4, 0.6, 0.8].iter().enumerate() {
        let got = img.get_pixel(band as u32 * 16 + 8, 32)[0] as f32 / 255.0;
        assert!((got - want).abs() < 0.02, "band {band}: {got}, want {want}");
    }
}

#[test]
fn a_pass_that_samples_its_own_target_sees_what_was_there_and_accumulates() {
    let (_context, mut renderer) = common::renderer();
    let (effect, img) = generality(&mut renderer, "Feedback");
    // One frame: the target started empty, the pass added (0.25, 0.125, 0.0625).
    let p = img.get_pixel(32, 32).0;
    assert!((p[0] as i32 - 64).abs() <= 2 && (p[1] as i32 - 32).abs() <= 2, "{p:?}");
    // Frames drawn with one prepared effect (as the window does) keep adding to it.
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let quad = relieflab::assets::resolve_model(&effect.model).unwrap();
    let prepared = renderer.prepare(&effect, &material, &quad, &Values::new()).unwrap();
    let scene = Scene::default();
    let mut reds = Vec::new();
    for _ in 0..3 {
        let frame = renderer.draw_float(&prepared, &scene, &Values::new(), (32, 32)).unwrap();
        reds.push(frame.data[(16 * 32 + 16) * 4]);
    }
    for (k, (got, want)) in reds.iter().zip([0.25f32, 0.5, 0.75]).enumerate() {
        assert!((got - want).abs() < 0.01, "frame {k}: red {got}, want {want} ({reds:?})");
    }
}

#[test]
fn passes_binding_one_sampler_name_to_different_textures_keep_their_own() {
    let ws = rfx::read(&fixture("generality.rfx")).unwrap();
    let e = ws.effects.iter().find(|e| e.name == "Per-Pass Textures").unwrap();
    let manifest = file(e, "technique.toml");
    assert!(manifest.matches("[passes.textures.Map]").count() == 2, "{manifest}");
    let (_context, mut renderer) = common::renderer();
    let (_, img) = generality(&mut renderer, "Per-Pass Textures");
    // The left half shows the checker file, the right the stand-in tinted blue.
    let blue = |x0: u32| {
        (0..32)
            .flat_map(|x| (0..64).map(move |y| (x0 + x, y)))
            .filter(|&(x, y)| {
                let p = img.get_pixel(x, y).0;
                p[2] as i32 > p[0] as i32 + 30
            })
            .count()
    };
    assert!(blue(0) < 50 && blue(32) > 500, "left {} right {} blue pixels", blue(0), blue(32));
}

#[test]
fn integer_and_boolean_vectors_are_fed_from_the_workspace() {
    let (_context, mut renderer) = common::renderer();
    let (effect, img) = generality(&mut renderer, "Integer Vectors");
    let counts = effect.variables.iter().find(|v| v.name == "counts").unwrap();
    assert!(format!("{counts:?}").contains("IVec3"), "{counts:?}");
    let p = img.get_pixel(32, 32).0;
    let want = [64, 128, 191, 255];
    assert!(p.iter().zip(want).all(|(a, b)| (*a as i32 - b).abs() <= 2), "{p:?}, want {want:?}");
}

#[test]
fn glsl_1_10_that_rendermonkeys_drivers_took_compiles() {
    let (_context, mut renderer) = common::renderer();
    let (effect, img) = generality(&mut renderer, "Lenient 1.10");
    let frag = &effect.passes[0].fragment.text;
    assert!(frag.starts_with("#version 120\n#extension GL_ARB_shader_texture_lod : enable\n"), "{frag}");
    // Half the checker plus (0, 0, 0.5): blue everywhere, the checker's pattern across.
    let (_, spread) = relieflab::picture::luminance_stats(&img, 0, 64);
    assert!(img.pixels().all(|p| p[2] >= 120) && spread > 5.0, "spread {spread}");
}
