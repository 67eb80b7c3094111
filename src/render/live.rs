//! An effect that follows its files: the hot reload of the viewer, kept free of
//! windows so it is tested offscreen.
//!
//! A [`LiveEffect`] holds the effect last loaded and prepared without error, and follows
//! the manifest and the shaders with `notify` ([`crate::files::Watch`]). [`LiveEffect::poll`]
//! does nothing until an event came; then it compares the files' contents with those last
//! loaded (so a touch or a save of the same text does not rebuild, and two saves within a
//! clock tick still count), and when one changed it loads and prepares the effect again. If that
//! fails — a shader that does not compile, a manifest that does not parse — the error (which
//! names the file, the stage and the line) is returned and kept, and the last good program
//! keeps drawing. The values set in a panel live outside, with the caller;
//! [`LiveEffect::keep_values`] drops only those the new manifest no longer accepts.

use std::path::{Path, PathBuf};

use super::{OutputMode, Prepared, RenderError, Renderer, Values};
use crate::assets::{Material, Mesh};
use crate::effect::{catalog, Effect};
use crate::files::{Wake, Watch};

/// An effect, prepared (in an output mode: the picture, or a debug view), and the state of
/// the files it came from.
pub struct LiveEffect {
    /// The technique folder.
    dir: PathBuf,
    pub prepared: Prepared,
    /// BLAKE3 of each watched file as last loaded (or last seen failing).
    seen: Vec<(PathBuf, Option<blake3::Hash>)>,
    /// The error of the last reload that failed, until one succeeds.
    pub error: Option<String>,
    /// notify's watch on the folders of the files in `seen`.
    watch: Watch,
    /// Called when a followed file changes (wakes the viewer's event loop).
    wake: Option<Wake>,
}

fn fingerprint(path: &Path) -> Option<blake3::Hash> {
    crate::files::read_bounded(path, crate::files::MAX_BINARY_BYTES).ok().map(|bytes| blake3::hash(&bytes))
}

/// Every watched file with its fingerprint now.
fn seen(effect: &Effect) -> Vec<(PathBuf, Option<blake3::Hash>)> {
    watched(effect).into_iter().map(|p| (p.clone(), fingerprint(&p))).collect()
}

/// The manifest and every shader the effect reads, and the RenderMonkey workspace it was
/// imported from.
fn watched(effect: &Effect) -> Vec<PathBuf> {
    let mut files = vec![effect.source.clone()];
    if let Some((rfx, _)) = effect.origin.as_deref().and_then(crate::effect::rfx::split_arg) {
        files.push(rfx);
    }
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
    /// Loads the technique in `dir` (or a RenderMonkey workspace, `file.rfx[:Effect]`,
    /// followed through its imported folder and the workspace itself) and prepares it.
    pub fn open(
        renderer: &mut Renderer,
        dir: &Path,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
    ) -> Result<LiveEffect, RenderError> {
        LiveEffect::open_mode(renderer, dir, material, mesh, values, OutputMode::Color)
    }

    /// [`LiveEffect::open`] in an output mode.
    pub fn open_mode(
        renderer: &mut Renderer,
        dir: &Path,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
        mode: OutputMode,
    ) -> Result<LiveEffect, RenderError> {
        let effect = catalog::find(Path::new(""), &dir.to_string_lossy())?;
        let prepared = renderer.prepare_mode(&effect, material, mesh, values, mode)?;
        let seen = seen(&effect);
        let watch = Watch::new(&seen.iter().map(|(p, _)| p.clone()).collect::<Vec<_>>(), None);
        Ok(LiveEffect { dir: effect.dir(), seen, prepared, error: None, watch, wake: None })
    }

    /// The effect last loaded without error.
    pub fn effect(&self) -> &Effect {
        self.prepared.effect()
    }

    /// The technique folder being followed.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Every file being followed: the manifest and the shaders.
    pub fn files(&self) -> impl Iterator<Item = &Path> {
        self.seen.iter().map(|(p, _)| p.as_path())
    }

    /// Prepares the current effect again in another output mode (the files are not read).
    pub fn set_mode(
        &mut self,
        renderer: &mut Renderer,
        material: &Material,
        mesh: &Mesh,
        values: &Values,
        mode: OutputMode,
    ) -> Result<(), RenderError> {
        if mode != self.prepared.mode() {
            let effect = self.effect().clone();
            self.prepared = renderer.prepare_mode(&effect, material, mesh, values, mode)?;
        }
        Ok(())
    }

    /// Calls `wake` (from notify's thread) whenever a followed file changes.
    pub fn on_change(&mut self, wake: Wake) {
        self.wake = Some(wake);
        self.rewatch();
    }

    /// Watches the files in `seen` (after a reload changed them).
    fn rewatch(&mut self) {
        let files: Vec<PathBuf> = self.seen.iter().map(|(p, _)| p.clone()).collect();
        self.watch = Watch::new(&files, self.wake.clone());
    }

    /// Why notify could not watch the files (then they are read on every poll), if it could not.
    pub fn watch_error(&self) -> Option<&str> {
        self.watch.error.as_deref()
    }

    /// Whether a followed file was reported changed and now differs from when it was last
    /// read. Without an event from notify this reads nothing.
    pub fn changed(&self) -> bool {
        self.watch.dirty() && self.differs()
    }

    /// Whether a followed file's contents differ from those last read.
    fn differs(&self) -> bool {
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
        if !self.watch.dirty() {
            return None;
        }
        // Cleared before the files are read: a save while they are read marks it again.
        self.watch.clear();
        if !self.differs() {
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
        // An imported workspace is imported again (its folder is keyed by its contents).
        let spec = self.effect().origin.clone().unwrap_or_else(|| self.dir.to_string_lossy().into_owned());
        let attempt = catalog::find(Path::new(""), &spec).map_err(RenderError::from).and_then(|effect| {
            let values = LiveEffect::keep_values(&effect, values);
            renderer.prepare_mode(&effect, material, mesh, &values, self.prepared.mode())
        });
        match attempt {
            Ok(prepared) => {
                let before: Vec<PathBuf> = self.files().map(Path::to_owned).collect();
                self.dir = prepared.effect().dir();
                self.seen = seen(prepared.effect());
                self.prepared = prepared;
                self.error = None;
                // A manifest that now names other shaders: follow those.
                if self.files().ne(before.iter().map(PathBuf::as_path)) {
                    self.rewatch();
                }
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
