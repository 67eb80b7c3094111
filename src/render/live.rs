//! An effect that follows its files: the hot reload of the viewer (issue 9), kept free of
//! windows so it is tested offscreen.
//!
//! A [`LiveEffect`] holds the effect last loaded and prepared without error. [`LiveEffect::
//! poll`] looks at the manifest and the shaders (their contents, so that two saves within a
//! clock tick still count); when one changed it loads and prepares the effect again. If that
//! fails — a shader that does not compile, a manifest that does not parse — the error (which
//! names the file, the stage and the line) is returned and kept, and the last good program
//! keeps drawing. The values set in a panel live outside, with the caller;
//! [`LiveEffect::keep_values`] drops only those the new manifest no longer accepts.

use std::path::{Path, PathBuf};

use super::{Prepared, RenderError, Renderer, Values};
use crate::assets::{Material, Mesh};
use crate::effect::{manifest, Effect};

/// An effect, prepared, and the state of the files it came from.
pub struct LiveEffect {
    /// The technique folder.
    dir: PathBuf,
    pub effect: Effect,
    pub prepared: Prepared,
    /// BLAKE3 of each watched file as last loaded (or last seen failing).
    seen: Vec<(PathBuf, Option<blake3::Hash>)>,
    /// The error of the last reload that failed, until one succeeds.
    pub error: Option<String>,
}

fn fingerprint(path: &Path) -> Option<blake3::Hash> {
    std::fs::read(path).ok().map(|bytes| blake3::hash(&bytes))
}

/// Every watched file with its fingerprint now.
fn seen(effect: &Effect) -> Vec<(PathBuf, Option<blake3::Hash>)> {
    watched(effect).into_iter().map(|p| (p.clone(), fingerprint(&p))).collect()
}

/// The manifest and every shader the effect reads.
fn watched(effect: &Effect) -> Vec<PathBuf> {
    let mut files = vec![effect.source.clone()];
    for pass in &effect.passes {
        for path in [&pass.vertex.path, &pass.fragment.path] {
            if !files.contains(path) {
                files.push(path.clone());
            }
        }
    }
    files
}

impl LiveEffect {
    /// Loads the technique in `dir` and prepares it.
    pub fn open(
        renderer: &mut Renderer,
        dir: &Path,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
    ) -> Result<LiveEffect, RenderError> {
        let effect = manifest::find(Path::new(""), &dir.to_string_lossy())?;
        let prepared = renderer.prepare(&effect, material, mesh, values)?;
        Ok(LiveEffect { dir: dir.to_owned(), seen: seen(&effect), effect, prepared, error: None })
    }

    /// Whether a watched file differs from when it was last read.
    pub fn changed(&self) -> bool {
        self.seen.iter().any(|(path, hash)| fingerprint(path) != *hash)
    }

    /// Reloads if a file changed: None when nothing changed, Some(Ok) when the new effect
    /// replaced the old, Some(Err(message)) when it failed and the old one stays.
    pub fn poll(
        &mut self,
        renderer: &mut Renderer,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
    ) -> Option<Result<(), String>> {
        if !self.changed() {
            return None;
        }
        Some(self.reload(renderer, material, mesh, values))
    }

    /// Loads and prepares the effect again; on failure keeps the last good one.
    pub fn reload(
        &mut self,
        renderer: &mut Renderer,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
    ) -> Result<(), String> {
        let attempt = manifest::find(Path::new(""), &self.dir.to_string_lossy())
            .map_err(RenderError::from)
            .and_then(|effect| {
                let values = LiveEffect::keep_values(&effect, values);
                renderer.prepare(&effect, material, mesh, &values).map(|p| (effect, p))
            });
        match attempt {
            Ok((effect, prepared)) => {
                self.seen = seen(&effect);
                self.effect = effect;
                self.prepared = prepared;
                self.error = None;
                Ok(())
            }
            Err(e) => {
                // Remember what was seen, so the same broken files are not retried every
                // frame; the next save retries.
                for (path, hash) in &mut self.seen {
                    *hash = fingerprint(path);
                }
                let message = e.to_string();
                self.error = Some(message.clone());
                Err(message)
            }
        }
    }

    /// The values `effect` still accepts: variables it has, editable, of the same type.
    pub fn keep_values(effect: &Effect, values: &Values) -> Values {
        values
            .iter()
            .filter(|(name, value)| {
                effect.editable().any(|(n, e)| {
                    n == name.as_str()
                        && std::mem::discriminant(*value) == std::mem::discriminant(&e.default)
                        && value.components().len() == e.default.components().len()
                })
            })
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect()
    }
}
