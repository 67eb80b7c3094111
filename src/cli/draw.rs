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
    if args.orbit.is_some() || args.sweep.is_some() {
        return animation(args);
    }
    let mode = args.mode;
    let format = mode.file_format();
    let default = PathBuf::from(format!("out.{}", format.extension()));
    let output = Output::check(args.out.as_ref().unwrap_or(&default), &[format])?;
    let r = resolve(&args.shot)?;
    // What the picture costs before it is drawn: the target and its copy read back (16
    // bytes a pixel for the float outputs, 4 for the others).
    let per_pixel: u64 = if mode.is_float() { 16 } else { 4 };
    let bytes = r.size.0 as u64 * r.size.1 as u64 * per_pixel * 2;
    if bytes > MAX_PICTURE_BYTES {
        bail!(
            "a {}×{} {} picture would take {} MiB (at most {} MiB): give a smaller --size",
            r.size.0,
            r.size.1,
            mode.name(),
            bytes >> 20,
            MAX_PICTURE_BYTES >> 20
        );
    }
    if bytes > 256 << 20 {
        warn(&format!(
            "a {}×{} picture takes about {} MiB and a while to draw",
            r.size.0,
            r.size.1,
            bytes >> 20
        ));
    }
    let context = gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let shot = Shot {
        effect: &r.effect,
        material: &r.material,
        model: &r.model,
        scene: r.scene,
        values: r.values,
        size: r.size,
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

/// `relieflab compare`: two to four techniques (or one with several parameter sets) in a
/// row of labelled panels, one camera and light for all; in a debug output every panel on
/// one colour scale; two colour panels with their FLIP error map and its scale.
/// The most memory one `render` picture may take (its target and the copy read back).
const MAX_PICTURE_BYTES: u64 = 1 << 30;

/// `render --orbit N` or `--sweep VAR=A..B:N`: the frames as an animated GIF.
fn animation(args: RenderArgs) -> Result<()> {
    if args.orbit.is_some() && args.sweep.is_some() {
        bail!("--orbit and --sweep each make an animation: give one");
    }
    if args.mode != OutputMode::Color {
        bail!("--orbit and --sweep animate the picture (--output color)");
    }
    let output =
        Output::check(args.out.as_deref().unwrap_or(std::path::Path::new("out.gif")), &[Format::Gif])?;
    let r = resolve(&args.shot)?;
    if (r.size.0 as u64) * (r.size.1 as u64) > 1024 * 1024 {
        bail!(
            "an animation is at most 1024×1024 (--size): {}×{} would be a GIF of many megabytes",
            r.size.0,
            r.size.1
        );
    }
    let context = gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    // The frame count, and for a sweep the variable and its ends (None: an orbit).
    let (count, sweep): (u32, Option<(&str, f32, f32)>) = match (&args.orbit, &args.sweep) {
        (Some(n), _) => (*n, None),
        (_, Some(s)) => {
            let bad = || anyhow!("--sweep {s}: give VAR=A..B:N, e.g. depth_scale=0..0.1:12");
            let (var, range) = s.split_once('=').ok_or_else(bad)?;
            let (range, n) = range.rsplit_once(':').ok_or_else(bad)?;
            let (a, b) = range.split_once("..").ok_or_else(bad)?;
            let (a, b) =
                (crate::number::parse(a).map_err(|_| bad())?, crate::number::parse(b).map_err(|_| bad())?);
            let n: u32 = n.trim().parse().map_err(|_| bad())?;
            (n, Some((var, a, b)))
        }
        _ => unreachable!("one of them is given"),
    };
    if !(2..=240).contains(&count) {
        bail!("an animation has 2 to 240 frames, got {count}");
    }
    let mut frames = Vec::new();
    for k in 0..count {
        let t = k as f32 / count as f32;
        let mut scene = r.scene;
        let mut values = r.values.clone();
        if let Some((var, a, b)) = sweep {
            let u = k as f32 / (count - 1).max(1) as f32;
            let assignment = format!("{var}={}", a + (b - a) * u);
            let (name, value) =
                r.effect.parse_assignment(&assignment).map_err(|e| anyhow!("--sweep {assignment}: {e}"))?;
            values.insert(name, value);
        } else {
            // The model turns once about its up axis (a flat model's: its normal), and each
            // frame is framed again for the turned model.
            let axis = r.model.flat_axis().map_or(glam::Vec3::Y, |k| glam::Vec3::AXES[k]);
            let turn = glam::Mat4::from_axis_angle(axis, std::f32::consts::TAU * t);
            let mut turned = r.model.clone();
            for p in &mut turned.positions {
                *p = turn.transform_point3(glam::Vec3::from(*p)).into();
            }
            scene.world = turn * scene.world;
            scene.camera = scene.camera.fit(&turned, r.size.0 as f32 / r.size.1 as f32);
        }
        let shot =
            Shot { effect: &r.effect, material: &r.material, model: &r.model, scene, values, size: r.size };
        frames.push(offscreen::render(&mut renderer, &shot)?);
    }
    output.write_gif(&frames, 80)?;
    let what = sweep.map_or_else(|| "orbit".to_owned(), |(var, a, b)| format!("{var}={a}..{b}"));
    println!(
        "wrote {} ({count} frames, {what}, {} on {} / {})",
        output.path().display(),
        r.effect.id,
        r.material.name,
        r.model.name
    );
    Ok(())
}

pub(super) fn compare(args: CompareArgs) -> Result<()> {
    let sets = [&args.set_a, &args.set_b, &args.set_c, &args.set_d];
    let given = sets.iter().rposition(|s| !s.is_empty()).map_or(0, |k| k + 1);
    let ids: Vec<String> = match args.techniques.as_slice() {
        // One technique: a panel per parameter set (A and B at least).
        [one] => vec![one.clone(); given.max(2)],
        more if more.len() <= 4 => more.to_vec(),
        more => bail!("compare takes one to four --technique, got {}", more.len()),
    };
    if given > ids.len() {
        bail!("--set-{} is given, but there are only {} panels", (b'a' + given as u8 - 1) as char, ids.len());
    }
    let output = Output::check(&args.out, &[Format::Png])?;
    let size = args.size;
    if !(16..=2048).contains(&size) {
        bail!("--size must be between 16 and 2048 for compare (each panel), got {size}");
    }
    let shot_args = ShotArgs {
        technique: Some(ids[0].clone()),
        scene: args.scene.clone(),
        set: args.set_a.clone(),
        size: Some(size),
        aspect: "1".into(),
    };
    let a = resolve(&shot_args).map_err(|e| anyhow!("{}", e.to_string().replace("--set ", "--set-a ")))?;
    // Every panel sees A's scene: the same material, model, camera and light.
    let mut panels = vec![(a.effect.clone(), a.values.clone())];
    for (k, id) in ids.iter().enumerate().skip(1) {
        let effect = catalog::find(&glsl_dir()?, id)?;
        let flag = format!("--set-{}", (b'a' + k as u8) as char);
        let mut values = Values::new();
        for assignment in sets[k] {
            let (name, value) =
                effect.parse_assignment(assignment).map_err(|e| anyhow!("{flag} {assignment}: {e}"))?;
            values.insert(name, value);
        }
        panels.push((effect, values));
    }
    let context = gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let shot = |effect, values| Shot {
        effect,
        material: &a.material,
        model: &a.model,
        scene: a.scene,
        values,
        size: (size, size),
    };
    let label = |k: usize, effect: &crate::effect::Effect| {
        let set = sets[k];
        let letter = crate::picture::letter(k);
        if set.is_empty() {
            format!("{letter}: {}", effect.id)
        } else {
            format!("{letter}: {} {}", effect.id, set.join(" "))
        }
    };
    let mode = args.output;
    let mut pictures: Vec<(String, image::RgbaImage)> = Vec::new();
    let mut caption = Vec::new();
    if mode == OutputMode::Color {
        for (k, (effect, values)) in panels.iter().enumerate() {
            pictures
                .push((label(k, effect), offscreen::render(&mut renderer, &shot(effect, values.clone()))?));
        }
        if pictures.len() == 2 {
            let (stats, error) = crate::golden::flip(&pictures[0].1, &pictures[1].1);
            let flip_line = format!("FLIP mean {:.4}, p99 {:.4} (0 = identical)", stats.mean, stats.p99);
            println!("{flip_line}");
            caption.push(flip_line);
            pictures.push((
                "FLIP error A vs B".to_owned(),
                crate::picture::flip_map(&error, crate::golden::magma),
            ));
        }
    } else {
        // One colour scale for every panel: the same fetch count is the same colour.
        let floats = panels
            .iter()
            .map(|(effect, values)| {
                offscreen::render_float(&mut renderer, &shot(effect, values.clone()), mode)
            })
            .collect::<Result<Vec<_>>>()?;
        let scale = crate::picture::shared_top(mode, &floats);
        for (k, ((effect, _), image)) in panels.iter().zip(&floats).enumerate() {
            let title = format!("{} per pixel", mode.quantity());
            pictures.push((label(k, effect), crate::picture::picture_on_scale(mode, image, &title, scale)));
        }
    }
    caption.push(format!(
        "{} / {}, {} view, {size}x{size} each, {} output",
        a.material.name,
        a.model.name,
        args.scene.view.unwrap_or(crate::render::View::Oblique).name(),
        mode.name()
    ));
    output.write_png(&crate::picture::figure_panel("relieflab compare", &pictures, &caption))?;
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
    if args.split.len() > viewer::MAX_PANELS - 1 {
        bail!(
            "--split is given {} times: the window shows at most {} panels (A and three more)",
            args.split.len(),
            viewer::MAX_PANELS
        );
    }
    let split = args
        .split
        .iter()
        .map(|t| Ok(catalog::find(&glsl_dir()?, t).map_err(|e| anyhow!("--split {t}: {e}"))?.dir()))
        .collect::<Result<Vec<_>>>()?;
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
        distance_given: args.shot.scene.distance.is_some(),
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
            say_err!("failed: {f}");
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

/// `relieflab inspect`: the pixel's fetches from the shader, plotted against the truth.
pub(super) fn inspect(args: InspectArgs) -> Result<()> {
    let output = Output::check(&args.out, &[Format::Png])?;
    let csv = args.csv.as_deref().map(|p| Output::check(p, &[Format::Csv])).transpose()?;
    let pixel = parse_pixel(&args.pixel)?;
    if args.with.len() > 3 {
        bail!("--with is given {} times: one plot holds at most four techniques", args.with.len());
    }
    let r = resolve(&args.shot)?;
    if pixel.0 >= r.size.0 || pixel.1 >= r.size.1 {
        bail!(
            "--pixel {},{} is outside the {}×{} picture (x from 0 to {}, y from 0 to {})",
            pixel.0,
            pixel.1,
            r.size.0,
            r.size.1,
            r.size.0 - 1,
            r.size.1 - 1
        );
    }
    let context = gl::headless()?;
    let mut renderer = Renderer::new(context.gl.clone());
    let mut effects = vec![(r.effect.clone(), r.values.clone())];
    for t in &args.with {
        let e = catalog::find(&glsl_dir()?, t).map_err(|e| anyhow!("--with {t}: {e}"))?;
        effects.push((e, Values::new()));
    }
    let mut inspections = Vec::new();
    for (effect, values) in &effects {
        let i = crate::inspect::inspect(
            &mut renderer,
            effect,
            &r.material,
            &r.model,
            &r.scene,
            values,
            r.size,
            pixel,
        )?;
        println!("{}", i.summary());
        inspections.push(i);
    }
    let first = &inspections[0];
    if first.probed.ray.is_none() {
        bail!(
            "nothing is drawn at pixel {},{} (the model does not cover it): pick a pixel on the surface",
            pixel.0,
            pixel.1
        );
    }
    let title = crate::inspect::title(&inspections, Some(pixel));
    let picture = crate::inspect::plot(&inspections, &title, (1100, 560))?;
    output.write_png(&picture)?;
    println!("wrote {}", output.path().display());
    if let Some(csv) = csv {
        csv.write(first.csv().as_bytes())?;
        println!("wrote {}", csv.path().display());
    }
    Ok(())
}

/// `X,Y`: two whole numbers.
fn parse_pixel(text: &str) -> Result<(u32, u32)> {
    let bad =
        || anyhow!("--pixel takes X,Y (whole numbers from the picture's top-left corner), not `{text}`");
    let (x, y) = text.split_once(',').ok_or_else(bad)?;
    Ok((x.trim().parse().map_err(|_| bad())?, y.trim().parse().map_err(|_| bad())?))
}

/// `relieflab goldens DIR`: the browser build's pictures against the golden images.
pub(super) fn goldens(dir: &std::path::Path) -> Result<()> {
    if !dir.is_dir() {
        bail!("{}: no such folder (the pictures come from .ci/web_check.py)", dir.display());
    }
    let catalog = catalog::catalog(&glsl_dir()?)?;
    let goldens = crate::assets::root().join("tests/golden");
    let rows =
        crate::golden::compare_dir(dir, &goldens, &catalog.effects, &crate::render::case::BROWSER_VIEWS);
    println!("{:<36} {:>9} {:>9}   bounds (mean, p99)", "case", "FLIP mean", "p99");
    for row in &rows {
        let [mean, p99] = row.bound;
        match &row.result {
            Ok(s) => println!(
                "{:<36} {:>9.4} {:>9.4}   {mean}, {p99}{}",
                row.name,
                s.mean,
                s.p99,
                match (&row.nearer, row.passes()) {
                    (Some((other, m)), _) => format!("   NEARER TO {other}'s golden image ({m:.4})"),
                    (None, false) => "   BEYOND".into(),
                    (None, true) => String::new(),
                }
            ),
            Err(e) => println!("{:<36} {e}", row.name),
        }
    }
    let failed: Vec<&str> = rows.iter().filter(|r| !r.passes()).map(|r| r.name.as_str()).collect();
    let worst = rows.iter().filter_map(|r| r.result.as_ref().ok()).map(|s| s.mean).fold(0.0, f32::max);
    println!(
        "{} of {} cases within their bounds and nearest their own golden image; the largest FLIP mean {worst:.4}",
        rows.len() - failed.len(),
        rows.len()
    );
    if !failed.is_empty() {
        bail!(
            "{} cases missing, beyond their bounds or nearer another technique's golden image: {}",
            failed.len(),
            failed.join(", ")
        );
    }
    Ok(())
}
