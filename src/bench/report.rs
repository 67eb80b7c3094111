//! What the bench writes: the CSV of every row, Table 1 with the thesis's scores beside the
//! measured ones, the chart of error against cost.

use anyhow::{Context, Result};
use image::RgbaImage;

use super::*;

/// One line of `bench.csv`: the numbers as the table prints them (fixed decimals; empty
/// where a technique has no hit or no fetches).
#[derive(serde::Serialize)]
struct CsvRow<'a> {
    technique: &'a str,
    view_deg: String,
    material: &'a str,
    hit_mean_texels: String,
    hit_p95_texels: String,
    hit_over_1_texel: String,
    flip_mean: String,
    fetches_mean: String,
    fetches_max: String,
    time_ms: String,
    time_ratio: String,
}

/// Every row as CSV (the `csv` crate, a header first).
pub(super) fn to_csv(rows: &[Row]) -> Result<String> {
    let opt = |v: Option<f64>| v.map(|v| format!("{v:.6}")).unwrap_or_default();
    let mut writer = csv::Writer::from_writer(Vec::new());
    for r in rows {
        writer.serialize(CsvRow {
            technique: &r.technique,
            view_deg: r.view.to_string(),
            material: &r.material,
            hit_mean_texels: opt(r.hit.map(|h| h.mean)),
            hit_p95_texels: opt(r.hit.map(|h| h.p95)),
            hit_over_1_texel: opt(r.hit.map(|h| h.over_one)),
            flip_mean: format!("{:.6}", r.flip),
            fetches_mean: opt(r.fetches.map(|f| f.0)),
            fetches_max: opt(r.fetches.map(|f| f.1)),
            time_ms: format!("{:.4}", r.time_ms),
            time_ratio: format!("{:.4}", r.time_ratio),
        })?;
    }
    Ok(String::from_utf8(writer.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?)?)
}

/// Upper bounds of the scores 5, 4, 3 and 2 (anything larger scores 1): for speed, the
/// frame-time ratio to texture mapping (geometric mean over views and materials); for
/// quality, the mean FLIP against the ground-truth picture (over views and materials).
pub const SPEED_BOUNDS: [f64; 4] = [1.5, 3.0, 6.0, 12.0];

pub const QUALITY_BOUNDS: [f64; 4] = [0.04, 0.07, 0.10, 0.14];

/// The 1–5 score of `value` against `bounds`: 5 below the first, 4 below the second, …
pub fn score(value: f64, bounds: [f64; 4]) -> u8 {
    5 - bounds.iter().take_while(|&&b| value >= b).count() as u8
}

/// "5 if x < 1.5, 4 if < 3, …, else 1".
pub(super) fn rule(name: &str, bounds: [f64; 4]) -> String {
    let rest: Vec<String> = (1..4).map(|k| format!("{} if < {}", 5 - k, bounds[k])).collect();
    format!("5 if {name} < {}, {}, else 1", bounds[0], rest.join(", "))
}

pub(super) fn table1(entries: &[Entry], rows: &[Row], renderer: &str, quick: bool) -> String {
    let yes = |b: bool| if b { "yes" } else { "no" };
    let mut s = String::new();
    s.push_str(&format!(
        "Table 1, measured ({renderer}; {}). Thesis columns from §8; measured columns against the exact ground truth on the plane.\n\n",
        if quick { "--quick: 2 materials, 128²" } else { "5 materials, 256²" }
    ));
    s.push_str("| technique | per-fragment lighting | speed (thesis) | single pass | quality (thesis) | correct parallax | frame time ÷ texture | fetches / pixel | hit error 45° (texels) | hit error 80° (texels) | > 1 texel at 80° | FLIP vs truth | speed (measured) | quality (measured) |\n");
    s.push_str("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for entry in entries {
        let effect = entry.effect;
        let mine: Vec<&Row> = rows.iter().filter(|r| r.technique == entry.label).collect();
        if mine.is_empty() {
            continue;
        }
        let n = mine.len() as f64;
        let ratio = (mine.iter().map(|r| r.time_ratio.max(1e-9).ln()).sum::<f64>() / n).exp();
        let flip = mine.iter().map(|r| r.flip).sum::<f64>() / n;
        let at = |view: f32, f: &dyn Fn(&HitError) -> f64| -> Option<f64> {
            let v: Vec<f64> =
                mine.iter().filter(|r| r.view == view).filter_map(|r| r.hit.as_ref().map(f)).collect();
            (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
        };
        let fetches: Vec<f64> = mine.iter().filter_map(|r| r.fetches.map(|f| f.0)).collect();
        let fmt =
            |v: Option<f64>, digits: usize| v.map(|v| format!("{v:.digits$}")).unwrap_or_else(|| "—".into());
        let thesis = effect.table1;
        s.push_str(&format!(
            "| {}{} (§{}) | {} | {} | {} | {} | {} | {:.2} | {} | {} | {} | {} | {:.4} | {} | {} |\n",
            effect.name,
            entry.label.strip_prefix(effect.id.as_str()).unwrap_or(""),
            effect.section,
            thesis.map(|t| yes(t.lighting)).unwrap_or("—"),
            thesis.map(|t| t.speed.to_string()).unwrap_or_else(|| "—".into()),
            thesis.map(|t| yes(t.single_pass)).unwrap_or("—"),
            thesis.map(|t| t.quality.to_string()).unwrap_or_else(|| "—".into()),
            thesis.map(|t| yes(t.parallax)).unwrap_or("—"),
            ratio,
            fmt((!fetches.is_empty()).then(|| fetches.iter().sum::<f64>() / fetches.len() as f64), 1),
            fmt(at(45.0, &|h| h.mean), 2),
            fmt(at(80.0, &|h| h.mean), 2),
            at(80.0, &|h| h.over_one * 100.0).map(|v| format!("{v:.0} %")).unwrap_or_else(|| "—".into()),
            flip,
            score(ratio, SPEED_BOUNDS),
            score(flip, QUALITY_BOUNDS),
        ));
    }
    s.push_str(&format!(
        "\nMeasured scores: speed from the frame-time ratio r to texture mapping (geometric mean over views and \
         materials): {}. Quality from the mean FLIP f of the colour image against the ground-truth picture (over \
         views and materials): {}. Hit errors are means over materials of the per-picture mean distance, in texels, \
         between the texture coordinate a technique shades and the exact one; texture and bump mapping find no hit \
         and are scored on the picture alone.\n",
        rule("r", SPEED_BOUNDS),
        rule("f", QUALITY_BOUNDS)
    ));
    for (fast, reference) in COMPARISONS {
        if let Some(line) = compare(rows, fast, reference, 80.0) {
            s.push_str(&format!("\n{line}\n"));
        }
    }
    s
}

/// One technique against another at `view`, from the rows: mean hit error and mean fetches
/// per pixel (means over materials), and the fetch ratio.
pub fn compare(rows: &[Row], fast: &str, reference: &str, view: f32) -> Option<String> {
    let stats = |label: &str| -> Option<(f64, f64)> {
        let mine: Vec<&Row> = rows.iter().filter(|r| r.technique == label && r.view == view).collect();
        let n = mine.len() as f64;
        let hit = mine.iter().map(|r| r.hit.map(|h| h.mean)).sum::<Option<f64>>()? / n;
        let fetches = mine.iter().map(|r| r.fetches.map(|f| f.0)).sum::<Option<f64>>()? / n;
        (!mine.is_empty()).then_some((hit, fetches))
    };
    Some(verdict((fast, stats(fast)?), (reference, stats(reference)?), &format!("at {view}°")))
}

/// `fast` against `reference` (each a label with its mean hit error in texels and mean
/// fetches per pixel), `at` saying where ("at 80°"): the sentence [`compare`] and `bench
/// scale` print.
pub fn verdict(
    (fast, (fh, ff)): (&str, (f64, f64)),
    (reference, (rh, rf)): (&str, (f64, f64)),
    at: &str,
) -> String {
    format!(
        "`{fast}` against `{reference}` {at}: hit error {fh:.2} vs {rh:.2} texels ({}), {ff:.1} vs {rf:.1} \
         fetches per pixel (ratio {:.2}{}).",
        if fh <= rh { "as accurate or better" } else { "less accurate" },
        ff / rf,
        if ff * 4.0 <= rf { ", a quarter or less" } else { "" }
    )
}

/// Error against cost: one point per technique and view (mean over materials), log scales.
pub(super) fn chart_image(rows: &[Row]) -> Result<RgbaImage> {
    use plotters::prelude::*;
    // No system fonts: the chart's text uses a font compiled into the program.
    crate::picture::register_plot_font();
    // Wide enough for the legend beside the data, never over it.
    let (w, h) = (1100u32, 600u32);
    // Distinct, saturated colours (no pale ones on the white ground), a marker shape per
    // group of them so that neighbours differ twice.
    const COLOURS: [(u8, u8, u8); 15] = [
        (0, 0, 128),
        (128, 0, 0),
        (0, 100, 0),
        (0, 128, 128),
        (128, 128, 0),
        (31, 119, 180),
        (214, 39, 40),
        (44, 160, 44),
        (148, 103, 189),
        (255, 127, 14),
        (23, 190, 207),
        (140, 86, 75),
        (227, 119, 194),
        (80, 80, 80),
        (188, 189, 34),
    ];
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    let mut points: Vec<(String, f32, f64, f64)> = Vec::new();
    let mut techniques: Vec<String> = Vec::new();
    for r in rows {
        if !techniques.contains(&r.technique) {
            techniques.push(r.technique.clone());
        }
    }
    for t in &techniques {
        for &view in &VIEWS {
            let sel: Vec<&Row> =
                rows.iter().filter(|r| &r.technique == t && r.view == view && r.hit.is_some()).collect();
            if sel.is_empty() {
                continue;
            }
            let n = sel.len() as f64;
            let ratio = (sel.iter().map(|r| r.time_ratio.max(1e-9).ln()).sum::<f64>() / n).exp();
            let err = sel.iter().map(|r| r.hit.map(|h| h.mean).unwrap_or(0.0)).sum::<f64>() / n;
            points.push((t.clone(), view, ratio, err.max(1e-3)));
        }
    }
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        let fail = |e: &dyn std::fmt::Display| anyhow::anyhow!("cannot draw the chart: {e}");
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let x_max = points.iter().map(|p| p.2).fold(2.0, f64::max) * 1.3;
        let y_max = points.iter().map(|p| p.3).fold(1.0, f64::max) * 2.0;
        let (plot, legend) = root.split_horizontally(w - 230);
        let mut chart = ChartBuilder::on(&plot)
            .caption("Hit error against cost (one point per technique and view)", ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d((0.5f64..x_max).log_scale(), (1e-3f64..y_max).log_scale())
            .map_err(|e| fail(&e))?;
        chart
            .configure_mesh()
            .x_desc("frame time / texture mapping's")
            .y_desc("mean hit error (texels)")
            .x_labels(8)
            .y_labels(8)
            .x_label_formatter(&|v| if *v >= 10.0 { format!("{v:.0}") } else { format!("{v:.1}") })
            .y_label_formatter(&|v| format!("{v}"))
            .light_line_style(RGBColor(235, 235, 235))
            .label_style(("sans-serif", 15))
            .draw()
            .map_err(|e| fail(&e))?;
        for (k, t) in techniques.iter().enumerate() {
            let (r, g, b) = COLOURS[k % COLOURS.len()];
            let color = RGBColor(r, g, b).to_rgba();
            let mine: Vec<(f64, f64, f32)> =
                points.iter().filter(|p| &p.0 == t).map(|p| (p.2, p.3, p.1)).collect();
            if mine.is_empty() {
                continue;
            }
            chart
                .draw_series(LineSeries::new(mine.iter().map(|p| (p.0, p.1)), color.stroke_width(1)))
                .map_err(|e| fail(&e))?;
            chart
                .draw_series(mine.iter().map(|p| {
                    EmptyElement::at((p.0, p.1))
                        + Circle::new((0, 0), 5, color.filled())
                        + Text::new(format!("{:.0}°", p.2), (7, -14), ("sans-serif", 12))
                }))
                .map_err(|e| fail(&e))?;
        }
        // The legend in the margin to the right of the plot, never over a point; only the
        // techniques that have points (texture and bump mapping find no hit).
        let mut line = 0;
        for (k, t) in techniques.iter().enumerate() {
            if !points.iter().any(|p| &p.0 == t) {
                continue;
            }
            line += 1;
            let (r, g, b) = COLOURS[k % COLOURS.len()];
            let y = 44 + 26 * line;
            legend.draw(&Circle::new((14, y), 6, RGBColor(r, g, b).filled())).map_err(|e| fail(&e))?;
            legend
                .draw(&Text::new(t.clone(), (28, y - 9), ("sans-serif", 15).into_font().color(&BLACK)))
                .map_err(|e| fail(&e))?;
        }
        root.present().map_err(|e| fail(&e))?;
    }
    let rgb = image::RgbImage::from_raw(w, h, buffer).context("chart buffer")?;
    Ok(image::DynamicImage::ImageRgb8(rgb).to_rgba8())
}
