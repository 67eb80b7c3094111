//! Golden images: each technique on the plane and the sphere from two views, 256², compared
//! with NVIDIA FLIP. `UPDATE_GOLDEN=1 cargo test --test golden` rewrites the references; a
//! mismatch writes `tests/golden/<name>.actual.png` and `<name>.diff.png` (git-ignored).
//!
//! Tolerance: mean FLIP ≤ 0.01 and 99th-percentile FLIP ≤ 0.15. Set on Mesa 22.3 llvmpipe
//! (LLVM 15, 256 bits), where repeated runs are bit-identical (FLIP 0); the margin is for
//! other llvmpipe builds, whose rasterisation and filtering differ in the last bits.

mod common;

use relieflab::golden::{self, luminance_stats, Tolerance};
use relieflab::render::{Scene, Values, View};

const TOLERANCE: Tolerance = Tolerance::flip(0.01, 0.15);

fn golden_case(id: &str, model: &str, view: View) {
    let (_context, mut renderer) = common::renderer();
    let effect = common::technique(id);
    let scene = Scene { camera: view.camera(), ..Scene::default() };
    let image = common::render(&mut renderer, id, &effect.material, model, scene, &Values::new(), 256);
    // Not a blank frame: the object covers much of it and has texture.
    let (_, spread) = luminance_stats(&image, 0, 256);
    assert!(spread > 10.0, "{id}/{model}/{}: picture looks blank (luminance σ {spread})", view.name());
    let path = common::root().join("tests/golden").join(format!("{id}_{model}_{}.png", view.name()));
    let stats = golden::check(&path, &image, TOLERANCE).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("{}: FLIP mean {:.5}, p99 {:.5}", path.display(), stats.mean, stats.p99);
}

macro_rules! golden_tests {
    ($($name:ident: $id:literal, $model:literal, $view:expr;)*) => {
        $( #[test] fn $name() { golden_case($id, $model, $view); } )*
    };
}

golden_tests! {
    texture_plane_front: "texture", "plane", View::Front;
    texture_plane_oblique: "texture", "plane", View::Oblique;
    texture_sphere_front: "texture", "sphere", View::Front;
    texture_sphere_oblique: "texture", "sphere", View::Oblique;
    bump_plane_front: "bump", "plane", View::Front;
    bump_plane_oblique: "bump", "plane", View::Oblique;
    bump_sphere_front: "bump", "sphere", View::Front;
    bump_sphere_oblique: "bump", "sphere", View::Oblique;
}
