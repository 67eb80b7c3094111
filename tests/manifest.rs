//! `technique.toml` validation: every mistake is an error naming the manifest and the key.

mod common;

use std::path::{Path, PathBuf};

use relieflab::effect::{catalog, manifest, AssignmentError, EffectError, Value, ValueError, VariableKind};
use relieflab::render::{RenderError, Values};

const VERT: &str = "#version 110\nattribute vec4 rm_Vertex;\nuniform mat4 world_view_projection;\nvoid main()\n{\n    gl_Position = world_view_projection * rm_Vertex;\n}\n";
const FRAG: &str = "#version 110\nuniform vec4 tint;\nvoid main()\n{\n    gl_FragColor = tint;\n}\n";
const GOOD: &str = r#"
name = "Fixture"
section = "1"
paper = "none"
summary = "a fixture"

[variables.world_view_projection]
semantic = "WorldViewProjection"

[variables.tint]
type = "color"
default = [1.0, 0.5, 0.25]
"#;

/// Writes a technique folder `id` with the given manifest and shaders.
fn technique(test: &str, toml: &str, vert: &str, frag: &str) -> PathBuf {
    let dir = common::scratch(test).join("fixture");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("technique.toml"), toml).unwrap();
    std::fs::write(dir.join("fixture.vert"), vert).unwrap();
    std::fs::write(dir.join("fixture.frag"), frag).unwrap();
    dir
}

fn load_error(test: &str, toml: &str) -> String {
    let dir = technique(test, toml, VERT, FRAG);
    match manifest::load(&dir) {
        Ok(_) => panic!("{test}: manifest loaded"),
        Err(e) => {
            let text = e.to_string();
            assert!(text.contains(&dir.join("technique.toml").display().to_string()), "no file in: {text}");
            text
        }
    }
}

/// Loads the folder and prepares it on the plane (compiling the shaders).
fn prepare(dir: &Path) -> Result<(), RenderError> {
    let effect = manifest::load(dir)?;
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    renderer.prepare(&effect, &material, &mesh, &Values::new()).map(|_| ())
}

#[test]
fn a_good_manifest_loads_with_its_defaults() {
    let dir = technique("good", GOOD, VERT, FRAG);
    let effect = manifest::load(&dir).unwrap();
    assert_eq!(effect.id, "fixture");
    let tint = effect.variable("tint").unwrap();
    match &tint.kind {
        // A colour given as RGB gets alpha 1.
        VariableKind::Editable(e) => {
            assert_eq!(e.default, Value::Vector(vec![1.0, 0.5, 0.25, 1.0]))
        }
        other => panic!("{other:?}"),
    }
    prepare(&dir).unwrap();
}

#[test]
fn unknown_key() {
    let text = load_error("unknown-top", &format!("{GOOD}\ncolour = 3\n"));
    assert!(text.contains("unknown field `colour`"), "{text}");
    let text = load_error(
        "unknown-var",
        &GOOD.replace(
            "semantic = \"WorldViewProjection\"",
            "semantic = \"WorldViewProjection\"\nslider = true",
        ),
    );
    assert!(text.contains("variables.world_view_projection") && text.contains("slider"), "{text}");
}

#[test]
fn wrong_types() {
    let text = load_error("wrong-default", &GOOD.replace("default = [1.0, 0.5, 0.25]", "default = \"red\""));
    assert!(
        text.contains("variables.tint: default: expected an array of numbers")
            || text.contains("variables.tint: default: expected a color"),
        "{text}"
    );
    let text = load_error("wrong-type", &GOOD.replace("type = \"color\"", "type = \"colour\""));
    assert!(text.contains("variables.tint: unknown type `colour`"), "{text}");
    let text = load_error("wrong-len", &GOOD.replace("type = \"color\"", "type = \"vec2\""));
    assert!(text.contains("variables.tint: default: a vec2 takes 2 components, found 3"), "{text}");
    let text = load_error("wrong-semantic", &GOOD.replace("WorldViewProjection\"", "ModelViewProjection\""));
    assert!(text.contains("unknown semantic `ModelViewProjection`"), "{text}");
}

#[test]
fn default_outside_its_range() {
    let toml = format!("{GOOD}\n[variables.steps]\ntype = \"int\"\ndefault = 40\nmin = 1\nmax = 32\n");
    let text = load_error("range", &toml);
    assert!(text.contains("variables.steps: default: 40 is above the maximum 32"), "{text}");
    let toml = format!("{GOOD}\n[variables.steps]\ntype = \"float\"\ndefault = 1.0\nmin = 2.0\nmax = 1.0\n");
    let text = load_error("min-max", &toml);
    assert!(text.contains("variables.steps: min 2 is above max 1"), "{text}");
}

#[test]
fn textures_need_a_known_map() {
    // A map that is neither a material's nor a baker's: refused when the effect is
    // prepared (and so by `relieflab list`), naming the manifest and the bakers.
    let frag = "#version 110\nuniform vec4 tint;\nuniform sampler2D color_map;\nvoid main()\n{\n    gl_FragColor = tint * texture2D(color_map, vec2(0.5));\n}\n";
    let toml = format!("{GOOD}\n[textures.color_map]\nmap = \"albedo\"\n");
    let dir = technique("map", &toml, VERT, frag);
    let text = prepare(&dir).unwrap_err().to_string();
    assert!(
        text.contains("technique.toml") && text.contains("unknown map `albedo`") && text.contains("normal"),
        "{text}"
    );
    // A parameter the baker does not have, or out of its range.
    let toml = format!("{GOOD}\n[textures.color_map]\nmap = \"normal\"\nsharpness = 2\n");
    let text = prepare(&technique("baker-param", &toml, VERT, frag)).unwrap_err().to_string();
    assert!(text.contains("map = \"normal\": baker `normal` has no parameter `sharpness`"), "{text}");
    let toml = format!("{GOOD}\n[textures.color_map]\nmap = \"normal\"\ndepth_scale = 50\n");
    let text = prepare(&technique("baker-range", &toml, VERT, frag)).unwrap_err().to_string();
    assert!(text.contains("depth_scale must be in [0, 10], got 50"), "{text}");
    // Parameters belong to baked maps only.
    let toml = format!("{GOOD}\n[textures.color_map]\nmap = \"color\"\ndepth_scale = 0.1\n");
    let text = load_error("color-param", &toml);
    assert!(text.contains("textures.color_map: unknown key `depth_scale`"), "{text}");
    let toml = format!("{GOOD}\n[textures.normal_map]\nmap = \"normal\"\ndepth_scale = \"nope\"\n");
    let text = load_error("bake-param", &toml);
    assert!(text.contains("depth_scale = \"nope\" names no float variable"), "{text}");
}

#[test]
fn a_uniform_no_variable_feeds() {
    let frag = "#version 110\nuniform vec4 tint;\nuniform float mystery;\nvoid main()\n{\n    gl_FragColor = tint * mystery;\n}\n";
    let dir = technique("unfed", GOOD, VERT, frag);
    let text = prepare(&dir).unwrap_err().to_string();
    assert!(text.contains("technique.toml") && text.contains("uniform `mystery`"), "{text}");
    assert!(text.contains("[variables.mystery]"), "{text}");
}

#[test]
fn a_uniform_of_the_wrong_type() {
    let frag = "#version 110\nuniform vec3 tint;\nvoid main()\n{\n    gl_FragColor = vec4(tint, 1.0);\n}\n";
    let toml = GOOD
        .replace("type = \"color\"", "type = \"float\"")
        .replace("default = [1.0, 0.5, 0.25]", "default = 1.0");
    let dir = technique("mistyped", &toml, VERT, frag);
    let text = prepare(&dir).unwrap_err().to_string();
    assert!(
        text.contains(
            "variables.tint: the manifest says float, but fixture.vert / fixture.frag declares it as vec3"
        ),
        "{text}"
    );
}

#[test]
fn a_sampler_without_a_texture() {
    let frag = "#version 110\nuniform vec4 tint;\nuniform sampler2D color_map;\nvoid main()\n{\n    gl_FragColor = tint * texture2D(color_map, vec2(0.5));\n}\n";
    let dir = technique("sampler", GOOD, VERT, frag);
    let text = prepare(&dir).unwrap_err().to_string();
    assert!(text.contains("sampler uniform `color_map`") && text.contains("[textures.color_map]"), "{text}");
}

#[test]
fn an_attribute_no_mesh_provides() {
    let vert = "#version 110\nattribute vec4 rm_Vertex;\nattribute vec4 rm_Color;\nuniform mat4 world_view_projection;\nvarying vec4 c;\nvoid main()\n{\n    c = rm_Color;\n    gl_Position = world_view_projection * rm_Vertex;\n}\n";
    let frag = "#version 110\nuniform vec4 tint;\nvarying vec4 c;\nvoid main()\n{\n    gl_FragColor = tint * c;\n}\n";
    let dir = technique("attribute", GOOD, vert, frag);
    let text = prepare(&dir).unwrap_err().to_string();
    assert!(text.contains("attribute `rm_Color`") && text.contains("rm_Tangent"), "{text}");
}

#[test]
fn a_missing_shader_file() {
    let dir = technique("missing", &format!("fragment = \"elsewhere.frag\"\n{GOOD}"), VERT, FRAG);
    let text = manifest::load(&dir).unwrap_err().to_string();
    assert!(text.contains("fragment = \"elsewhere.frag\": cannot read"), "{text}");
}

#[test]
fn set_checks_names_types_and_ranges() {
    let bump = common::technique("bump");
    assert_eq!(bump.parse_assignment("shininess=64").unwrap().1, Value::Float(64.0));
    let e = bump.parse_assignment("shine=3").unwrap_err();
    assert!(
        matches!(&e, AssignmentError::NoVariable { name, known, .. } if name == "shine" && known.contains("shininess")),
        "{e}"
    );
    let e = bump.parse_assignment("shininess=1000").unwrap_err();
    assert!(matches!(&e, AssignmentError::Value { error: ValueError::AboveMaximum { .. }, .. }), "{e}");
    let e = bump.parse_assignment("ambient=0.1,0.2").unwrap_err();
    assert!(matches!(&e, AssignmentError::Value { error: ValueError::ColorComponents(2), .. }), "{e}");
    assert!(matches!(catalog::find(&common::root().join("glsl"), "nope"), Err(EffectError::Unknown { .. })));
}

#[test]
fn a_shader_with_other_attribute_names_renders_through_streams() {
    // tests/fixtures/foreign: `aPos` and `aTexCoords` mapped by [streams], the depth map
    // (map = "depth", 1 - h) shown as grey on the plane seen from the front.
    let dir = common::root().join("tests/fixtures/foreign");
    let effect = manifest::load(&dir).unwrap();
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("testpattern").unwrap();
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    let scene = relieflab::render::Scene::default();
    let img = renderer.render_image(&effect, &material, &mesh, &scene, &Values::new(), (65, 65)).unwrap();
    // The middle of the picture is the middle of the tile, u = v = 0.5: its grey is
    // 1 - h of one of the texels around it.
    let h = &material.height;
    let (cx, cy) = (h.width / 2, h.height / 2);
    let near: Vec<u8> = [(cx - 1, cy - 1), (cx, cy - 1), (cx - 1, cy), (cx, cy)]
        .iter()
        .map(|&(x, y)| ((1.0 - h.data[(y * h.width + x) as usize]) * 255.0).round() as u8)
        .collect();
    let got = img.get_pixel(32, 32)[0];
    let (lo, hi) = (*near.iter().min().unwrap(), *near.iter().max().unwrap());
    assert!(got as i32 + 1 >= lo as i32 && got as i32 <= hi as i32 + 1, "grey {got}, depth texels {near:?}");
    let (_, spread) = relieflab::picture::luminance_stats(&img, 0, 65);
    assert!(spread > 10.0, "the depth map of the test pattern is not flat");

    // Without the stream map the same shaders are refused, naming the attribute and the fix.
    let text = std::fs::read_to_string(dir.join("technique.toml")).unwrap();
    let unmapped = text.split("\n[streams]").next().unwrap().to_owned();
    let copy = technique(
        "foreign-unmapped",
        &unmapped,
        &std::fs::read_to_string(dir.join("foreign.vert")).unwrap(),
        &std::fs::read_to_string(dir.join("foreign.frag")).unwrap(),
    );
    let e = prepare(&copy).unwrap_err().to_string();
    assert!(e.contains("attribute `aPos`") && e.contains("[streams]"), "{e}");
    // And a stream map naming no stream is a manifest error.
    let bad = technique("foreign-bad", &format!("{unmapped}\n[streams]\naPos = \"colour\"\n"), VERT, FRAG);
    let e = manifest::load(&bad).unwrap_err().to_string();
    assert!(e.contains("streams.aPos: unknown stream `colour`") && e.contains("texcoord0"), "{e}");
}

#[test]
fn subdivide_and_a_model_for_a_baker_are_checked() {
    let e = load_error("subdivide-var", &format!("subdivide = \"tint\"\n{GOOD}"));
    assert!(e.contains("subdivide = \"tint\" names no int variable"), "{e}");
    let e = load_error("subdivide-count", &format!("subdivide = 0\n{GOOD}"));
    assert!(e.contains("subdivide: expected a count from 1 to 512"), "{e}");
    let e =
        load_error("model-on-color", &format!("{GOOD}\n[textures.t]\nmap = \"color\"\nmodel = \"teapot\"\n"));
    assert!(e.contains("`model` belongs to maps baked from a model"), "{e}");
    // A height-map baker given a model: the manifest loads, preparing it names the mistake.
    let dir = technique(
        "model-on-cone",
        &format!("{GOOD}\n[textures.t]\nmap = \"cone\"\nmodel = \"teapot\"\n"),
        VERT,
        FRAG,
    );
    let e = prepare(&dir).unwrap_err().to_string();
    assert!(e.contains("map = \"cone\" bakes the material's height map; it takes no model"), "{e}");
    // A subdivided model: 2 triangles cut 8 times are 128 (the prepare succeeds and draws).
    let toml = format!("subdivide = 8\n{GOOD}");
    let dir = technique("subdivided", &toml, VERT, FRAG);
    prepare(&dir).unwrap();
    let plane = relieflab::assets::resolve_model("plane").unwrap();
    assert_eq!(plane.subdivided(8).triangle_count(), plane.triangle_count() * 64);
}

#[test]
fn uniform_arrays_are_set_from_their_values_or_left_to_the_shader() {
    // `colours[2]` picks the element the shader reads; `weights` keeps its initialiser.
    let frag = "#version 120\nuniform vec4 colours[3];\nuniform float weights[2] = float[2](0.25, 0.75);\nvoid main()\n{\n    gl_FragColor = vec4(colours[2].rgb * weights[1], 1.0);\n}\n";
    let toml = format!(
        "{}\n[variables.colours]\ntype = \"vec4\"\ncount = 3\ndefault = [1, 0, 0, 1, 0, 1, 0, 1, 0.0, 0.0, 1.0, 1.0]\n\n[variables.weights]\ntype = \"float\"\ncount = 2\n",
        GOOD.replace("[variables.tint]\ntype = \"color\"\ndefault = [1.0, 0.5, 0.25]\n", "")
    );
    let dir = technique("arrays", &toml, VERT, frag);
    let effect = manifest::load(&dir).unwrap();
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    let scene = relieflab::render::Scene::default();
    let img = renderer.render_image(&effect, &material, &mesh, &scene, &Values::new(), (16, 16)).unwrap();
    let p = img.get_pixel(8, 8);
    // Element 2 is blue; the initialiser's 0.75 scales it: 191.
    assert!(p[0] < 2 && p[1] < 2 && (p[2] as i32 - 191).abs() <= 1, "{p:?}");

    let wrong = toml.replace("1.0, 1.0]", "1.0]");
    let e = load_error("arrays-short", &wrong);
    assert!(e.contains("11 numbers for an array of 3 vec4 (that is 12 numbers)"), "{e}");
    let e =
        load_error("arrays-semantic", &format!("{GOOD}\n[variables.w]\nsemantic = \"Time0_X\"\ncount = 2\n"));
    assert!(e.contains("takes no default, min, max or count"), "{e}");
    // A scalar variable for an array uniform is named as the mismatch it is.
    let scalar = toml.replace(
        "type = \"vec4\"\ncount = 3\ndefault = [1, 0, 0, 1, 0, 1, 0, 1, 0.0, 0.0, 1.0, 1.0]",
        "type = \"vec4\"\ndefault = [1, 0, 0, 1]",
    );
    let e = prepare(&technique("arrays-scalar", &scalar, VERT, frag)).unwrap_err().to_string();
    assert!(e.contains("colours"), "{e}");
}

#[test]
fn a_variable_no_shader_declares_is_a_warning_that_names_the_nearest_uniform() {
    let glsl = common::root().join("glsl");
    let catalog = relieflab::effect::catalog::catalog(&glsl).unwrap();
    for e in &catalog.effects {
        assert!(e.warnings.is_empty(), "{}: {:?}", e.id, e.warnings);
    }
    let dir = common::scratch("manifest-unused");
    let tech = dir.join("bump");
    std::fs::create_dir_all(&tech).unwrap();
    for f in ["bump.vert", "bump.frag", "technique.toml"] {
        std::fs::copy(glsl.join("bump").join(f), tech.join(f)).unwrap();
    }
    let toml = std::fs::read_to_string(tech.join("technique.toml")).unwrap();
    std::fs::write(
        tech.join("technique.toml"),
        format!("{toml}\n[variables.shinyness]\ntype = \"float\"\ndefault = 1.0\n"),
    )
    .unwrap();
    let e = relieflab::effect::manifest::load(&tech).unwrap();
    assert!(
        e.warnings
            .iter()
            .any(|w| w.contains("variables.shinyness") && w.contains("did you mean `shininess`")),
        "{:?}",
        e.warnings
    );
    // A mistyped technique name suggests the one meant.
    let err = relieflab::effect::catalog::find(&glsl, "bmup").unwrap_err().to_string();
    assert!(err.contains("did you mean `bump`"), "{err}");
}

#[test]
fn the_browser_bounds_are_read_and_checked() {
    let toml = format!("{GOOD}\n[check]\nweb_flip = [0.05, 0.3]\nweb_reason = \"another rasteriser\"\n");
    let dir = technique("web-flip", &toml, VERT, FRAG);
    let effect = manifest::load(&dir).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(effect.check.web_flip, [0.05, 0.3]);
    assert_eq!(effect.check.web_reason, "another rasteriser");
    let plain = manifest::load(&technique("web-flip-default", GOOD, VERT, FRAG)).unwrap();
    assert_eq!(plain.check.web_flip, relieflab::effect::WEB_FLIP);
    let text = load_error("web-flip-range", &format!("{GOOD}\n[check]\nweb_flip = [0.05, 1.5]\n"));
    assert!(text.contains("web_flip = [0.05, 1.5]: FLIP bounds are from 0 to 1"), "{text}");
}
