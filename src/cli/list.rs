//! `list`: every technique, and each registry the program has, read from the registries
//! themselves (the techniques under `glsl/`, materials, models, bakers, texture sources,
//! output modes, views, figures).

use anyhow::Result;

use super::warn;
use crate::assets::{self, material, shapes};
use crate::effect::catalog::glsl_dir;
use crate::effect::{catalog, sources, VariableKind};
use crate::gl;
use crate::render::{OutputMode, Renderer, View};

/// What `relieflab list` shows.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(super) enum What {
    /// Everything.
    All,
    Techniques,
    Materials,
    Models,
    Bakers,
    Sources,
    Outputs,
    Views,
    Figures,
}

#[derive(clap::Args)]
pub(super) struct ListArgs {
    /// One registry only.
    #[arg(value_enum, default_value_t = What::All)]
    what: What,
    /// One entry a line, names only, for scripts (`outputs`: name, define, value).
    #[arg(long)]
    plain: bool,
}

pub(super) fn list(args: &ListArgs) -> Result<()> {
    let show = |w: What| args.what == What::All || args.what == w;
    if args.plain {
        return plain(args.what);
    }
    if show(What::Techniques) {
        techniques()?;
    }
    if show(What::Bakers) {
        bakers();
    }
    if show(What::Materials) {
        say!("materials: {}", material::builtin_names().join(", "));
    }
    if show(What::Models) {
        say!("models:    {}", shapes::BUILTIN.join(", "));
    }
    if show(What::Views) {
        let views: Vec<String> = View::ALL.iter().map(|v| format!("{} ({}°)", v.name(), v.pitch())).collect();
        say!("views:     {}", views.join(", "));
    }
    if show(What::Sources) {
        say!("texture sources ([textures.NAME] of a manifest):");
        for s in sources::SOURCES {
            say!("    {:<40} {}", s.spelling, s.doc);
        }
    }
    if show(What::Outputs) {
        say!("output modes (render --output, show --debug; the shader sees the define):");
        for m in OutputMode::ALL {
            say!("    {:<8} {:<24} {}", m.name(), m.define(), m.doc());
        }
    }
    if show(What::Figures) {
        say!("figures (relieflab figure NAME):");
        for (name, what) in crate::figures::FIGURES {
            say!("    {name:<8} {what}");
        }
    }
    Ok(())
}

/// Names only, one a line.
fn plain(what: What) -> Result<()> {
    let lines: Vec<String> = match what {
        What::All | What::Techniques => catalog::catalog(&glsl_dir()?)?.ids(),
        What::Materials => material::builtin_names().iter().map(|s| s.to_string()).collect(),
        What::Models => shapes::BUILTIN.iter().map(|s| s.to_string()).collect(),
        What::Bakers => assets::bakers::names().iter().map(|s| s.to_string()).collect(),
        What::Sources => sources::SOURCES.iter().map(|s| s.spelling.to_owned()).collect(),
        What::Outputs => {
            OutputMode::ALL.iter().map(|m| format!("{} {} {}", m.name(), m.define(), m.value())).collect()
        }
        What::Views => View::ALL.iter().map(|v| v.name().to_owned()).collect(),
        What::Figures => crate::figures::FIGURES.iter().map(|(n, _)| n.to_string()).collect(),
    };
    for line in lines {
        say!("{line}");
    }
    Ok(())
}

/// Every technique with its variables and textures; a broken one says why.
fn techniques() -> Result<()> {
    let catalog = catalog::catalog(&glsl_dir()?)?;
    // Compile the shaders too when OpenGL is there: a technique that does not compile is
    // as broken as one whose manifest does not load.
    let context = gl::headless();
    if let Err(e) = &context {
        warn(&format!("shaders not compiled ({e}); only the manifests were checked"));
    }
    let renderer = context.as_ref().ok().map(|c| Renderer::new(c.gl.clone()));
    for effect in &catalog.effects {
        if let Some(Err(e)) = renderer.as_ref().map(|r| r.check(effect)) {
            say!("{:<10} BROKEN: {e}", effect.id);
            say!();
            continue;
        }
        say!("{:<10} §{:<8} {}", effect.id, effect.section, effect.name);
        say!("           {}", effect.summary);
        say!("           paper: {}", effect.paper);
        say!("           default material {}, model {}", effect.material, effect.model);
        for v in &effect.variables {
            match &v.kind {
                VariableKind::Editable(e) => {
                    let range = match (&e.min, &e.max) {
                        (Some(lo), Some(hi)) => format!(" in [{lo}, {hi}]"),
                        (Some(lo), None) => format!(" ≥ {lo}"),
                        (None, Some(hi)) => format!(" ≤ {hi}"),
                        (None, None) => String::new(),
                    };
                    say!("    {:<22} {:<6} = {}{range}  {}", v.name, e.ty.name(), e.default, e.doc);
                }
                VariableKind::Predefined(s) => {
                    say!("    {:<22} {:<6}   (predefined: {})", v.name, "", s.name())
                }
                VariableKind::Array { ty, count, values, doc } => {
                    let set =
                        if values.is_some() { "set by the manifest" } else { "as the shader initialises it" };
                    say!("    {:<22} {:<6}   (array of {count}, {set})  {doc}", v.name, ty.name())
                }
            }
        }
        for pass in &effect.passes {
            for t in &pass.textures {
                let mut source = t.source.describe();
                if let crate::effect::TextureSource::Baked { baker, .. } = &t.source {
                    let summary = assets::bakers::find(baker).map(|b| b.summary()).unwrap_or("unknown baker");
                    source.push_str(&format!(": {summary}"));
                }
                say!("    {:<22} {:<6}   unit {}: {source}", t.uniform, "tex", t.unit);
            }
        }
        say!();
    }
    for broken in &catalog.broken {
        say!("{:<10} BROKEN: {}", broken.id, broken.error);
        say!();
    }
    Ok(())
}

fn bakers() {
    say!("bakers:");
    for b in assets::bakers::BAKERS {
        say!("    {:<22} {}", b.name(), b.summary());
        say!("    {:<22} {}", "", b.encoding());
        for p in b.params() {
            say!("    {:<22} {} = {} in [{}, {}]: {}", "", p.name, p.default, p.min, p.max, p.doc);
        }
    }
}
