//! Helpers shared by the integration tests: a headless context per test and one-call
//! rendering of a technique.
#![allow(dead_code)]

use std::path::PathBuf;

use image::RgbaImage;
use relieflab::assets::{self, Material};
use relieflab::effect::{catalog, Effect};
use relieflab::gl::{self, Headless};
use relieflab::render::{Renderer, Scene, Values};

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn technique(id: &str) -> Effect {
    catalog::find(&root().join("glsl"), id).unwrap_or_else(|e| panic!("{e}"))
}

/// A headless context and a renderer on it; keep both alive together. Pinned to Mesa's
/// software rasteriser, which made the golden images: a machine with a GPU runs the same
/// tests, and a context on anything else fails naming the renderer it got.
pub fn renderer() -> (Headless, Renderer) {
    let context = gl::headless_on_device(gl::Device::Software).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        context.info.renderer.contains("llvmpipe"),
        "the golden images were made with llvmpipe; this context is {}",
        context.info
    );
    let renderer = Renderer::new(context.gl.clone());
    (context, renderer)
}

/// Renders `id` on `material` / `model` with `scene` and `values` at `size`².
pub fn render(
    renderer: &mut Renderer,
    id: &str,
    material: &str,
    model: &str,
    scene: Scene,
    values: &Values,
    size: u32,
) -> RgbaImage {
    let effect = technique(id);
    let material = Material::resolve(material).unwrap_or_else(|e| panic!("{e}"));
    let mesh = assets::resolve_model(model).unwrap_or_else(|e| panic!("{e}"));
    renderer
        .render_image(&effect, &material, &mesh, &scene, values, (size, size))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// A unique scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("relieflab-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
