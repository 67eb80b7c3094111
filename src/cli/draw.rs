//! `render`, `compare`, `show` and `sheet`: the commands that draw pictures.

use crate::effect::catalog;
use crate::effect::catalog::glsl_dir;
use crate::files::{Format, Output};
use crate::gl;
use crate::offscreen::{self, Shot};
use crate::render::{OutputMode, Renderer, Values};
use crate::viewer;
use anyhow::{anyhow, bail, Result};
use std::path::PathBuf;

use super::*;

pub(super) fn render(args: RenderArgs) -> Result<()> {
    let mode = args.mode;
    let format = mode.file_format();
    let default = PathBuf::from(format!("out.{}", format.extension()));
    let output = Output::check(args.out.as_ref().unwrap_or(&default), &[format])?;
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
    match (mode, format) {
        (OutputMode::Color, _) => output.write_png(&offscreen::render(&mut renderer, &shot)?)?,
        (_, Format::Exr) => {
            let hit = offscreen::render_float(&mut renderer, &shot, mode)?;
            output.write_exr(hit.width, hit.height, &hit.data)?;
        }
        _ => {
            let image = offscreen::render_float(&mut renderer, &shot, mode)?;
            let title = format!("{}: {} per pixel", r.effect.id, mode.quantity());
            output.write_png(&crate::picture::picture(mode, &image, &title))?;
        }
    }
    println!(
        "wrote {} ({} {} on {} / {}, {})",
        output.path().display(),
        mode.name(),
        r.effect.id,
        r.material.name,
        r.model.name,
        context.info
    );
    Ok(())
}

pub(super) fn compare(args: CompareArgs) -> Result<()> {
    let (a_id, b_id) = match args.techniques.as_slice() {
        [a] => (a.clone(), a.clone()),
        [a, b] => (a.clone(), b.clone()),
        more => bail!("compare takes one or two --technique, got {}", more.len()),
    };
    let output = Output::check(&args.out, &[Format::Png])?;
    let shot_args =
        ShotArgs { technique: a_id, scene: args.scene.clone(), set: args.set_a.clone(), size: args.size };
    let a = resolve(&shot_args)?;
    // B sees A's scene: the same material, model, camera and light.
    let b_effect = catalog::find(&glsl_dir()?, &b_id)?;
    let mut b_values = Values::new();
    for assignment in &args.set_b {
        let (name, value) =
            b_effect.parse_assignment(assignment).map_err(|e| anyhow!("--set-b {assignment}: {e}"))?;
        b_values.insert(name, value);
    }
    let context = gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let size = args.size;
    let shot = |effect, values| Shot {
        effect,
        material: &a.material,
        model: &a.model,
        scene: a.scene,
        values,
        size,
    };
    let picture_a = offscreen::render(&mut renderer, &shot(&a.effect, a.values.clone()))?;
    let picture_b = offscreen::render(&mut renderer, &shot(&b_effect, b_values))?;
    let (stats, error) = crate::golden::flip(&picture_a, &picture_b);
    let error = image::DynamicImage::ImageRgb8(error).to_rgba8();
    let label = |id: &str, set: &[String]| {
        if set.is_empty() {
            id.to_owned()
        } else {
            format!("{id} {}", set.join(" "))
        }
    };
    let (la, lb) = (
        format!("A: {}", label(&a.effect.id, &args.set_a)),
        format!("B: {}", label(&b_effect.id, &args.set_b)),
    );
    let flip_line = format!("FLIP mean {:.4}, p99 {:.4} (0 = identical)", stats.mean, stats.p99);
    let caption = vec![
        la.clone(),
        lb.clone(),
        format!(
            "{} / {}, {} view, {size}x{size}; {flip_line}",
            a.material.name,
            a.model.name,
            args.scene.view.unwrap_or(crate::render::View::Oblique).name()
        ),
    ];
    let panels = [(la, picture_a), (lb, picture_b), ("FLIP error A vs B".to_owned(), error)];
    output.write_png(&crate::picture::figure_panel("relieflab compare", &panels, &caption))?;
    println!("{flip_line}");
    println!("wrote {}", output.path().display());
    Ok(())
}

pub(super) fn show(args: ShowArgs) -> Result<()> {
    if (args.screenshot.is_some() || args.window_screenshot.is_some()) && args.frames == 0 {
        bail!("--screenshot and --window-screenshot need --frames N (the frame to save)");
    }
    if args.script.is_some() && args.frames > 0 {
        bail!("--script and --frames both say when to close; use `frames N` in the script");
    }
    let debug = args.debug;
    let script = args.script.as_deref().map(viewer::script::load).transpose()?;
    let screenshot = args.screenshot.as_deref().map(|p| Output::check(p, &[Format::Png])).transpose()?;
    let window_screenshot =
        args.window_screenshot.as_deref().map(|p| Output::check(p, &[Format::Png])).transpose()?;
    let r = resolve(&args.shot)?;
    if !r.scene.sees(&r.model, 1.0) {
        warn(&offscreen::unseen(&r.model));
    }
    let split = match args.split.as_deref() {
        Some(t) => Some(catalog::find(&glsl_dir()?, t).map_err(|e| anyhow!("--split: {e}"))?.dir()),
        None => None,
    };
    viewer::run(viewer::Show {
        effect: r.effect,
        material: r.material,
        mesh: r.model,
        scene: r.scene,
        values: r.values,
        size: args.shot.size,
        frames: args.frames,
        screenshot,
        window_screenshot,
        split,
        debug,
        script,
        clock: args.shot.scene.time.is_none(),
    })
}

pub(super) fn sheet(out: &std::path::Path, size: u32) -> Result<()> {
    if !(16..=4096).contains(&size) {
        bail!("--size must be between 16 and 4096, got {size}");
    }
    let report = offscreen::main_job(out, size)?;
    for path in &report.written {
        println!("wrote {}", path.display());
    }
    for w in &report.warnings {
        warn(w);
    }
    let sheet = out.join("sheet.png");
    if report.written.contains(&sheet) {
        println!("contact sheet: {}", sheet.display());
    }
    if !report.failures.is_empty() {
        for f in &report.failures {
            eprintln!("failed: {f}");
        }
        bail!(
            "{} technique(s) failed (listed above); {}",
            report.failures.len(),
            match report.rendered.len() {
                0 => "nothing was written".to_owned(),
                n => format!("the sheet shows the {n} that rendered: {}", report.rendered.join(", ")),
            }
        );
    }
    Ok(())
}
