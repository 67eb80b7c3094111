//! Import → export → import renders the same picture, for every workspace of the project's
//! fixtures (tests/fixtures/rfx) and, where it is present, the public corpus
//! (`RELIEFLAB_RFX_CORPUS`, else ../shared/rfx beside the clone): what `export` writes must
//! carry everything the import read (passes, stream maps, targets, states, lights, models).

mod common;

use std::path::{Path, PathBuf};

use relieflab::assets::{self, Material};
use relieflab::effect::{catalog, manifest, rfx, Effect};
use relieflab::render::{Renderer, Scene, Values, View};

fn workspaces() -> Vec<PathBuf> {
    let mut dirs = vec![common::root().join("tests/fixtures/rfx")];
    match std::env::var_os("RELIEFLAB_RFX_CORPUS") {
        Some(corpus) => dirs.push(PathBuf::from(corpus)),
        None => dirs.push(common::root().join("../shared/rfx")),
    }
    let mut files: Vec<PathBuf> = dirs
        .iter()
        .filter_map(|d| std::fs::read_dir(d).ok())
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "rfx"))
        .collect();
    files.sort();
    files
}

/// The picture `import --render` makes of `effect`, small.
fn picture(renderer: &mut Renderer, effect: &Effect) -> Result<image::RgbaImage, String> {
    let material = Material::resolve(&effect.material).map_err(|e| e.to_string())?;
    let model = assets::resolve_model_in(&effect.model, &effect.dir()).map_err(|e| e.to_string())?;
    let mut camera = View::Oblique.camera();
    if let Some([yaw, pitch]) = effect.camera {
        (camera.yaw, camera.pitch) = (yaw, pitch);
    }
    let scene = Scene { camera: camera.fit(&model, 1.0), ..Scene::default() };
    renderer
        .render_image(effect, &material, &model, &scene, &Values::new(), (96, 96))
        .map_err(|e| e.to_string())
}

fn export(folder: &Path, out: &Path) -> Result<(), String> {
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_relieflab"))
        .args(["export", "-t", folder.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .map_err(|e| e.to_string())?;
    if run.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&run.stderr).into_owned())
    }
}

#[test]
fn every_workspace_survives_import_export_import() {
    let (_context, mut renderer) = common::renderer();
    let dir = common::scratch("rfx-round-trip");
    let (mut compared, mut problems) = (0, Vec::new());
    let all = workspaces();
    assert!(all.len() >= 5, "the fixtures alone hold five workspaces: {all:?}");
    for (w, path) in all.iter().enumerate() {
        let Ok(ws) = rfx::read(path) else { continue };
        let folder = dir.join(format!("w{w}"));
        let folders = rfx::write(&ws, &folder).unwrap();
        for (imported, effect_dir) in ws.effects.iter().zip(&folders) {
            let name = format!("{}: {}", path.file_name().unwrap().to_string_lossy(), imported.name);
            let Ok(first) = manifest::load(effect_dir) else { continue };
            // What does not render the first time is the import's failure, counted there.
            let Ok(a) = picture(&mut renderer, &first) else { continue };
            let out = folder.join(format!("{}.rfx", imported.id));
            if let Err(e) = export(effect_dir, &out) {
                problems.push(format!("{name}: export failed: {e}"));
                continue;
            }
            let second = match catalog::find(&dir, out.to_str().unwrap()) {
                Ok(e) => e,
                Err(e) => {
                    problems.push(format!("{name}: the export does not import: {e}"));
                    continue;
                }
            };
            match picture(&mut renderer, &second) {
                Ok(b) => {
                    let (stats, _) = relieflab::golden::flip(&a, &b);
                    compared += 1;
                    if stats.mean > 0.005 {
                        problems.push(format!(
                            "{name}: the round trip renders otherwise (mean FLIP {:.4})",
                            stats.mean
                        ));
                        a.save(dir.join(format!("{}-{}-a.png", w, imported.id))).unwrap();
                        b.save(dir.join(format!("{}-{}-b.png", w, imported.id))).unwrap();
                    }
                }
                Err(e) => problems.push(format!("{name}: the export does not render: {e}")),
            }
        }
    }
    eprintln!("{compared} effects compared after a round trip, {} problems", problems.len());
    assert!(
        problems.is_empty(),
        "{} of {} round trips differ:\n{}",
        problems.len(),
        compared + problems.len(),
        problems.join("\n")
    );
    assert!(compared >= 5, "only {compared} effects were compared");
}
