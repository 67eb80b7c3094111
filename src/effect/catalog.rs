//! The techniques a user can name: every folder under `glsl/` ([`catalog`]), and one
//! technique from a name, a folder or a RenderMonkey workspace ([`find`]). Above both front
//! ends: it loads manifests ([`manifest::load`]) and imports workspaces ([`rfx`]).

use std::path::{Path, PathBuf};

use super::manifest::{self, load, MANIFEST};
use super::{rfx, Effect, EffectError};
use crate::assets::{self, AssetError};

/// `glsl/` under the project root, or an error naming the root and what it lacks.
pub fn glsl_dir() -> Result<PathBuf, AssetError> {
    assets::root_dir("glsl")
}

/// What `glsl/` holds: the techniques that load, in thesis order (by section number), and
/// the folders that do not, each with its error. One broken folder hides nothing else.
#[derive(Debug, Default)]
pub struct Catalog {
    /// The techniques that load, in thesis order.
    pub effects: Vec<Effect>,
    /// The folders that do not, each with why.
    pub broken: Vec<Broken>,
}

/// A technique folder that does not load.
#[derive(Debug)]
pub struct Broken {
    /// The folder's name.
    pub id: String,
    /// Why it does not load.
    pub error: EffectError,
}

impl Catalog {
    /// The ids of the techniques that load.
    pub fn ids(&self) -> Vec<String> {
        self.effects.iter().map(|e| e.id.clone()).collect()
    }

    /// "techniques are: a, b (and broken: c)", for messages about unknown names.
    pub fn describe(&self) -> String {
        let mut text = match self.effects.len() {
            0 => "no technique loads".to_owned(),
            _ => format!("techniques are: {}", self.ids().join(", ")),
        };
        if !self.broken.is_empty() {
            let broken: Vec<&str> = self.broken.iter().map(|b| b.id.as_str()).collect();
            text.push_str(&format!(" (broken, see `relieflab list`: {})", broken.join(", ")));
        }
        text
    }
}

/// Loads every folder under `glsl` (hidden ones excepted). Fails only when `glsl` itself
/// cannot be listed.
pub fn catalog(glsl: &Path) -> Result<Catalog, EffectError> {
    let entries = crate::files::list_dir(glsl).map_err(|e| {
        EffectError::manifest(
            glsl,
            format!("cannot list the techniques folder: {}", crate::files::describe(&e)),
        )
    })?;
    let mut dirs: Vec<PathBuf> = entries
        .into_iter()
        .filter(|p| {
            crate::files::is_dir(p) && !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.'))
        })
        .collect();
    dirs.sort();
    let mut catalog = Catalog::default();
    for dir in dirs {
        match load(&dir) {
            Ok(effect) => catalog.effects.push(effect),
            Err(error) => catalog.broken.push(Broken { id: manifest::folder_name(&dir), error }),
        }
    }
    catalog
        .effects
        .sort_by(|a, b| section_key(&a.section).cmp(&section_key(&b.section)).then(a.id.cmp(&b.id)));
    Ok(catalog)
}

/// The technique a user names: a folder path (that exists), else a built-in id under
/// `glsl`. Loads only that one folder, so a broken neighbour does not stand in the way;
/// an unknown name lists the ones that load.
pub fn find(glsl: &Path, arg: &str) -> Result<Effect, EffectError> {
    // A RenderMonkey workspace, `file.rfx` or `file.rfx:Effect`: imported, then loaded.
    if let Some((path, effect)) = rfx::split_arg(arg) {
        let (dir, warnings) = rfx::import_for_use(&path, effect.as_deref())
            .map_err(|e| EffectError::manifest(&e.path, e.message))?;
        let mut loaded = load_folder(&dir)?;
        loaded.origin = Some(arg.to_owned());
        loaded.warnings = warnings.iter().map(|w| format!("{}: {w}", path.display())).collect();
        return Ok(loaded);
    }
    let unknown = |reason: String| {
        let known = catalog(glsl).map(|c| c.describe()).unwrap_or_else(|e| e.to_string());
        EffectError::Unknown { name: arg.to_owned(), reason, known }
    };
    match crate::files::lookup(arg, Path::new("")) {
        Err(reason) => Err(unknown(reason)),
        Ok(crate::files::Named::Path(path)) => load_folder(&path),
        Ok(crate::files::Named::Name(name)) => {
            let dir = glsl.join(name);
            if crate::files::is_dir(&dir) {
                load_folder(&dir)
            } else {
                let ids = catalog(glsl).map(|c| c.ids()).unwrap_or_default();
                let ids: Vec<&str> = ids.iter().map(String::as_str).collect();
                Err(unknown(format!(
                    "no such folder here, and no built-in technique of that name{}",
                    crate::files::did_you_mean(name, &ids)
                )))
            }
        }
    }
}

/// Loads a technique folder, saying what is wrong with a path that is not one.
fn load_folder(path: &Path) -> Result<Effect, EffectError> {
    if !crate::files::is_dir(path) {
        return Err(EffectError::manifest(
            path,
            "is a file, not a technique folder (one holding technique.toml)",
        ));
    }
    if !crate::files::is_file(&path.join(MANIFEST)) {
        return Err(EffectError::manifest(
            path,
            format!("is not a technique folder: it has no {MANIFEST} (next to <id>.vert and <id>.frag)"),
        ));
    }
    load(path)
}

/// `"6.1.2"` → `[6, 1, 2]`, for sorting.
fn section_key(section: &str) -> Vec<u32> {
    section
        .split(|c: char| !c.is_ascii_digit() && c != '.')
        .next()
        .unwrap_or("")
        .split('.')
        .filter_map(|p| p.parse().ok())
        .collect()
}
