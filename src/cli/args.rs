//! The options `render`, `show` and `compare` share, and what they resolve to.

use crate::assets::{self, Material, Mesh};
use crate::effect::catalog::glsl_dir;
use crate::effect::{catalog, Effect};
use crate::offscreen;
use crate::render::{OutputMode, Scene, Values, View, DEFAULT_LIGHT};
use anyhow::{anyhow, bail, Result};
use std::path::PathBuf;

use super::*;

#[derive(clap::Args)]
pub(super) struct CompareArgs {
    /// Technique of picture A; given twice, the second is picture B's (once: B is A again,
    /// with --set-b).
    #[arg(short = 't', long = "technique", required = true)]
    pub(super) techniques: Vec<String>,
    /// Set a variable of A: --set-a name=value (repeatable).
    #[arg(long = "set-a", value_name = "NAME=VALUE")]
    pub(super) set_a: Vec<String>,
    /// Set a variable of B: --set-b name=value (repeatable).
    #[arg(long = "set-b", value_name = "NAME=VALUE")]
    pub(super) set_b: Vec<String>,
    /// Material and model default to A's.
    #[command(flatten)]
    pub(super) scene: SceneArgs,
    /// Edge of each picture in pixels.
    #[arg(long, default_value_t = 256)]
    pub(super) size: u32,
    /// The PNG to write.
    #[arg(short = 'o', long = "out", default_value = "compare.png")]
    pub(super) out: PathBuf,
}

#[derive(clap::Args)]
pub(super) struct RenderArgs {
    #[command(flatten)]
    pub(super) shot: ShotArgs,
    /// What to write (`relieflab list` shows the output modes).
    #[arg(long = "output", value_enum, default_value_t = OutputMode::Color, value_name = "MODE")]
    pub(super) mode: OutputMode,
    /// The file to write [default: out.png, or out.exr for --output hit].
    #[arg(short = 'o', long = "out")]
    pub(super) out: Option<PathBuf>,
}

#[derive(clap::Args)]
pub(super) struct ShowArgs {
    #[command(flatten)]
    pub(super) shot: ShotArgs,
    /// Close after this many frames (0: when the window is closed).
    #[arg(long, default_value_t = 0)]
    pub(super) frames: u32,
    /// Save the last frame's 3D view as a PNG (with --frames): what an offscreen render of
    /// the same camera gives.
    #[arg(long)]
    pub(super) screenshot: Option<PathBuf>,
    /// Save the last frame's whole window, panel included, as a PNG (with --frames).
    #[arg(long)]
    pub(super) window_screenshot: Option<PathBuf>,
    /// Open in split view with this technique as B (the same as A for two parameter sets).
    #[arg(long, value_name = "TECHNIQUE")]
    pub(super) split: Option<String>,
    /// What the 3D view shows (an output mode: `relieflab list` shows them).
    #[arg(long, value_enum, default_value_t = OutputMode::Color, value_name = "MODE")]
    pub(super) debug: OutputMode,
    /// Run the commands in FILE (one per line: frames, set, debug, split, screenshot,
    /// wait, ...; see `src/viewer/script.rs`), then close.
    #[arg(long, value_name = "FILE")]
    pub(super) script: Option<PathBuf>,
}

/// Where and how to look, shared by `render`, `show` and `compare`.
#[derive(clap::Args, Clone)]
pub(super) struct SceneArgs {
    /// Built-in material name or a folder with color.png and height.png [default: the technique's].
    #[arg(short, long)]
    pub(super) material: Option<String>,
    /// Built-in model name or an OBJ file [default: the technique's].
    #[arg(long)]
    pub(super) model: Option<String>,
    /// View preset: front (0°), oblique (45°), grazing (80°) [default: oblique, turned to
    /// the technique's [camera] direction when it has one].
    #[arg(long, value_enum)]
    pub(super) view: Option<View>,
    /// Camera yaw about Y in degrees (overrides the preset's).
    #[arg(long, value_parser = finite, allow_negative_numbers = true)]
    pub(super) yaw: Option<f32>,
    /// Camera pitch over the surface in degrees, -90 to 90 (overrides the preset's).
    #[arg(long, value_parser = finite, allow_negative_numbers = true)]
    pub(super) pitch: Option<f32>,
    /// Camera distance from the target (positive).
    #[arg(long, value_parser = finite, allow_negative_numbers = true)]
    pub(super) distance: Option<f32>,
    /// The clock (Time0_X) in seconds, for animated techniques (parallax_scroll) [default:
    /// 0; in the window the clock runs unless this is given].
    #[arg(long, value_name = "SECONDS")]
    pub(super) time: Option<f32>,
    /// Light position x,y,z in world space, e.g. --light -3,1,2 (left) or 3,1,2 (right).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) light: Option<String>,
}

/// What to draw, shared by `render` and `show`.
#[derive(clap::Args)]
pub(super) struct ShotArgs {
    /// Technique id (a folder under glsl/).
    #[arg(short, long)]
    pub(super) technique: String,
    #[command(flatten)]
    pub(super) scene: SceneArgs,
    /// Set a variable: --set name=value (repeatable); vectors as 0.1,0.2,0.3.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub(super) set: Vec<String>,
    /// Picture (window) edge in pixels.
    #[arg(long, default_value_t = 512)]
    pub(super) size: u32,
}

/// Everything a picture needs, resolved from the arguments.
pub(super) struct Resolved {
    pub(super) effect: Effect,
    pub(super) material: Material,
    pub(super) model: Mesh,
    pub(super) scene: Scene,
    pub(super) values: Values,
}

pub(super) fn resolve(args: &ShotArgs) -> Result<Resolved> {
    let effect = catalog::find(&glsl_dir()?, &args.technique)?;
    for w in &effect.warnings {
        warn(w);
    }
    let view = args.scene.view.unwrap_or(View::Oblique);
    if !(16..=8192).contains(&args.size) {
        bail!("--size must be between 16 and 8192, got {}", args.size);
    }
    let mut values = Values::new();
    for assignment in &args.set {
        let (name, value) =
            effect.parse_assignment(assignment).map_err(|e| anyhow!("--set {assignment}: {e}"))?;
        values.insert(name, value);
    }
    let light =
        args.scene.light.as_deref().map(|l| parse_vec3("--light", l)).transpose()?.unwrap_or(DEFAULT_LIGHT);
    // The command line's paths start in the working folder; the manifest's defaults in the
    // technique's folder, and their errors name the manifest.
    let material = match &args.scene.material {
        Some(m) => Material::resolve(m).map_err(|e| anyhow!("--material: {e}"))?,
        None => Material::resolve_in(&effect.material, &effect.dir())
            .map_err(|e| offscreen::default_error(&effect, "material", e))?,
    };
    let model = match &args.scene.model {
        Some(m) => assets::resolve_model(m).map_err(|e| anyhow!("--model: {e}"))?,
        None => assets::resolve_model_in(&effect.model, &effect.dir())
            .map_err(|e| offscreen::default_error(&effect, "model", e))?,
    };
    let mut camera = view.framing(&model);
    if let (None, Some([yaw, pitch])) = (&args.scene.view, effect.camera) {
        camera.yaw = yaw;
        camera.pitch = pitch;
    }
    if let Some(yaw) = args.scene.yaw {
        camera.yaw = yaw;
    }
    if let Some(pitch) = args.scene.pitch {
        if !(-90.0..=90.0).contains(&pitch) {
            bail!("--pitch must be between -90 and 90 degrees, got {pitch}");
        }
        camera.pitch = pitch;
    }
    if let Some(distance) = args.scene.distance {
        if !(distance > 0.0 && distance <= 1000.0) {
            bail!("--distance must be positive (at most 1000), got {distance}");
        }
        camera.distance = distance;
    }
    for w in material.warnings.iter().chain(&model.warnings) {
        warn(w);
    }
    let time = args.scene.time.unwrap_or(0.0);
    if !(time.is_finite() && time.abs() <= 1e6) {
        bail!("--time must be a number of seconds (at most 10^6), got {time}");
    }
    let scene = Scene { camera, light, time, ..Scene::default() };
    Ok(Resolved { effect, material, model, scene, values })
}
