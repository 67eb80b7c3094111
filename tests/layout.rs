//! The project's layout conventions (ARCHITECTURE.md, "Conventions"): one stem per technique, a manifest that
//! loads, GLSL files that start with their own `#version`, golden pictures for each.

mod common;

use relieflab::assets::procedural;
use relieflab::effect::catalog;

#[test]
fn every_technique_folder_has_exactly_its_stem() {
    let glsl = common::root().join("glsl");
    let mut ids = Vec::new();
    for entry in std::fs::read_dir(&glsl).unwrap() {
        let dir = entry.unwrap().path();
        if !dir.is_dir() {
            continue;
        }
        let id = dir.file_name().unwrap().to_string_lossy().into_owned();
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|f| f.ends_with(".vert") || f.ends_with(".frag") || f == "technique.toml")
            .collect();
        files.sort();
        let mut want = vec![format!("{id}.frag"), format!("{id}.vert"), "technique.toml".to_owned()];
        want.sort();
        assert_eq!(files, want, "glsl/{id}/");
        ids.push(id);
    }
    ids.sort();
    let catalog = catalog::catalog(&glsl).unwrap();
    assert!(catalog.broken.is_empty(), "broken techniques: {:?}", catalog.broken);
    let mut loaded = catalog.ids();
    loaded.sort();
    assert_eq!(ids, loaded, "every folder's manifest loads");
    assert!(ids.contains(&"texture".to_owned()) && ids.contains(&"bump".to_owned()));
}

#[test]
fn every_glsl_file_starts_with_its_own_version() {
    let glsl = common::root().join("glsl");
    for effect in catalog::catalog(&glsl).unwrap().effects {
        for pass in &effect.passes {
            for source in [&pass.vertex, &pass.fragment] {
                let first = source.text.lines().next().unwrap_or("");
                assert!(
                    first == "#version 110" || first == "#version 120",
                    "{}: first line is `{first}`",
                    source.path.display()
                );
                // GLSL 1.10's character set is a subset of ASCII; some drivers reject
                // anything else even in comments.
                if let Some((n, line)) = source.text.lines().enumerate().find(|(_, l)| !l.is_ascii()) {
                    panic!("{}:{}: not ASCII: {line}", source.path.display(), n + 1);
                }
                assert!(
                    source.text.contains("Thesis:") && source.text.contains("Paper:"),
                    "{}: cite the thesis and the paper",
                    source.path.display()
                );
            }
        }
    }
}

#[test]
fn every_technique_has_golden_pictures() {
    // On the sphere too, unless the technique refuses it (relief texture mapping pre-warps
    // for one flat polygon): then preparing it there must fail with its reason.
    let golden = common::root().join("tests/golden");
    let (_context, mut renderer) = common::renderer();
    let material = relieflab::assets::Material::resolve("tiles").unwrap();
    for id in catalog::catalog(&common::root().join("glsl")).unwrap().ids() {
        let effect = common::technique(&id);
        assert!(!effect.check.models.is_empty(), "{id}: no model to check");
        for model in &effect.check.models {
            let mesh = relieflab::assets::resolve_model(model).unwrap();
            if model != "plane" {
                if let Err(e) = renderer.prepare(&effect, &material, &mesh, &relieflab::render::Values::new())
                {
                    assert!(e.to_string().contains("not one"), "{id} on the {model}: {e}");
                    continue;
                }
            }
            for view in relieflab::render::View::ALL {
                let path = golden.join(format!("{id}_{model}_{}.png", view.name()));
                assert!(path.is_file(), "missing {}", path.display());
            }
        }
    }
}

#[test]
fn media_regenerates_bit_for_bit() {
    let problems = procedural::check_media(&common::root().join("media"));
    assert!(problems.is_empty(), "run `cargo run --release -- media` and commit:\n{}", problems.join("\n"));
}
