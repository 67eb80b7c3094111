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
    // An attribute no stream feeds reads a constant; a sampler with no texture a stand-in.
    assert!(toml.contains("inQuality = \"constant\""), "{toml}");
    assert!(two.warnings.iter().any(|w| w.contains("`inQuality` has no stream")));
    assert!(toml.contains("[passes.textures.Lonely]\nfile = \"lonely.standin.png\""), "{toml}");
    assert!(toml.contains("model = \"teapot\""));
    assert!(two.files.iter().any(|(n, _)| n == "checker.png"));
    assert!(two.warnings.iter().any(|w| w.contains("Missing.tga") && w.contains("stand-in")));
    // Shaders: one file per shader, the import named, #version kept first.
    let vert = file(two, "two_passes.background.vert");
    assert!(vert.starts_with("#version 110\n// Imported by relieflab from features.rfx"), "{vert}");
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
    let effect = relieflab::effect::manifest::find(&glsl, &arg).unwrap();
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
    let es = relieflab::effect::manifest::find(&glsl, &arg).unwrap();
    let quad = relieflab::assets::resolve_model(&es.model).unwrap();
    let img = renderer.render_image(&es, &material, &quad, &scene, &Values::new(), (32, 32)).unwrap();
    let (_, spread) = relieflab::golden::luminance_stats(&img, 0, 32);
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
    let e = relieflab::effect::manifest::find(&glsl, &fixture("directx_only.rfx").display().to_string())
        .unwrap_err()
        .to_string();
    assert!(e.contains("no OpenGL effect") && e.contains("Bumpy HLSL: a DirectX"), "{e}");
    let arg = format!("{}:Nope", fixture("features.rfx").display());
    let e = relieflab::effect::manifest::find(&glsl, &arg).unwrap_err().to_string();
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
    let catalog = relieflab::effect::manifest::catalog(&glsl).unwrap();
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
        let back = relieflab::effect::manifest::find(&glsl, out.to_str().unwrap()).unwrap();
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
        relieflab::effect::manifest::find(&glsl, fixture("render_target.rfx").to_str().unwrap()).unwrap();
    assert_eq!(effect.targets.len(), 1);
    assert_eq!((effect.targets[0].width, effect.targets[0].height), (64, 64));
    assert_eq!(effect.targets[0].clear_color, [0.0, 0.0, 1.0, 1.0], "CLEAR_COLOR_VALUE 255 = 0x0000FF");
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
