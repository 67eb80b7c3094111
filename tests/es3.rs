//! The browser build's shaders: every technique of the catalog, in every output mode,
//! translated to GLSL ES 3.00 by `gl::es3` (after the legacy rewrite, as the harness does),
//! compiles and links under the Khronos reference compiler at `#version 300 es` — the
//! language WebGL2 takes. (CI installs glslang-tools; without it, outside CI, the test says
//! so and passes.)

mod common;

use relieflab::gl::es3::to_es300;
use relieflab::gl::program::with_defines;
use relieflab::gl::stage::Stage;
use relieflab::render::OutputMode;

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
            for mode in OutputMode::ALL {
                let mut defines = pass.defines.clone();
                defines.extend(mode.defines());
                let es = |text: &str, stage: Stage| {
                    let legacy =
                        relieflab::gl::legacy::translate(text, stage).unwrap_or_else(|| text.to_owned());
                    with_defines(&to_es300(&legacy, stage), &defines)
                };
                let stem = dir.join(format!("{}_{k}_{}", effect.id, mode.name()));
                let (vert, frag) = (stem.with_extension("vert"), stem.with_extension("frag"));
                std::fs::write(&vert, es(&pass.vertex.text, Stage::Vertex)).unwrap();
                std::fs::write(&frag, es(&pass.fragment.text, Stage::Fragment)).unwrap();
                let out = std::process::Command::new("glslangValidator")
                    .arg("-l")
                    .arg(&vert)
                    .arg(&frag)
                    .output()
                    .unwrap();
                checked += 1;
                if !out.status.success() {
                    failures.push(format!(
                        "{} pass {k} ({}): {}",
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
    assert!(checked >= catalog.effects.len() * OutputMode::ALL.len());
    assert!(
        failures.is_empty(),
        "{} of {checked} do not compile as ES 3.00:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
