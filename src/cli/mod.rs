//! The command line: `relieflab` (the main job), `list`, `render`, `sheet`, `media`.

mod args;
mod bake;
mod draw;
mod list;
mod progress;
mod rfx;

use args::*;
use bake::{bake, media};
use draw::{compare, render, sheet, show};
use list::{list, ListArgs};
pub use progress::install_progress_bars;
use rfx::{export, import};

use anyhow::{anyhow, bail, Result};
use clap::{Parser, Subcommand};
use glam::Vec3;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "relieflab",
    version,
    about = "Relief texture mapping techniques (Medić 2009) as GLSL 1.x shaders",
    // A later option wins over an earlier one, as in most tools (`--size 64 ... --size 128`).
    args_override_self = true
)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

/// The names `relieflab figure` takes: each of [`crate::figures::FIGURES`], and `all`.
fn figure_names() -> clap::builder::PossibleValuesParser {
    let names = crate::figures::FIGURES.iter().map(|(name, _)| *name).chain(["all"]);
    clap::builder::PossibleValuesParser::new(names)
}

/// What `relieflab bench` measures.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Suite {
    /// Every technique against the exact ground truth: Table 1 as numbers.
    Techniques,
    /// The cone bakers, fast against brute force.
    Bake,
}

#[derive(Subcommand)]
enum Command {
    /// List the techniques with their variables (defaults and ranges), and every other
    /// registry: materials, models, bakers, texture sources, output modes, views, figures.
    List(ListArgs),
    /// Render one picture offscreen.
    Render(RenderArgs),
    /// Show one technique in a window (drag to orbit, scroll to zoom, Esc to close).
    Show(ShowArgs),
    /// Two techniques (or one with two parameter sets) in the same scene, side by side with
    /// their FLIP error map, as one PNG; prints the FLIP mean and 99th percentile.
    Compare(CompareArgs),
    /// The main job: every technique from the three views into a folder, plus sheet.png.
    Sheet {
        #[arg(short, long, default_value = "out")]
        out: PathBuf,
        /// Edge of each picture in pixels.
        #[arg(long, default_value_t = 256)]
        size: u32,
    },
    /// Run a baker on a height field: `normal` is the thesis's relief texture (eq. 4.1.1,
    /// packed by eq. 4.1.2, depth 1 - h in alpha).
    Bake {
        /// The baker (`relieflab list bakers` shows them with their parameters).
        #[arg(value_parser = clap::builder::PossibleValuesParser::new(crate::assets::bakers::names()))]
        baker: String,
        /// A height-map image, a built-in material's name, or a material folder.
        input: String,
        /// Set a parameter: --set depth_scale=0.1 (repeatable).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// The PNG to write [default: <baker>.png] (also --output).
        #[arg(short = 'o', long = "out", visible_alias = "output")]
        out: Option<PathBuf>,
    },
    /// Draw one of the thesis's figures, relieflab's own, or all of them as labelled PNG panels.
    Figure {
        /// A figure (`relieflab list figures` says what each shows), or `all`.
        #[arg(value_parser = figure_names())]
        which: String,
        /// Folder for figure_<n>.png.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Edge of each panel in pixels.
        #[arg(long, default_value_t = 320)]
        size: u32,
    },
    /// Measure every technique against the exact ground truth: Table 1 as numbers, with a
    /// CSV of every row, a chart of error against cost and hit-error heat-maps. `bench bake`
    /// times the cone bakers instead (fast against brute force).
    Bench {
        /// What to measure.
        #[arg(value_enum, default_value_t = Suite::Techniques)]
        suite: Suite,
        /// A short run: two materials at 128², three timed frames (bake: small sizes).
        #[arg(long)]
        quick: bool,
        /// The material `bench bake` resamples.
        #[arg(long, default_value = "emblem")]
        material: String,
        /// Folder for table1.md, bench.csv, chart.png and error_<technique>_80.png.
        #[arg(long, default_value = "out/bench")]
        out: PathBuf,
    },
    /// Import RenderMonkey workspaces (.rfx): one technique folder per OpenGL effect, under
    /// --out/<workspace>/<effect>/. With --render, each effect is also rendered (oblique
    /// view, time 0) and one line per effect says what became of it.
    Import {
        /// The .rfx files.
        #[arg(required = true)]
        workspaces: Vec<PathBuf>,
        #[arg(long, default_value = "imported")]
        out: PathBuf,
        /// Render each imported effect to --out/<workspace>/<effect>.png.
        #[arg(long)]
        render: bool,
        /// Fail unless at least this share of the OpenGL effects renders a picture that is
        /// not blank (with --render), e.g. 0.9.
        #[arg(long, value_name = "SHARE")]
        require: Option<f64>,
        /// Also write the results as a Markdown table (workspace, effect, result).
        #[arg(long, value_name = "FILE.md")]
        table: Option<PathBuf>,
    },
    /// Write a technique as a RenderMonkey 1.82 workspace (.rfx), its textures as PNG files
    /// beside it (the material's maps and bakes for --material), so the shaders can travel
    /// back to RenderMonkey; `relieflab import` reads it again.
    Export {
        #[arg(short = 't', long = "technique")]
        technique: String,
        /// Built-in material name or folder [default: the technique's].
        #[arg(short, long)]
        material: Option<String>,
        #[arg(short = 'o', long = "out", default_value = "out.rfx")]
        out: PathBuf,
        /// Replace the workspace and its textures when they exist already (by default a
        /// file already there stops the export before anything is written).
        #[arg(long)]
        force: bool,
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

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        None => sheet(&PathBuf::from("out"), 256),
        Some(Command::Sheet { out, size }) => sheet(&out, size),
        Some(Command::List(args)) => list(&args),
        Some(Command::Render(args)) => render(args),
        Some(Command::Show(args)) => show(args),
        Some(Command::Compare(args)) => compare(args),
        Some(Command::Media { check, dir }) => media(check, dir),
        Some(Command::Bench { suite, quick, out, material }) => {
            if suite == Suite::Bake {
                println!("{}", crate::bench::bake::run(&material, quick)?.1);
                return Ok(());
            }
            let (_, table) = crate::bench::run(&crate::bench::Options { quick, out: out.clone() })?;
            println!("{table}");
            println!("wrote {}/table1.md, bench.csv, chart.png and error_<technique>_80.png", out.display());
            Ok(())
        }
        Some(Command::Figure { which, out, size }) => {
            if !(16..=2048).contains(&size) {
                bail!("--size must be between 16 and 2048, got {size}");
            }
            for path in crate::figures::write(&which, &out, size)? {
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Some(Command::Bake { baker, input, set, out }) => bake(&baker, &input, &set, out),
        Some(Command::Export { technique, material, out, force }) => {
            export(&technique, material.as_deref(), &out, force)
        }
        Some(Command::Import { workspaces, out, render, require, table }) => {
            import(&workspaces, &out, render, require, table.as_deref())
        }
    }
}

/// The command line's number rule: [`crate::number::parse`] (finite, or an error that clap
/// prefixes with the option's name).
fn finite(text: &str) -> Result<f32, crate::number::NumberError> {
    crate::number::parse(text)
}

/// `x,y,z`, three finite numbers; `what` names the option in messages.
fn parse_vec3(what: &str, text: &str) -> Result<Vec3> {
    let parts = text
        .split(',')
        .map(crate::number::parse)
        .collect::<Result<Vec<f32>, _>>()
        .map_err(|e| anyhow!("{what} {text}: {e}; expected x,y,z"))?;
    match parts.as_slice() {
        [x, y, z] => Ok(Vec3::new(*x, *y, *z)),
        _ => bail!("{what} {text}: expected x,y,z (three numbers), found {}", parts.len()),
    }
}

/// Prints a warning on stderr.
fn warn(message: &str) {
    eprintln!("warning: {message}");
}

/// An error and its chain of causes, each said once: a cause whose text the message
/// already holds (a shader log wrapped by the effect that compiled it) adds nothing.
pub fn message(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let line = cause.to_string();
        if text.contains(line.trim()) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&line);
    }
    text
}
