//! The bakers: maps derived from a material's height field, one unit each. A baker has a
//! name (what a manifest's `map = "…"` and `relieflab bake <name>` say), parameters with
//! defaults and ranges, an output texel format and a stated encoding; the renderer caches
//! what it bakes by input and parameters. Adding a baker is adding a file here and a line
//! to [`BAKERS`].

pub mod cache;
pub mod cells;
pub mod cone;
mod cone_distance;
pub mod dual_depth;
pub mod normal;
pub mod relaxed_cone;

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use image::RgbaImage;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::HeightMap;

/// A baker's parameter: its name (as a manifest key and `--set name=value`), default,
/// range and meaning.
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    pub name: &'static str,
    pub default: f32,
    pub min: f32,
    pub max: f32,
    pub doc: &'static str,
}

/// The texels a baker produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TexelFormat {
    Rgba8,
}

/// A baked map.
#[derive(Debug, Clone, PartialEq)]
pub enum Baked {
    Rgba8(RgbaImage),
}

impl Baked {
    /// As an 8-bit RGBA image (what PNG output and the GL upload take today).
    pub fn into_rgba8(self) -> RgbaImage {
        match self {
            Baked::Rgba8(img) => img,
        }
    }
}

/// One baker.
pub trait Baker: Sync {
    fn name(&self) -> &'static str;
    /// One line: what the map is, with the thesis section.
    fn summary(&self) -> &'static str;
    /// What each channel holds.
    fn encoding(&self) -> &'static str;
    fn params(&self) -> &'static [ParamSpec];
    fn format(&self) -> TexelFormat;
    /// Raised whenever the baker's output changes, so cached maps from before are not used.
    fn version(&self) -> u32 {
        1
    }
    /// Whether its maps go to the bake cache on disk: yes unless baking is about as quick as
    /// reading the entry back.
    fn cached_on_disk(&self) -> bool {
        true
    }
    /// Bakes `height` with `params` (one value per [`Baker::params`], in order, checked),
    /// reporting rows done to `progress`.
    fn bake(&self, height: &HeightMap, params: &[f32], progress: &Progress) -> Baked;
    /// Whether it also bakes a model (a manifest's `model = "…"`, `relieflab bake NAME x.obj`).
    fn reads_models(&self) -> bool {
        false
    }
    /// Bakes `mesh`: None for bakers that read height maps only.
    fn bake_model(
        &self,
        _mesh: &crate::assets::Mesh,
        _params: &[f32],
        _progress: &Progress,
    ) -> Option<Baked> {
        None
    }
}

/// A progress bar on stderr for a bake, drawn only once the bake has taken a second (and
/// only on a terminal: indicatif stays quiet otherwise).
pub struct Progress {
    bar: Option<ProgressBar>,
    start: Instant,
    shown: AtomicBool,
}

impl Progress {
    /// A bar labelled `label`, e.g. "baking cone for bricks".
    pub fn new(label: &str) -> Progress {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:30}] {percent}% ({eta} left)") {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(label.to_owned());
        Progress { bar: Some(bar), start: Instant::now(), shown: AtomicBool::new(false) }
    }

    /// No bar (tests, benchmarks).
    pub fn quiet() -> Progress {
        Progress { bar: None, start: Instant::now(), shown: AtomicBool::new(false) }
    }

    /// The bake has `total` steps.
    pub fn start(&self, total: u64) {
        if let Some(bar) = &self.bar {
            bar.set_length(total);
        }
    }

    /// `n` more steps done.
    pub fn advance(&self, n: u64) {
        let Some(bar) = &self.bar else { return };
        bar.inc(n);
        if self.start.elapsed() > Duration::from_secs(1) && !self.shown.swap(true, Ordering::Relaxed) {
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Every baker relieflab has.
pub static BAKERS: &[&dyn Baker] =
    &[&normal::Normal, &cone::Cone, &relaxed_cone::RelaxedCone, &dual_depth::DualDepth];

pub fn find(name: &str) -> Option<&'static dyn Baker> {
    BAKERS.iter().copied().find(|b| b.name() == name)
}

pub fn names() -> Vec<&'static str> {
    BAKERS.iter().map(|b| b.name()).collect()
}

/// Values for `baker`'s parameters from `given` (name → value; the rest take their
/// defaults), each finite and in range, or an error naming the parameter.
pub fn resolve_params(baker: &dyn Baker, given: &[(String, f32)]) -> Result<Vec<f32>, String> {
    for (name, _) in given {
        if !baker.params().iter().any(|p| p.name == name) {
            let known: Vec<&str> = baker.params().iter().map(|p| p.name).collect();
            return Err(format!(
                "baker `{}` has no parameter `{name}`; its parameters are: {}",
                baker.name(),
                if known.is_empty() { "none".to_owned() } else { known.join(", ") }
            ));
        }
    }
    baker
        .params()
        .iter()
        .map(|p| {
            let v = given.iter().rev().find(|(n, _)| n == p.name).map_or(p.default, |(_, v)| *v);
            if v.is_finite() && (p.min..=p.max).contains(&v) {
                Ok(v)
            } else {
                Err(format!("{} must be in [{}, {}], got {v}", p.name, p.min, p.max))
            }
        })
        .collect()
}
