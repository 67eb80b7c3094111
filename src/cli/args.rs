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
    /// The techniques of panels A, B, C, D (one to four); one technique alone is compared
    /// with itself under --set-b (… --set-d).
    #[arg(short = 't', long = "technique", required = true)]
    pub(super) techniques: Vec<String>,
    /// Set a variable of panel A: --set-a name=value (repeatable).
    #[arg(long = "set-a", value_name = "NAME=VALUE")]
    pub(super) set_a: Vec<String>,
    /// Set a variable of panel B.
    #[arg(long = "set-b", value_name = "NAME=VALUE")]
    pub(super) set_b: Vec<String>,
    /// Set a variable of panel C.
    #[arg(long = "set-c", value_name = "NAME=VALUE")]
    pub(super) set_c: Vec<String>,
    /// Set a variable of panel D.
    #[arg(long = "set-d", value_name = "NAME=VALUE")]
    pub(super) set_d: Vec<String>,
    /// What every panel shows (an output mode; debug outputs share one colour scale).
    #[arg(long = "output", value_enum, default_value_t = OutputMode::Color, value_name = "MODE")]
    pub(super) output: OutputMode,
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
    /// An animated GIF of N frames once around the model (yaw 0–360°), for a slide that
    /// moves: -o orbit.gif.
    #[arg(long, value_name = "N")]
    pub(super) orbit: Option<u32>,
    /// An animated GIF of N frames with a variable swept from A to B: --sweep
    /// depth_scale=0..0.1:12 -o sweep.gif.
    #[arg(long, value_name = "VAR=A..B:N")]
    pub(super) sweep: Option<String>,
    /// The file to write [default: out.png, or out.exr for --output hit].
    #[arg(short = 'o', long = "out")]
    pub(super) out: Option<PathBuf>,
}

#[derive(clap::Args)]
pub(super) struct InspectArgs {
    #[command(flatten)]
    pub(super) shot: ShotArgs,
    /// The pixel, x from the left and y from the top of the picture (its size --size).
    #[arg(long, value_name = "X,Y")]
    pub(super) pixel: String,
    /// Another technique whose fetches go on the same plot (same scene and pixel),
    /// repeatable (up to three).
    #[arg(long = "with", value_name = "TECHNIQUE")]
    pub(super) with: Vec<String>,
    /// The plot to write.
    #[arg(short = 'o', long = "out", default_value = "ray.png")]
    pub(super) out: PathBuf,
    /// Also write the fetches as CSV: index,kind,u,v,ray_depth,map_depth.
    #[arg(long, value_name = "FILE")]
    pub(super) csv: Option<PathBuf>,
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
    /// Open side by side with this technique as B (the same as A for two parameter sets);
    /// given again, C and D in a 2 × 2 grid (at most three times).
    #[arg(long, value_name = "TECHNIQUE")]
    pub(super) split: Vec<String>,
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
    /// View: its angle from the surface's normal, 0, 45, 70 or 80 (or its name: front,
    /// oblique, steep, grazing) [default: 45, turned to the technique's [camera] direction
    /// when it has one]. Every view frames the model to fill the picture.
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
    #[arg(long, value_name = "SECONDS", value_parser = finite, allow_negative_numbers = true)]
    pub(super) time: Option<f32>,
    /// Light position x,y,z in world space, e.g. --light -3,1,2 (left) or 3,1,2 (right).
    #[arg(long, allow_hyphen_values = true)]
    pub(super) light: Option<String>,
}

/// What to draw, shared by `render` and `show`.
#[derive(clap::Args)]
pub(super) struct ShotArgs {
    /// Technique id (a folder under glsl/), a technique folder, or `file.rfx[:Effect]`
    /// [default: the catalog's first, texture mapping].
    #[arg(short, long)]
    pub(super) technique: Option<String>,
    #[command(flatten)]
    pub(super) scene: SceneArgs,
    /// Set a variable: --set name=value (repeatable); vectors as 0.1,0.2,0.3.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub(super) set: Vec<String>,
    /// The picture's longer side in pixels [default: 512]; for `show`, the window's width
    /// (as a square) [default: 1280×720, or the screen's size when smaller].
    #[arg(long)]
    pub(super) size: Option<u32>,
    /// The picture's width / height: `1`, `16:9`, `1.5`, or `auto` (the shape the model
    /// fills best from the view: a teapot is wide, a plane square) [default: auto].
    #[arg(long, default_value = "auto")]
    pub(super) aspect: String,
}

/// The picture size of `render`: the longer side `size`, the shape `aspect` (`auto`: the
/// model's best from the camera's direction).
pub(super) fn picture_size(
    size: u32,
    aspect: &str,
    camera: &crate::render::Camera,
    model: &Mesh,
) -> Result<(u32, u32)> {
    let a = match aspect.trim() {
        "auto" => camera.natural_aspect(model),
        text => {
            let parsed = match text.split_once(':') {
                Some((w, h)) => crate::number::parse(w).and_then(|w| crate::number::parse(h).map(|h| w / h)),
                None => crate::number::parse(text),
            };
            match parsed {
                Ok(a) if a.is_finite() && (0.1..=10.0).contains(&a) => a,
                _ => bail!("--aspect {text}: a width / height from 0.1 to 10 (`1`, `16:9`, `1.5`) or `auto`"),
            }
        }
    };
    let (w, h) = if a >= 1.0 { (size as f32, size as f32 / a) } else { (size as f32 * a, size as f32) };
    Ok(((w.round() as u32).max(16), (h.round() as u32).max(16)))
}

/// Everything a picture needs, resolved from the arguments.
pub(super) struct Resolved {
    pub(super) effect: Effect,
    pub(super) material: Material,
    pub(super) model: Mesh,
    pub(super) scene: Scene,
    pub(super) values: Values,
    /// The picture's width and height (`render`).
    pub(super) size: (u32, u32),
}

pub(super) fn resolve(args: &ShotArgs) -> Result<Resolved> {
    let effect = match &args.technique {
        Some(t) => catalog::find(&glsl_dir()?, t)?,
        None => catalog::catalog(&glsl_dir()?)?.effects.into_iter().next().ok_or_else(|| {
            anyhow!("no technique under {} loads", glsl_dir().unwrap_or_default().display())
        })?,
    };
    for w in &effect.warnings {
        warn(w);
    }
    let view = args.scene.view.unwrap_or(View::Oblique);
    let size = args.size.unwrap_or(512);
    if !(16..=8192).contains(&size) {
        bail!("--size must be between 16 and 8192, got {size}");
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
    // The technique's default model at the steep and grazing views is its steep model
    // (the plane's: the wall).
    let model = match &args.scene.model {
        Some(m) => assets::resolve_model(m).map_err(|e| anyhow!("--model: {e}"))?,
        None => assets::resolve_model_in(view.model_for(&effect, &effect.model), &effect.dir())
            .map_err(|e| offscreen::default_error(&effect, "model", e))?,
    };
    // The direction first (the view, the technique's own, the options), then the framing
    // for it.
    let mut camera = view.camera();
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
    let picture = picture_size(size, &args.aspect, &camera, &model)?;
    let mut camera = camera.fit(&model, picture.0 as f32 / picture.1 as f32);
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
    Ok(Resolved { effect, material, model, scene, values, size: picture })
}
