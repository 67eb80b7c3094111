//! Relational checks of the renderer: they hold on any driver, not just the one that drew
//! the golden images.

mod common;

use glam::Vec3;
use relieflab::effect::Value;
use relieflab::picture::luminance_stats;
use relieflab::render::{Scene, Values, View};

#[test]
fn rendering_twice_gives_identical_pixels() {
    let scene = Scene { camera: View::Oblique.camera(), ..Scene::default() };
    let shot = |renderer: &mut relieflab::render::Renderer| {
        common::render(renderer, "bump", "fieldstone", "sphere", scene, &Values::new(), 128)
    };
    let (_context, mut renderer) = common::renderer();
    let (a, b) = (shot(&mut renderer), shot(&mut renderer));
    assert!(a.as_raw() == b.as_raw(), "two renders of the same frame differ");
    // And a fresh context agrees with the first.
    let (_second_context, mut second) = common::renderer();
    assert!(a.as_raw() == shot(&mut second).as_raw(), "a second context renders differently");
}

#[test]
fn bump_shading_follows_the_light() {
    // A light far to the left brightens the left half of the bricks, and vice versa.
    let (_context, mut renderer) = common::renderer();
    let shot = |renderer: &mut _, x: f32| {
        let scene = Scene { light: Vec3::new(x, 0.0, 1.0), camera: View::Front.camera(), ..Scene::default() };
        common::render(renderer, "bump", "bricks", "plane", scene, &Values::new(), 128)
    };
    let left = shot(&mut renderer, -2.0);
    let right = shot(&mut renderer, 2.0);
    let (l_left, _) = luminance_stats(&left, 0, 64);
    let (l_right, _) = luminance_stats(&left, 64, 128);
    assert!(l_left > l_right + 5.0, "light on the left: left half {l_left} vs right {l_right}");
    let (r_left, _) = luminance_stats(&right, 0, 64);
    let (r_right, _) = luminance_stats(&right, 64, 128);
    assert!(r_right > r_left + 5.0, "light on the right: left half {r_left} vs right {r_right}");
    let differing = left.pixels().zip(right.pixels()).filter(|(a, b)| a != b).count();
    assert!(differing > 128 * 128 / 2, "only {differing} pixels changed with the light");
}

#[test]
fn bump_with_only_white_ambient_light_equals_texture_mapping() {
    // I = k_a·i_a with i_a = 1 and no direct light leaves the texel colour: eq. 4.2.1.5
    // reduces to plain texture mapping (§2), pixel for pixel.
    let (_context, mut renderer) = common::renderer();
    let scene = Scene { camera: View::Oblique.camera(), ..Scene::default() };
    let mut values = Values::new();
    values.insert("ambient".into(), Value::Vector(vec![1.0, 1.0, 1.0, 1.0]));
    values.insert("diffuse".into(), Value::Vector(vec![0.0, 0.0, 0.0, 1.0]));
    values.insert("specular".into(), Value::Vector(vec![0.0, 0.0, 0.0, 1.0]));
    let bump = common::render(&mut renderer, "bump", "tiles", "sphere", scene, &values, 128);
    let texture = common::render(&mut renderer, "texture", "tiles", "sphere", scene, &Values::new(), 128);
    let worst = bump
        .pixels()
        .zip(texture.pixels())
        .map(|(a, b)| (0..3).map(|c| (a[c] as i32 - b[c] as i32).abs()).max().unwrap())
        .max()
        .unwrap();
    assert!(worst <= 1, "bump with ambient only differs from texture by up to {worst}/255");
}

#[test]
fn flat_relief_lights_like_a_flat_plane() {
    // depth_scale = 0 bakes the normal (0, 0, 1) everywhere (eq. 4.1.1 of a flat field).
    // Front view, light straight behind the eye at distance d: at the centre texel
    // L = V = N, so I = k_a·i_a + k_d·i_d + k_s·i_s, with the texel colour as k_a = k_d.
    let (_context, mut renderer) = common::renderer();
    let camera = View::Front.camera();
    let scene = Scene { camera, light: camera.eye(), ..Scene::default() };
    let mut values = Values::new();
    values.insert("depth_scale".into(), Value::Float(0.0));
    values.insert("ambient".into(), Value::Vector(vec![0.1, 0.1, 0.1, 1.0]));
    values.insert("diffuse".into(), Value::Vector(vec![0.5, 0.5, 0.5, 1.0]));
    values.insert("specular".into(), Value::Vector(vec![0.25, 0.25, 0.25, 1.0]));
    let bump = common::render(&mut renderer, "bump", "testpattern", "plane", scene, &values, 129);
    let texture =
        common::render(&mut renderer, "texture", "testpattern", "plane", scene, &Values::new(), 129);
    let (b, t) = (bump.get_pixel(64, 64), texture.get_pixel(64, 64));
    for c in 0..3 {
        let expect = (0.1 + 0.5) * t[c] as f32 + 0.25 * 255.0;
        assert!((b[c] as f32 - expect.min(255.0)).abs() <= 2.0, "channel {c}: {} vs expected {expect}", b[c]);
    }
}

#[test]
fn a_float_target_holds_the_same_picture_as_an_rgba8_one() {
    use relieflab::gl::{ColorFormat, Framebuffer};
    let (context, mut renderer) = common::renderer();
    let effect = common::technique("texture");
    let material = relieflab::assets::Material::resolve("testpattern").unwrap();
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    let scene = Scene { camera: View::Oblique.camera(), ..Scene::default() };
    let prepared = renderer.prepare(&effect, &material, &mesh, &Values::new()).unwrap();
    let float = Framebuffer::new(&context.gl, 64, 48, ColorFormat::Rgba32F).unwrap();
    float.bind();
    renderer.draw(&prepared, &scene, &Values::new(), 64, 48).unwrap();
    let floats = float.read_rgba32f();
    assert_eq!(floats.len(), 64 * 48 * 4);
    let reference =
        renderer.render_image(&effect, &material, &mesh, &scene, &Values::new(), (64, 48)).unwrap();
    let worst = floats
        .iter()
        .zip(reference.as_raw())
        .map(|(f, b)| (f * 255.0 - *b as f32).abs())
        .fold(0.0f32, f32::max);
    assert!(worst <= 1.0, "float target differs from RGBA8 by {worst}/255");
    // Both read back top row first: the top-left texel is the clear colour, unquantised.
    assert!(floats[..4].iter().zip(&[0.10f32, 0.10, 0.12, 1.0]).all(|(a, b)| (a - b).abs() < 1e-6));
}

#[test]
fn a_bump_mapped_hemisphere_is_lit_on_the_side_facing_the_light() {
    // The test pattern's upper-left hemisphere sits at uv (1/8, 7/8), i.e. at (−0.75, 0.75)
    // on the 2×2 plane. Its slopes facing +x must be brighter when the light is at +x, and
    // those facing +y when it is at +y: this pins the signs of the baker (eq. 4.1.1), of
    // the tangent frame (eq. 4.3.1) and of the shader's unpacking (eq. 4.1.2) at once.
    let (_context, mut renderer) = common::renderer();
    let size = 256;
    let camera = View::Front.camera();
    let to_pixel = |p: Vec3| {
        let clip = camera.projection(1.0) * camera.view() * p.extend(1.0);
        let ndc = clip.truncate() / clip.w;
        (((ndc.x + 1.0) / 2.0 * size as f32) as u32, ((1.0 - ndc.y) / 2.0 * size as f32) as u32)
    };
    let centre = Vec3::new(-0.75, 0.75, 0.0);
    let offset = 0.09; // half the hemisphere's radius (3/32 of the tile = 0.1875 on the plane)
    let lum = |img: &image::RgbaImage, p: Vec3| {
        let (x, y) = to_pixel(p);
        let px = img.get_pixel(x, y);
        0.2126 * px[0] as f32 + 0.7152 * px[1] as f32 + 0.0722 * px[2] as f32
    };
    let mut values = Values::new();
    values.insert("specular".into(), Value::Vector(vec![0.0, 0.0, 0.0, 1.0]));
    for (light, toward) in [(Vec3::new(3.0, 0.75, 0.6), Vec3::X), (Vec3::new(-0.75, 3.0, 0.6), Vec3::Y)] {
        let scene = Scene { camera, light, ..Scene::default() };
        let img = common::render(&mut renderer, "bump", "testpattern", "plane", scene, &values, size);
        let lit = lum(&img, centre + toward * offset);
        let dark = lum(&img, centre - toward * offset);
        assert!(lit > dark + 20.0, "light toward {toward}: lit side {lit}, far side {dark}");
    }
}

#[test]
fn a_changed_bake_parameter_rebakes_on_refresh_and_nothing_else_is_uploaded() {
    // The normal map is baked with `depth_scale`; a prepared effect whose variable changes
    // must get the map baked with the new value, as a fresh prepare would.
    let (context, mut renderer) = common::renderer();
    let effect = common::technique("relief");
    let material = relieflab::assets::Material::resolve("bricks").unwrap();
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    let scene = Scene { camera: View::Oblique.camera(), ..Scene::default() };
    let deep: Values = [effect.parse_assignment("depth_scale=0.15").unwrap()].into_iter().collect();
    let draw = |renderer: &mut relieflab::render::Renderer, prepared: &relieflab::render::Prepared| {
        let target =
            relieflab::gl::Framebuffer::new(&context.gl, 96, 96, relieflab::gl::ColorFormat::Rgba8).unwrap();
        target.bind();
        renderer.draw(prepared, &scene, &deep, 96, 96).unwrap();
        target.read_rgba8()
    };
    let mut prepared = renderer.prepare(&effect, &material, &mesh, &Values::new()).unwrap();
    let stale = draw(&mut renderer, &prepared);
    assert_eq!(renderer.refresh(&mut prepared, &material, &deep).unwrap(), 1, "the normal map only");
    let refreshed = draw(&mut renderer, &prepared);
    let fresh = renderer.prepare(&effect, &material, &mesh, &deep).unwrap();
    let expected = draw(&mut renderer, &fresh);
    assert_eq!(refreshed, expected, "refresh gives what a fresh prepare gives");
    assert_ne!(stale, expected, "the stale normal map shades differently");
    // Unchanged values replace nothing.
    assert_eq!(renderer.refresh(&mut prepared, &material, &deep).unwrap(), 0);
}

#[test]
fn the_texture_cache_is_bounded() {
    let (_context, mut renderer) = common::renderer();
    let effect = common::technique("bump");
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    let mut prepared = renderer.prepare(&effect, &material, &mesh, &Values::new()).unwrap();
    // A slider dragged through 80 depths: 80 bakes, but the cache keeps at most its bound.
    for k in 0..80 {
        let values: Values =
            [effect.parse_assignment(&format!("depth_scale={}", 0.01 + k as f32 * 0.001)).unwrap()]
                .into_iter()
                .collect();
        renderer.refresh(&mut prepared, &material, &values).unwrap();
        assert!(renderer.cached_textures() <= relieflab::render::TEXTURE_CACHE);
    }
    assert_eq!(renderer.cached_textures(), relieflab::render::TEXTURE_CACHE);
}

#[test]
fn a_live_effect_keeps_the_last_good_program_through_a_broken_save_and_takes_the_fixed_one() {
    // The viewer's hot reload, offscreen: a copy of `bump` whose fragment shader is broken,
    // then fixed to paint everything red.
    let (context, mut renderer) = common::renderer();
    let dir = common::scratch("live").join("bump");
    std::fs::create_dir_all(&dir).unwrap();
    for f in ["technique.toml", "bump.vert", "bump.frag"] {
        std::fs::copy(common::root().join("glsl/bump").join(f), dir.join(f)).unwrap();
    }
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    let scene = Scene { camera: View::Front.camera(), ..Scene::default() };
    let values: Values = [("shininess".to_owned(), Value::Float(64.0))].into_iter().collect();
    let mut live =
        relieflab::render::live::LiveEffect::open(&mut renderer, &dir, &material, &mesh, &values).unwrap();
    let draw = |renderer: &mut relieflab::render::Renderer, live: &relieflab::render::live::LiveEffect| {
        let target =
            relieflab::gl::Framebuffer::new(&context.gl, 64, 64, relieflab::gl::ColorFormat::Rgba8).unwrap();
        target.bind();
        renderer.draw(&live.prepared, &scene, &values, 64, 64).unwrap();
        target.read_rgba8()
    };
    // notify reports a save from its own thread: wait for it (at most 10 s).
    let wait = |renderer: &mut relieflab::render::Renderer,
                live: &mut relieflab::render::live::LiveEffect| {
        let start = std::time::Instant::now();
        loop {
            if let Some(result) = live.poll(renderer, &material, &mesh, &values) {
                return result;
            }
            assert!(start.elapsed().as_secs() < 10, "no change reported 10 s after a save");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
    };
    assert!(live.watch_error().is_none(), "notify watches the files: {:?}", live.watch_error());
    let good = draw(&mut renderer, &live);
    assert!(live.poll(&mut renderer, &material, &mesh, &values).is_none(), "nothing changed yet");
    // A save of the same text (a touch) is an event but not a change: nothing is rebuilt.
    std::fs::write(dir.join("bump.vert"), std::fs::read(dir.join("bump.vert")).unwrap()).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(200));
    assert!(live.poll(&mut renderer, &material, &mesh, &values).is_none(), "same text, no reload");
    // A broken save: the error names the file, the stage and the line; the old program draws.
    let frag = dir.join("bump.frag");
    let text = std::fs::read_to_string(&frag).unwrap();
    let broken = text.replacen("void main()", "void main()\n{ this is not glsl; }\nvoid unused()", 1);
    std::fs::write(&frag, &broken).unwrap();
    let err = wait(&mut renderer, &mut live).unwrap_err();
    let line = broken.lines().position(|l| l.contains("this is not glsl")).unwrap() + 1;
    assert!(err.contains(&format!("bump.frag:{line}: fragment shader")), "line {line}: {err}");
    assert!(live.error.is_some());
    assert_eq!(draw(&mut renderer, &live), good, "the last good program keeps drawing");
    assert!(live.poll(&mut renderer, &material, &mesh, &values).is_none(), "not retried until the next save");
    // Fixed: everything red; the new program is used and the error clears.
    let red = text.replace("gl_FragColor = vec4(", "gl_FragColor = vec4(1.0, 0.0, 0.0, 1.0) + 0.0 * vec4(");
    assert_ne!(red, text, "the shader writes gl_FragColor = vec4(...)");
    // Saved as editors often do: a new file renamed over the old one.
    std::fs::write(dir.join("bump.frag.tmp"), &red).unwrap();
    std::fs::rename(dir.join("bump.frag.tmp"), &frag).unwrap();
    wait(&mut renderer, &mut live).unwrap();
    assert!(live.error.is_none());
    let now = draw(&mut renderer, &live);
    assert!(now.chunks(4).filter(|p| p[0] == 255 && p[1] == 0 && p[2] == 0).count() > 64 * 64 / 2);
    // The panel's values survive a reload when the manifest still has them, and not otherwise.
    let kept = relieflab::render::live::LiveEffect::keep_values(live.effect(), &values);
    assert_eq!(kept.get("shininess"), Some(&Value::Float(64.0)));
    let wrong: Values = [("shininess".to_owned(), Value::Bool(true)), ("gone".to_owned(), Value::Float(1.0))]
        .into_iter()
        .collect();
    assert!(relieflab::render::live::LiveEffect::keep_values(live.effect(), &wrong).is_empty());
}

#[test]
fn a_material_changed_on_disk_is_uploaded_again_and_an_unchanged_one_is_not() {
    // The texture cache keys on the material's texels: loading a folder again after its
    // color.png changed gives another revision, and the renderer uploads the new texels.
    let (_context, mut renderer) = common::renderer();
    let dir = common::scratch("material-change").join("m");
    std::fs::create_dir_all(&dir).unwrap();
    for f in ["color.png", "height.png"] {
        std::fs::copy(common::root().join("media/materials/tiles").join(f), dir.join(f)).unwrap();
    }
    let effect = common::technique("texture");
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    let scene = Scene { camera: View::Front.camera(), ..Scene::default() };
    let render = |renderer: &mut relieflab::render::Renderer, m: &relieflab::assets::Material| {
        renderer.render_image(&effect, m, &mesh, &scene, &Values::new(), (48, 48)).unwrap()
    };
    let before = relieflab::assets::Material::load(&dir).unwrap();
    let first = render(&mut renderer, &before);
    let cached = renderer.cached_textures();
    let again = relieflab::assets::Material::load(&dir).unwrap();
    assert_eq!(again.revision, before.revision, "same files, same revision");
    assert_eq!(render(&mut renderer, &again), first);
    assert_eq!(renderer.cached_textures(), cached, "nothing uploaded for unchanged files");
    // Paint the colour map pure red, as an artist saving over it would.
    let (w, h) = before.color.dimensions();
    image::RgbaImage::from_pixel(w, h, image::Rgba([255, 0, 0, 255])).save(dir.join("color.png")).unwrap();
    let after = relieflab::assets::Material::load(&dir).unwrap();
    assert_ne!(after.revision, before.revision);
    let red = render(&mut renderer, &after);
    let centre = red.get_pixel(24, 24).0;
    assert!(centre[0] > 200 && centre[1] < 30 && centre[2] < 30, "the new colour map is drawn: {centre:?}");
    assert_ne!(red, first);
}

#[test]
fn preparing_again_on_the_same_mesh_uploads_no_new_mesh() {
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let plane = relieflab::assets::resolve_model("plane").unwrap();
    let sphere = relieflab::assets::resolve_model("sphere").unwrap();
    for id in ["texture", "bump", "relief"] {
        renderer.prepare(&common::technique(id), &material, &plane, &Values::new()).unwrap();
    }
    assert_eq!(renderer.cached_meshes(), 1, "three prepares, one upload");
    renderer.prepare(&common::technique("bump"), &material, &sphere, &Values::new()).unwrap();
    assert_eq!(renderer.cached_meshes(), 2);
}

#[test]
fn the_normal_and_shadow_outputs_show_the_shading_normal_and_the_light_that_arrives() {
    use relieflab::render::OutputMode;
    let (_context, mut renderer) = common::renderer();
    let mesh = relieflab::assets::resolve_model("plane").unwrap();
    let scene = Scene { camera: View::Front.camera(), ..Scene::default() };
    // A flat height field: every shading normal is the polygon's, (0, 0, 1) → (128, 128, 255).
    let flat = common::scratch("normal-output").join("flat");
    std::fs::create_dir_all(&flat).unwrap();
    image::RgbaImage::from_pixel(8, 8, image::Rgba([200, 120, 60, 255]))
        .save(flat.join("color.png"))
        .unwrap();
    image::GrayImage::from_pixel(8, 8, image::Luma([255])).save(flat.join("height.png")).unwrap();
    let flat = relieflab::assets::Material::load(&flat).unwrap();
    for id in ["bump", "relief", "pom", "cone_step"] {
        let effect = common::technique(id);
        let n = renderer
            .render_float(&effect, &flat, &mesh, &scene, &Values::new(), (32, 32), OutputMode::Normal)
            .unwrap();
        let p = n.pixel(16, 16);
        assert!((p[0] - 0.5).abs() < 0.01 && (p[1] - 0.5).abs() < 0.01 && p[2] > 0.99, "{id}: {p:?}");
    }
    // Bricks from a low light: relief's shadow mask has shadowed pixels, and none without
    // self-shadowing; bump mapping never shadows.
    let bricks = relieflab::assets::Material::resolve("bricks").unwrap();
    let low = Scene { light: glam::Vec3::new(-3.0, 0.3, 0.6), ..scene };
    let effect = common::technique("relief");
    let dark =
        |values: &Values, effect: &relieflab::effect::Effect, renderer: &mut relieflab::render::Renderer| {
            let s = renderer
                .render_float(effect, &bricks, &mesh, &low, values, (64, 64), OutputMode::Shadow)
                .unwrap();
            // Shadowed pixels are black; the background is not.
            s.pixels().filter(|p| p[0] == 0.0 && p[1] == 0.0 && p[2] == 0.0).count()
        };
    let shadowed = dark(&Values::new(), &effect, &mut renderer);
    assert!(shadowed > 64 * 64 / 50, "relief from a low light shadows: {shadowed} pixels");
    let off: Values = [effect.parse_assignment("self_shadow=false").unwrap()].into_iter().collect();
    assert_eq!(dark(&off, &effect, &mut renderer), 0);
    assert_eq!(dark(&Values::new(), &common::technique("bump"), &mut renderer), 0);
}

#[test]
fn gl_objects_delete_into_their_own_context_and_keep_it_alive() {
    use relieflab::gl::{headless, texture::TexelData, SamplerState, Texture};
    let texels = [255u8; 4 * 4 * 4];
    let a = headless().unwrap();
    let from_a = Texture::new(&a.gl, 4, 4, TexelData::Rgba8(&texels), SamplerState::default()).unwrap();
    // A second context on this thread, current now; it draws the same before and after A's
    // texture is deleted (the delete goes to A, and B is current again afterwards).
    let b = headless().unwrap();
    let mut renderer = relieflab::render::Renderer::new(b.gl.clone());
    let scene = Scene { camera: View::Oblique.camera(), ..Scene::default() };
    let draw = |renderer: &mut relieflab::render::Renderer| {
        let material = relieflab::assets::Material::resolve("tiles").unwrap();
        let mesh = relieflab::assets::resolve_model("plane").unwrap();
        let effect = common::technique("bump");
        renderer.render_image(&effect, &material, &mesh, &scene, &Values::new(), (32, 32)).unwrap()
    };
    let before = draw(&mut renderer);
    drop(from_a);
    assert_eq!(draw(&mut renderer,), before, "B is current again after a delete in A");
    // A texture that outlives the context it came from keeps it alive and deletes into it.
    let late = Texture::new(&a.gl, 4, 4, TexelData::Rgba8(&texels), SamplerState::default()).unwrap();
    drop(a);
    drop(late);
    assert_eq!(draw(&mut renderer), before);
}

#[test]
fn legacy_builtins_transform_and_light_as_the_fixed_function_pipeline_would() {
    // ftransform() puts the model where WorldViewProjection does: the temperature shader
    // (legacy) covers the pixels texture mapping (semantics) covers.
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    let sphere = relieflab::assets::resolve_model("sphere").unwrap();
    let scene = Scene { camera: View::Oblique.framing(&sphere), ..Scene::default() };
    let render = |renderer: &mut relieflab::render::Renderer, effect: &relieflab::effect::Effect| {
        renderer.render_image(effect, &material, &sphere, &scene, &Values::new(), (96, 96)).unwrap()
    };
    let background = |p: &image::Rgba<u8>| p.0[..3] == [26, 26, 31] || p.0[..3] == [25, 25, 30];
    let legacy = render(&mut renderer, &common::technique("temperature"));
    let modern = render(&mut renderer, &common::technique("texture"));
    let differ = legacy.pixels().zip(modern.pixels()).filter(|(a, b)| background(a) != background(b)).count();
    assert!(differ <= 96 * 96 / 200, "{differ} pixels covered by one and not the other");
    assert!(legacy.pixels().filter(|p| !background(p)).count() > 96 * 96 / 4);
    // gl_NormalMatrix, gl_ModelViewMatrix, gl_Vertex, gl_Normal and gl_LightSource[0] light
    // the sphere from where the scene's light is: a light on the left brightens the left.
    let dir = common::scratch("legacy-lighting").join("legacy");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("legacy.vert"),
        "varying float lit;\nvoid main()\n{\n    vec3 n = normalize(gl_NormalMatrix * gl_Normal);\n    \
         vec3 p = (gl_ModelViewMatrix * gl_Vertex).xyz;\n    vec3 l = normalize(gl_LightSource[0].position.xyz - p);\n    \
         lit = max(dot(n, l), 0.0) * gl_LightSource[0].diffuse.r;\n    gl_Position = ftransform();\n}\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("legacy.frag"),
        "varying float lit;\nvoid main()\n{\n    gl_FragColor = vec4(vec3(lit), 1.0);\n}\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("technique.toml"),
        "name = \"legacy\"\nsection = \"7.2\"\npaper = \"-\"\nsummary = \"-\"\n",
    )
    .unwrap();
    let effect = relieflab::effect::manifest::load(&dir).unwrap();
    for (x, side) in [(-3.0f32, "left"), (3.0, "right")] {
        let lit = Scene {
            light: glam::Vec3::new(x, 0.0, 2.0),
            camera: View::Front.framing(&sphere),
            ..Scene::default()
        };
        let img = renderer.render_image(&effect, &material, &sphere, &lit, &Values::new(), (96, 96)).unwrap();
        let (l, r) = (img.get_pixel(28, 48).0[0], img.get_pixel(68, 48).0[0]);
        let (near, far) = if x < 0.0 { (l, r) } else { (r, l) };
        assert!(near > far + 40, "light on the {side}: {l} (left) vs {r} (right)");
    }
}
