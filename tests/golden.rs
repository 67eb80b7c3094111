//! Golden images: every technique on the plane and the sphere from the three views, 256²,
//! compared with NVIDIA FLIP and, for the ray tracers, a WebRender-style fuzzy bound.
//! `UPDATE_GOLDEN=1 cargo test --test golden` rewrites the references; a mismatch writes
//! `tests/golden/<name>.actual.png` and `<name>.diff.png` (git-ignored).
//!
//! Tolerances, each stated with its test. Set on Mesa 22.3 llvmpipe (LLVM 15, 256 bits),
//! where repeated runs are bit-identical (FLIP 0, no pixel differs); the margins are for
//! other llvmpipe builds, whose rasterisation and filtering differ in the last bits.
//! - `SHADED` (texture, bump, the parallax pair, displacement: one fetch, smooth images): FLIP mean ≤
//!   0.01, 99th percentile ≤ 0.15.
//! - `TRACED` (steep parallax, POM, relief, the cone tracers, dual-depth relief): FLIP mean ≤ 0.004, p99 ≤ 0.08, and at most
//!   64 of the 65 536 pixels differ at all, by at most 48 per channel. One binary step more
//!   or fewer in relief changes thousands of pixels (`an_off_by_one_in_the_search_fails_
//!   the_golden` in tests/tracers.rs checks that this bound catches it).

mod common;

use common::{SHADED, TRACED};
use relieflab::golden::{self, Tolerance};
use relieflab::picture::luminance_stats;
use relieflab::render::{Scene, Values, View};

fn golden_case(id: &str, model: &str, view: View, tolerance: Tolerance) {
    golden_case_spread(id, model, view, tolerance, 10.0)
}

/// `golden_case` for a technique whose picture is one flat colour on the background (the
/// temperature shader): it is not blank when the object stands out by `spread`.
fn golden_case_spread(id: &str, model: &str, view: View, tolerance: Tolerance, min_spread: f32) {
    let (_context, mut renderer) = common::renderer();
    let effect = common::technique(id);
    let mesh = relieflab::assets::resolve_model(model).unwrap();
    let scene = Scene { camera: view.framing(&mesh), ..Scene::default() };
    let image = common::render(&mut renderer, id, &effect.material, model, scene, &Values::new(), 256);
    // Not a blank frame: the object covers much of it and has texture.
    let (_, spread) = luminance_stats(&image, 0, 256);
    assert!(spread > min_spread, "{id}/{model}/{}: picture looks blank (luminance σ {spread})", view.name());
    let path = common::root().join("tests/golden").join(format!("{id}_{model}_{}.png", view.name()));
    let stats = golden::check(&path, &image, tolerance).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("{}: FLIP mean {:.5}, p99 {:.5}", path.display(), stats.mean, stats.p99);
}

macro_rules! golden_tests {
    ($($id:ident: $tolerance:expr;)*) => {
        $( mod $id {
            use super::*;
            #[test] fn plane_front() { golden_case(stringify!($id), "plane", View::Front, $tolerance); }
            #[test] fn plane_oblique() { golden_case(stringify!($id), "plane", View::Oblique, $tolerance); }
            #[test] fn plane_grazing() { golden_case(stringify!($id), "plane", View::Grazing, $tolerance); }
            #[test] fn sphere_front() { golden_case(stringify!($id), "sphere", View::Front, $tolerance); }
            #[test] fn sphere_oblique() { golden_case(stringify!($id), "sphere", View::Oblique, $tolerance); }
            #[test] fn sphere_grazing() { golden_case(stringify!($id), "sphere", View::Grazing, $tolerance); }
        } )*
    };
}

/// Techniques that draw on one flat polygon only (relief texture mapping's pre-warp).
macro_rules! golden_tests_plane {
    ($($id:ident: $tolerance:expr;)*) => {
        $( mod $id {
            use super::*;
            #[test] fn plane_front() { golden_case(stringify!($id), "plane", View::Front, $tolerance); }
            #[test] fn plane_oblique() { golden_case(stringify!($id), "plane", View::Oblique, $tolerance); }
            #[test] fn plane_grazing() { golden_case(stringify!($id), "plane", View::Grazing, $tolerance); }
        } )*
    };
}

golden_tests_plane! {
    relief_texture: SHADED;
}

golden_tests! {
    texture: SHADED;
    bump: SHADED;
    parallax: SHADED;
    parallax_limited: SHADED;
    steep_parallax: TRACED;
    pom: TRACED;
    relief: TRACED;
    cone_step: TRACED;
    relaxed_cone: TRACED;
    displacement: SHADED;
    dual_depth: TRACED;
    parallax_scroll: SHADED;
}

/// One flat colour: the object against the background.
mod temperature {
    use super::*;
    #[test]
    fn plane_front() {
        golden_case_spread("temperature", "plane", View::Front, SHADED, 3.0);
    }
    #[test]
    fn plane_oblique() {
        golden_case_spread("temperature", "plane", View::Oblique, SHADED, 3.0);
    }
    #[test]
    fn plane_grazing() {
        golden_case_spread("temperature", "plane", View::Grazing, SHADED, 3.0);
    }
    #[test]
    fn sphere_front() {
        golden_case_spread("temperature", "sphere", View::Front, SHADED, 3.0);
    }
    #[test]
    fn sphere_oblique() {
        golden_case_spread("temperature", "sphere", View::Oblique, SHADED, 3.0);
    }
    #[test]
    fn sphere_grazing() {
        golden_case_spread("temperature", "sphere", View::Grazing, SHADED, 3.0);
    }
}
