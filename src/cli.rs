//! The command line: `relieflab` (the main job), `list`, `render`, `sheet`, `media`.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use glam::Vec3;

use crate::assets::{self, material, procedural, shapes, Material, Mesh};
use crate::effect::{manifest, Effect, Param, TextureSource, VariableKind};
use crate::gl;
use crate::offscreen::{self, glsl_dir, Shot};
use crate::render::{Camera, Renderer, Scene, Values, View, DEFAULT_LIGHT};
use crate::viewer;

#[derive(Parser)]
#[command(
    name = "relieflab",
    version,
    about = "Relief texture mapping techniques (Medić 2009) as GLSL 1.x shaders"
)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// List the techniques with their variables (defaults and ranges), materials and models.
    List,
    /// Render one picture offscreen.
    Render(RenderArgs),
    /// Show one technique in a window (drag to orbit, scroll to zoom, Esc to close).
    Show(ShowArgs),
    /// The main job: every technique from the three views into a folder, plus sheet.png.
    Sheet {
        #[arg(short, long, default_value = "out")]
        out: PathBuf,
        /// Edge of each picture in pixels.
        #[arg(long, default_value_t = 256)]
        size: u32,
    },
    /// Bake a material's normal map (eq. 4.1.1, packed by eq. 4.1.2, depth 1 - h in alpha).
    Bake {
        /// Built-in material name or a folder with height.png.
        #[arg(short, long)]
        material: String,
        /// Relief depth in texture units (the techniques' `depth_scale`).
        #[arg(long, default_value_t = 0.06)]
        depth_scale: f32,
        /// Output PNG (RGBA: normal in RGB, depth in alpha).
        #[arg(short, long, default_value = "normal.png")]
        output: PathBuf,
    },
    /// Regenerate the procedural materials and built-in models (or check them).
    Media {
        /// Compare instead of writing; fails when anything differs.
        #[arg(long)]
        check: bool,
        #[arg(long)]
        dir: Option<PathBuf>,
    },
}

#[derive(clap::Args)]
struct RenderArgs {
    #[command(flatten)]
    shot: ShotArgs,
    /// Output PNG.
    #[arg(short, long, default_value = "out.png")]
    output: PathBuf,
}

#[derive(clap::Args)]
struct ShowArgs {
    #[command(flatten)]
    shot: ShotArgs,
    /// Close after this many frames (0: when the window is closed).
    #[arg(long, default_value_t = 0)]
    frames: u32,
    /// Save the last frame as a PNG (with --frames).
    #[arg(long)]
    screenshot: Option<PathBuf>,
}

/// What to draw, shared by `render` and `show`.
#[derive(clap::Args)]
struct ShotArgs {
    /// Technique id (a folder under glsl/).
    #[arg(short, long)]
    technique: String,
    /// Built-in material name or a folder with color.png and height.png [default: the technique's].
    #[arg(short, long)]
    material: Option<String>,
    /// Built-in model name or an OBJ file [default: the technique's].
    #[arg(long)]
    model: Option<String>,
    /// View preset: front (0°), oblique (45°), grazing (80°).
    #[arg(long, default_value = "oblique")]
    view: String,
    /// Camera yaw about Y in degrees (overrides the preset's).
    #[arg(long, allow_negative_numbers = true)]
    yaw: Option<f32>,
    /// Camera pitch over the surface in degrees (overrides the preset's).
    #[arg(long, allow_negative_numbers = true)]
    pitch: Option<f32>,
    /// Camera distance from the target.
    #[arg(long)]
    distance: Option<f32>,
    /// Light position x,y,z in world space, e.g. --light -3,1,2 (left) or 3,1,2 (right).
    #[arg(long, allow_hyphen_values = true)]
    light: Option<String>,
    /// Set a variable: --set name=value (repeatable); vectors as 0.1,0.2,0.3.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Picture (window) edge in pixels.
    #[arg(long, default_value_t = 512)]
    size: u32,
}

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        None => sheet(&PathBuf::from("out"), 256),
        Some(Command::Sheet { out, size }) => sheet(&out, size),
        Some(Command::List) => list(),
        Some(Command::Render(args)) => render(args),
        Some(Command::Show(args)) => show(args),
        Some(Command::Media { check, dir }) => media(check, dir),
        Some(Command::Bake { material, depth_scale, output }) => bake(&material, depth_scale, &output),
    }
}

fn sheet(out: &std::path::Path, size: u32) -> Result<()> {
    if !(16..=4096).contains(&size) {
        bail!("--size must be between 16 and 4096, got {size}");
    }
    let written = offscreen::main_job(out, size)?;
    for path in &written {
        println!("wrote {}", path.display());
    }
    println!("contact sheet: {}", written.last().map(|p| p.display().to_string()).unwrap_or_default());
    Ok(())
}

fn list() -> Result<()> {
    for effect in manifest::catalog(&glsl_dir())? {
        println!("{:<10} §{:<8} {}", effect.id, effect.section, effect.name);
        println!("           {}", effect.summary);
        println!("           paper: {}", effect.paper);
        println!("           default material {}, model {}", effect.material, effect.model);
        for v in &effect.variables {
            match &v.kind {
                VariableKind::Editable(e) => {
                    let range = match (&e.min, &e.max) {
                        (Some(lo), Some(hi)) => format!(" in [{lo}, {hi}]"),
                        (Some(lo), None) => format!(" ≥ {lo}"),
                        (None, Some(hi)) => format!(" ≤ {hi}"),
                        (None, None) => String::new(),
                    };
                    println!("    {:<22} {:<6} = {}{range}  {}", v.name, e.ty.name(), e.default, e.doc);
                }
                VariableKind::Predefined(s) => {
                    println!("    {:<22} {:<6}   (predefined: {})", v.name, "", s.name())
                }
            }
        }
        for pass in &effect.passes {
            for t in &pass.textures {
                let source = match &t.source {
                    TextureSource::Color => "material color.png".to_owned(),
                    TextureSource::Height => "material height.png".to_owned(),
                    TextureSource::NormalDepth { depth_scale: Param::Value(v) } => {
                        format!("normal map baked from height.png (depth_scale {v}), depth in alpha")
                    }
                    TextureSource::NormalDepth { depth_scale: Param::Variable(v) } => {
                        format!("normal map baked from height.png (depth_scale = `{v}`), depth in alpha")
                    }
                    TextureSource::File(path) => path.display().to_string(),
                };
                println!("    {:<22} {:<6}   unit {}: {source}", t.uniform, "tex", t.unit);
            }
        }
        println!();
    }
    println!("materials: {}", material::builtin_names().join(", "));
    println!("models:    {}", shapes::BUILTIN.join(", "));
    println!("views:     front (0°), oblique (45°), grazing (80°)");
    Ok(())
}

fn parse_vec3(text: &str) -> Result<Vec3> {
    let parts: Vec<f32> = text
        .split(',')
        .map(|p| p.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .with_context(|| format!("`{text}` is not x,y,z"))?;
    match parts.as_slice() {
        [x, y, z] => Ok(Vec3::new(*x, *y, *z)),
        _ => bail!("`{text}` is not x,y,z (three numbers)"),
    }
}

/// Everything a picture needs, resolved from the arguments.
struct Resolved {
    effect: Effect,
    material: Material,
    model: Mesh,
    scene: Scene,
    values: Values,
}

fn resolve(args: &ShotArgs) -> Result<Resolved> {
    let effect = manifest::find(&glsl_dir(), &args.technique)?;
    let Some(view) = View::parse(&args.view) else {
        bail!("unknown view `{}`; views are: front, oblique, grazing", args.view);
    };
    if !(16..=8192).contains(&args.size) {
        bail!("--size must be between 16 and 8192, got {}", args.size);
    }
    let mut values = Values::new();
    for assignment in &args.set {
        let (name, value) = effect.parse_assignment(assignment).map_err(anyhow::Error::msg)?;
        values.insert(name, value);
    }
    let mut camera: Camera = view.camera();
    if let Some(yaw) = args.yaw {
        camera.yaw = yaw;
    }
    if let Some(pitch) = args.pitch {
        camera.pitch = pitch;
    }
    if let Some(distance) = args.distance {
        if !(distance > 0.0 && distance.is_finite()) {
            bail!("--distance must be positive, got {distance}");
        }
        camera.distance = distance;
    }
    let light = args.light.as_deref().map(parse_vec3).transpose()?.unwrap_or(DEFAULT_LIGHT);
    let material = Material::resolve(args.material.as_deref().unwrap_or(&effect.material))?;
    let model = assets::resolve_model(args.model.as_deref().unwrap_or(&effect.model))?;
    let scene = Scene { camera, light, ..Scene::default() };
    Ok(Resolved { effect, material, model, scene, values })
}

fn render(args: RenderArgs) -> Result<()> {
    let r = resolve(&args.shot)?;
    let context = gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let size = args.shot.size;
    let shot = Shot {
        effect: &r.effect,
        material: &r.material,
        model: &r.model,
        scene: r.scene,
        values: r.values,
        size,
    };
    let image = offscreen::render(&mut renderer, &shot)?;
    assets::image_io::ensure_parent(&args.output)?;
    image.save(&args.output).with_context(|| format!("cannot write {}", args.output.display()))?;
    println!(
        "wrote {} ({} on {} / {}, {})",
        args.output.display(),
        r.effect.id,
        r.material.name,
        r.model.name,
        context.info
    );
    Ok(())
}

fn show(args: ShowArgs) -> Result<()> {
    let r = resolve(&args.shot)?;
    if args.screenshot.is_some() && args.frames == 0 {
        bail!("--screenshot needs --frames N (the frame to save)");
    }
    viewer::run(viewer::Show {
        effect: r.effect,
        material: r.material,
        mesh: r.model,
        scene: r.scene,
        values: r.values,
        size: args.shot.size,
        frames: args.frames,
        screenshot: args.screenshot,
    })
}

fn bake(material: &str, depth_scale: f32, output: &std::path::Path) -> Result<()> {
    if !(0.0..=10.0).contains(&depth_scale) {
        bail!("--depth-scale must be in [0, 10], got {depth_scale}");
    }
    let material = Material::resolve(material)?;
    let map = assets::bake::normal_depth_map(&material.height, depth_scale);
    assets::image_io::save_rgba(output, &map)?;
    println!("wrote {} (normal map of {}, depth_scale {depth_scale})", output.display(), material.name);
    Ok(())
}

fn media(check: bool, dir: Option<PathBuf>) -> Result<()> {
    let dir = dir.unwrap_or_else(assets::media_dir);
    if check {
        let problems = procedural::check_media(&dir);
        if problems.is_empty() {
            println!("{}: every material and model matches its generator", dir.display());
            return Ok(());
        }
        bail!("media differs from its generators:\n  {}", problems.join("\n  "));
    }
    for path in procedural::write_media(&dir)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
