//! Pictures for people: heat maps with their scale, text, figure panels and contact sheets,
//! and the plain pixel statistics that tell a picture from a blank one. Below the programs
//! (offscreen, figures, bench, viewer), above the renderer whose outputs it draws.

use image::{Rgba, RgbaImage};

use crate::render::output::Picture;
use crate::render::{FloatImage, OutputMode, NO_HIT};

/// A debug output as a picture: `steps` as a heat map of fetches, `hit` as a heat map of
/// the hit's depth (0 at the polygon, 1 at the deepest), each with its scale underneath
/// (so [`LEGEND`] rows taller than the image); `normal` and `shadow` (and `color`) as they are.
pub fn picture(mode: OutputMode, image: &FloatImage, title: &str) -> RgbaImage {
    picture_on_scale(mode, image, title, None)
}

/// [`picture`] with the heat map's top value given (None: the output's own, or the
/// picture's largest): pictures to be compared side by side share one scale, so that one
/// colour is one value in all of them ([`shared_top`]).
pub fn picture_on_scale(mode: OutputMode, image: &FloatImage, title: &str, top: Option<f32>) -> RgbaImage {
    match mode.picture() {
        Picture::Heat { channel, top: own, unit } => {
            // Pixels nothing drew keep their negative mark.
            let data = image
                .pixels()
                .flat_map(|p| [if p[0] == NO_HIT { NO_HIT } else { p[channel] }, 0.0, 0.0, 1.0])
                .collect();
            let values = FloatImage { width: image.width, height: image.height, data };
            heat_map(&values, top.or(own), unit, title)
        }
        Picture::AsIs => {
            let bytes = image.data.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect();
            RgbaImage::from_raw(image.width, image.height, bytes).expect("size matches")
        }
    }
}

/// The one heat-map top for `images` of `mode` shown side by side: the output's own when it
/// has one, else the largest value in any of them.
pub fn shared_top<'a>(mode: OutputMode, images: impl IntoIterator<Item = &'a FloatImage>) -> Option<f32> {
    match mode.picture() {
        Picture::Heat { top: Some(t), .. } => Some(t),
        Picture::Heat { channel, top: None, .. } => Some(
            images
                .into_iter()
                .flat_map(|i| i.pixels().filter(|p| p[0] != NO_HIT).map(move |p| p[channel]))
                .fold(1.0f32, f32::max),
        ),
        Picture::AsIs => None,
    }
}

/// The rows [`heat_map`] and [`with_scale`] add under an image for its scale.
pub const LEGEND: u32 = 64;

/// A per-pixel quantity (channel 0 of `values`: the `steps` output's fetches, the bench's
/// hit error) as a picture on a colour scale from 0 to `top` (None: the largest value;
/// larger values take the top colour), pixels holding a negative value (nothing drawn) in
/// grey, and the scale with its `unit` drawn underneath.
pub fn heat_map(values: &FloatImage, top: Option<f32>, unit: &str, title: &str) -> RgbaImage {
    let largest = values.pixels().map(|p| p[0]).fold(0.0f32, f32::max).max(1.0);
    let max = top.unwrap_or(largest);
    let (w, h) = (values.width, values.height);
    let mut img = RgbaImage::from_pixel(w, h, Rgba([24, 24, 28, 255]));
    for (i, p) in values.pixels().enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let c = if p[0] < 0.0 { Rgba([70, 70, 74, 255]) } else { heat(p[0] / max) };
        img.put_pixel(x, y, c);
    }
    let high = format!("{}{} {unit}", number(max), if largest > max { "+" } else { "" });
    with_scale(&img, heat, "0", &high, title)
}

/// A number as a scale label: whole numbers without decimals, others with two.
fn number(v: f32) -> String {
    if (v - v.round()).abs() < 1e-3 {
        format!("{:.0}", v)
    } else {
        format!("{v:.2}")
    }
}

/// `img` with a colour scale under it ([`LEGEND`] rows): the bar of `ramp` from 0 to 1, its
/// end labels `low` and `high`, and `title` under the bar.
pub fn with_scale(
    img: &RgbaImage,
    ramp: impl Fn(f32) -> Rgba<u8>,
    low: &str,
    high: &str,
    title: &str,
) -> RgbaImage {
    let (w, h) = img.dimensions();
    let mut out = RgbaImage::from_pixel(w, h + LEGEND, Rgba([24, 24, 28, 255]));
    image::imageops::replace(&mut out, img, 0, 0);
    let (x0, x1) = (4u32.min(w), w.saturating_sub(4));
    for x in x0..x1 {
        let c = ramp((x - x0) as f32 / (x1 - x0 - 1).max(1) as f32);
        for y in (h + 4)..(h + 18) {
            out.put_pixel(x, y, c);
        }
    }
    let text = Rgba([230, 230, 230, 255]);
    let size = fitting(TEXT, &[low, high].concat(), w.saturating_sub(16));
    draw_text(&mut out, x0, h + 20, low, size, text);
    draw_text(&mut out, x1.saturating_sub(text_width(high, size)), h + 20, high, size, text);
    let size = fitting(TEXT, title, w.saturating_sub(8));
    draw_text(&mut out, x0, h + 22 + size as u32, title, size, Rgba([180, 180, 190, 255]));
    out
}

/// `size`, or smaller (down to 11 px) so that `text` fits `width` pixels.
pub fn fitting(size: f32, text: &str, width: u32) -> f32 {
    let w = text_width(text, size).max(1) as f32;
    if w <= width as f32 {
        size
    } else {
        (size * width as f32 / w).max(11.0)
    }
}

/// The FLIP error map (magma palette, black = identical) with its scale from 0 to 1.
pub fn flip_map(error: &image::RgbImage, magma: impl Fn(f32) -> Rgba<u8>) -> RgbaImage {
    let rgba = image::DynamicImage::ImageRgb8(error.clone()).to_rgba8();
    with_scale(&rgba, magma, "0 same", "1 differs", "FLIP error per pixel")
}

/// The heat-map colour of `t` in [0, 1]: dark blue, cyan, green, yellow, red (a perceptually
/// ordered ramp, readable without a legend's help for "more" and "less").
pub fn heat(t: f32) -> Rgba<u8> {
    const STOPS: [[f32; 3]; 5] =
        [[0.05, 0.05, 0.35], [0.0, 0.6, 0.8], [0.2, 0.75, 0.2], [0.95, 0.85, 0.1], [0.85, 0.1, 0.1]];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let k = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - k as f32;
    let c = |i: usize| ((STOPS[k][i] * (1.0 - f) + STOPS[k + 1][i] * f) * 255.0).round() as u8;
    Rgba([c(0), c(1), c(2), 255])
}

/// A grid of equally sized images with a title, column headings and row labels.
pub fn contact_sheet(title: &str, columns: &[&str], rows: &[(String, Vec<RgbaImage>)]) -> RgbaImage {
    let cell = rows.first().and_then(|(_, r)| r.first()).map(|i| i.width()).unwrap_or(64);
    let cell_h = rows.first().and_then(|(_, r)| r.first()).map(|i| i.height()).unwrap_or(64);
    let (pad, label_h, title_h) = (10u32, TEXT as u32 + 10, TITLE as u32 + 16);
    let ncols = rows.iter().map(|(_, r)| r.len()).max().unwrap_or(0) as u32;
    let width = (pad + ncols * (cell + pad)).max(2 * pad + text_width(title, TITLE));
    let top = title_h + label_h; // title, then the column headings
    let height = top + rows.len() as u32 * (label_h + cell_h + pad);
    let mut sheet = RgbaImage::from_pixel(width.max(1), height, Rgba([24, 24, 28, 255]));
    draw_text(&mut sheet, pad, 8, title, TITLE, Rgba([240, 240, 240, 255]));
    for (c, name) in columns.iter().enumerate() {
        let x = pad + c as u32 * (cell + pad);
        draw_text(&mut sheet, x, title_h, name, fitting(TEXT, name, cell), Rgba([180, 180, 190, 255]));
    }
    for (r, (label, images)) in rows.iter().enumerate() {
        let y = top + r as u32 * (label_h + cell_h + pad);
        draw_text(
            &mut sheet,
            pad,
            y + 4,
            label,
            fitting(TEXT, label, width - 2 * pad),
            Rgba([230, 210, 150, 255]),
        );
        for (c, image) in images.iter().enumerate() {
            let x = pad + c as u32 * (cell + pad);
            image::imageops::overlay(&mut sheet, image, x as i64, (y + label_h) as i64);
        }
    }
    sheet
}

/// A figure: a title, a row of labelled panels and caption lines under them. The canvas is
/// as wide as the panels; a title or caption line longer than that is set smaller (and
/// wrapped at word boundaries when even that is too long), never widening the canvas into
/// empty space.
pub fn figure_panel(title: &str, panels: &[(String, RgbaImage)], caption: &[String]) -> RgbaImage {
    let pad = 10u32;
    let cell_h = panels.iter().map(|(_, i)| i.height()).max().unwrap_or(64);
    let grid = pad + panels.iter().map(|(_, i)| i.width() + pad).sum::<u32>();
    let width = grid.max(480);
    let inner = width - 2 * pad;
    let title_size = fitting(TITLE, title, inner);
    let title_lines = wrap(title, title_size, inner);
    // The caption as one paragraph, wrapped to the canvas (its lines were broken for
    // another width); a line that starts a new item ("a) …") starts a new line.
    let mut paragraphs: Vec<String> = Vec::new();
    for line in caption {
        let starts_item = line.trim_start().chars().nth(1) == Some(')');
        match paragraphs.last_mut() {
            Some(p) if !starts_item => {
                p.push(' ');
                p.push_str(line.trim());
            }
            _ => paragraphs.push(line.trim().to_owned()),
        }
    }
    let caption_lines: Vec<String> = paragraphs.iter().flat_map(|l| wrap(l, TEXT, inner)).collect();
    let title_h = title_lines.len() as u32 * (title_size as u32 + 6) + 10;
    let label_h = TEXT as u32 + 10;
    let line_h = TEXT as u32 + 6;
    let height = title_h + label_h + cell_h + pad + caption_lines.len() as u32 * line_h + pad;
    let mut img = RgbaImage::from_pixel(width, height, Rgba([24, 24, 28, 255]));
    for (k, line) in title_lines.iter().enumerate() {
        draw_text(
            &mut img,
            pad,
            8 + k as u32 * (title_size as u32 + 6),
            line,
            title_size,
            Rgba([240, 240, 240, 255]),
        );
    }
    // The panels centred when the canvas is wider than they are.
    let mut x = pad + (width - grid) / 2;
    for (label, panel) in panels {
        let size = fitting(TEXT, label, panel.width());
        draw_text(&mut img, x, title_h, label, size, Rgba([230, 210, 150, 255]));
        image::imageops::overlay(&mut img, panel, x as i64, (title_h + label_h) as i64);
        x += panel.width() + pad;
    }
    let top = title_h + label_h + cell_h + pad;
    for (k, line) in caption_lines.iter().enumerate() {
        draw_text(&mut img, pad, top + k as u32 * line_h, line, TEXT, Rgba([200, 200, 205, 255]));
    }
    img
}

/// `text` broken at spaces into lines that fit `width` pixels at `size`.
pub fn wrap(text: &str, size: f32, width: u32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let candidate = if line.is_empty() { word.to_owned() } else { format!("{line} {word}") };
        if text_width(&candidate, size) <= width || line.is_empty() {
            line = candidate;
        } else {
            lines.push(std::mem::take(&mut line));
            line = word.to_owned();
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// The face every picture's text is set in: Hack (a clear monospace face; egui's own,
/// through `epaint_default_fonts`), drawn with `ab_glyph`.
fn font() -> &'static ab_glyph::FontRef<'static> {
    static FONT: std::sync::OnceLock<ab_glyph::FontRef<'static>> = std::sync::OnceLock::new();
    FONT.get_or_init(|| {
        ab_glyph::FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR)
            .expect("the bundled font parses")
    })
}

/// The letter of panel `k` (0 → A): compare's panels, the window's, a plot's techniques.
pub fn letter(k: usize) -> char {
    (b'A' + k.min(25) as u8) as char
}

/// Makes plotters set "sans-serif" in the same face (there are no system fonts): once per
/// process, before a chart draws text.
#[cfg(feature = "native")]
pub fn register_plot_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            plotters::style::FontStyle::Normal,
            epaint_default_fonts::HACK_REGULAR,
        );
    });
}

/// Text sizes (pixel height of a line) that read on a projector at a picture's own size.
pub const TEXT: f32 = 18.0;
pub const TITLE: f32 = 28.0;

/// The width in pixels of `text` set at `size`.
pub fn text_width(text: &str, size: f32) -> u32 {
    use ab_glyph::{Font, ScaleFont};
    let f = font().as_scaled(ab_glyph::PxScale::from(size));
    text.chars().map(|c| f.h_advance(f.glyph_id(c))).sum::<f32>().ceil() as u32
}

/// Draws `text` with its top-left corner at (`x`, `y`), `size` pixels a line, antialiased
/// over what is there.
pub fn draw_text(img: &mut RgbaImage, x: u32, y: u32, text: &str, size: f32, color: Rgba<u8>) {
    use ab_glyph::{Font, ScaleFont};
    let scale = ab_glyph::PxScale::from(size);
    let f = font().as_scaled(scale);
    let mut pen = x as f32;
    let baseline = y as f32 + f.ascent();
    for c in text.chars() {
        let id = f.glyph_id(c);
        let glyph = id.with_scale_and_position(scale, ab_glyph::point(pen, baseline));
        pen += f.h_advance(id);
        let Some(outline) = font().outline_glyph(glyph) else { continue };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let (px, py) = (bounds.min.x as i64 + gx as i64, bounds.min.y as i64 + gy as i64);
            if px < 0 || py < 0 || px >= img.width() as i64 || py >= img.height() as i64 {
                return;
            }
            let under = img.get_pixel_mut(px as u32, py as u32);
            let a = coverage.clamp(0.0, 1.0) * color[3] as f32 / 255.0;
            for k in 0..3 {
                under[k] = (under[k] as f32 * (1.0 - a) + color[k] as f32 * a).round() as u8;
            }
            under[3] = under[3].max((a * 255.0) as u8);
        });
    }
}

/// The largest channel difference and the number of pixels that differ at all.
pub fn pixel_difference(a: &RgbaImage, b: &RgbaImage) -> (u8, usize) {
    a.pixels().zip(b.pixels()).fold((0u8, 0usize), |(worst, count), (p, q)| {
        let d = p.0.iter().zip(q.0).map(|(x, y)| x.abs_diff(y)).max().unwrap_or(0);
        (worst.max(d), count + (d > 0) as usize)
    })
}

/// Mean and standard deviation of the luminance (0–255) over a region, to tell a real
/// picture from a blank one.
pub fn luminance_stats(img: &RgbaImage, x0: u32, x1: u32) -> (f32, f32) {
    let lum: Vec<f32> = img
        .enumerate_pixels()
        .filter(|(x, _, _)| *x >= x0 && *x < x1)
        .map(|(_, _, p)| 0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32)
        .collect();
    let n = lum.len().max(1) as f32;
    let mean = lum.iter().sum::<f32>() / n;
    let var = lum.iter().map(|l| (l - mean).powi(2)).sum::<f32>() / n;
    (mean, var.sqrt())
}

/// True when every pixel is the clear colour `background` (RGBA in 0..1, compared in
/// bytes): nothing was drawn.
pub fn only_background(img: &RgbaImage, background: [f32; 4]) -> bool {
    let bg = background.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
    img.pixels().all(|p| p.0.iter().zip(bg).all(|(a, b)| a.abs_diff(b) <= 1))
}
