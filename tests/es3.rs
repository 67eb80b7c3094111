//! The browser build's shaders: every technique of the catalog, in every output mode and the
//! probe's (`render::fragment_for`: the probe's prelude and wrapped main, which no file on
//! disk holds), translated to GLSL ES 3.00 by `gl::es3` (after the legacy rewrite, as the
//! harness does), compiles and links under the Khronos reference compiler at `#version 300
//! es` — the language WebGL2 takes — and as given, at its own version. (CI installs
//! glslang-tools; without it, outside CI, the test says so and passes.) Then every golden
//! case is drawn on an OpenGL ES 3.0 context.

mod common;

use relieflab::gl::es3::to_es300;
use relieflab::gl::program::with_defines;
use relieflab::gl::stage::Stage;
use relieflab::render::OutputMode;

/// Every pass in every output mode and, for the tracers, in the probe's mode (its prelude and
/// wrapped main, which no file on disk holds), as the harness compiles it: at its own
/// `#version` and as GLSL ES 3.00.
#[test]
fn every_technique_compiles_and_links_as_glsl_es_3() {
    if std::process::Command::new("glslangValidator").arg("--version").output().is_err() {
        assert!(std::env::var_os("CI").is_none(), "CI must have glslangValidator (glslang-tools)");
        eprintln!("no glslangValidator (apt-get install glslang-tools): the ES 3.00 check is skipped");
        return;
    }
    let dir = common::scratch("es3");
    let catalog = relieflab::effect::catalog::catalog(&common::root().join("glsl")).unwrap();
    let mut failures = Vec::new();
    let mut checked = 0;
    for effect in &catalog.effects {
        for (k, pass) in effect.passes.iter().enumerate() {
            // Every output mode, and the probe where the technique reports its fetches: the
            // fragment shader as the harness compiles it (its prelude, its wrapped main).
            let probe = relieflab::render::probe::probed_by(effect).then_some(OutputMode::Probe);
            for mode in OutputMode::ALL.into_iter().chain(probe) {
                let mut defines = pass.defines.clone();
                defines.extend(mode.defines());
                let fragment = relieflab::render::fragment_for(pass, mode);
                for es in [true, false] {
                    let harness = |text: &str, stage: Stage| {
                        let legacy =
                            relieflab::gl::legacy::translate(text, stage).unwrap_or_else(|| text.to_owned());
                        with_defines(&if es { to_es300(&legacy, stage) } else { legacy }, &defines)
                    };
                    let flavour = if es { "es" } else { "gl" };
                    let stem = dir.join(format!("{}_{k}_{}_{flavour}", effect.id, mode.name()));
                    let (vert, frag) = (stem.with_extension("vert"), stem.with_extension("frag"));
                    std::fs::write(&vert, harness(&pass.vertex.text, Stage::Vertex)).unwrap();
                    std::fs::write(&frag, harness(&fragment.text, Stage::Fragment)).unwrap();
                    let out = std::process::Command::new("glslangValidator")
                        .arg("-l")
                        .arg(&vert)
                        .arg(&frag)
                        .output()
                        .unwrap();
                    checked += 1;
                    if !out.status.success() {
                        failures.push(format!(
                            "{} pass {k} ({}, {flavour}): {}",
                            effect.id,
                            mode.name(),
                            String::from_utf8_lossy(&out.stdout)
                                .lines()
                                .filter(|l| l.contains("ERROR"))
                                .take(4)
                                .collect::<Vec<_>>()
                                .join(" | ")
                        ));
                    }
                }
            }
        }
    }
    assert!(checked >= 2 * catalog.effects.len() * OutputMode::ALL.len());
    assert!(
        failures.is_empty(),
        "{} of {checked} do not compile as the harness gives them (es: GLSL ES 3.00, gl: their own #version):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The browser build's path without a browser: every golden case drawn on an OpenGL ES 3.0
/// context (Mesa's llvmpipe, the rasteriser of the golden images) — the shaders translated
/// to GLSL ES 3.00 as they compile, the ES branches of the state code taken — matches the
/// native golden image. The one-fetch techniques come out within their own `[check]`
/// bounds; the tracers' loops differ in the last bits (measured on Mesa 22.3: FLIP mean at
/// most 0.0149, relaxed cone on the plane at 80°), so every case is held to FLIP mean 0.02
/// and p99 0.2 — a technique of another family is at 0.28 or more. What differs in the
/// browser (`relieflab goldens`, within `web_flip`) is then the rasteriser, not the path.
/// How close the ES path on llvmpipe comes to the golden images (see below).
const ES_PATH: [f32; 2] = [0.02, 0.2];

#[test]
fn every_golden_case_draws_on_opengl_es_3_as_natively() {
    let context =
        relieflab::gl::headless_es(relieflab::gl::Device::Software).unwrap_or_else(|e| panic!("{e}"));
    assert!(context.info.version.contains("OpenGL ES 3"), "asked for OpenGL ES 3, got {}", context.info);
    let mut renderer = relieflab::render::Renderer::new(context.gl.clone());
    let catalog = relieflab::effect::catalog::catalog(&common::root().join("glsl")).unwrap();
    let mut failures = Vec::new();
    let mut checked = 0;
    for effect in &catalog.effects {
        for case in relieflab::render::Case::of(effect, &relieflab::render::case::BROWSER_VIEWS) {
            let golden = common::root().join("tests/golden").join(format!("{}.png", case.name()));
            // Compared here, not through golden::check: UPDATE_GOLDEN=1 must never write
            // golden images from this path.
            let result = case.render(&mut renderer, effect).map_err(|e| e.to_string()).and_then(|image| {
                let reference =
                    image::open(&golden).map_err(|e| format!("{}: {e}", golden.display()))?.to_rgba8();
                let (stats, _) = relieflab::golden::flip(&reference, &image);
                match stats.mean <= ES_PATH[0] && stats.p99 <= ES_PATH[1] {
                    true => Ok(()),
                    false => Err(format!(
                        "FLIP mean {:.4}, p99 {:.4} (allowed {ES_PATH:?})",
                        stats.mean, stats.p99
                    )),
                }
            });
            checked += 1;
            if let Err(e) = result {
                failures.push(format!("{}: {e}", case.name()));
            }
        }
    }
    assert!(checked >= 60, "only {checked} cases");
    assert!(
        failures.is_empty(),
        "{} of {checked} cases differ on OpenGL ES 3:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
