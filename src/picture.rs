//! Pictures for people: heat maps with their scale, text, figure panels and contact sheets,
//! and the plain pixel statistics that tell a picture from a blank one. Below the programs
//! (offscreen, figures, bench, viewer), above the renderer whose outputs it draws.

use image::{Rgba, RgbaImage};

use crate::render::output::Picture;
use crate::render::{FloatImage, OutputMode, NO_HIT};

/// A debug output as a picture: `steps` as a heat map of fetches, `hit` as a heat map of
/// the hit's depth (0 at the polygon, 1 at the deepest), each with its scale underneath
/// (so `legend` rows taller than the image); `normal` and `shadow` (and `color`) as they are.
pub fn picture(mode: OutputMode, image: &FloatImage, title: &str) -> RgbaImage {
    match mode.picture() {
        Picture::Heat { channel, top, unit } => {
            // Pixels nothing drew keep their negative mark.
            let data = image
                .pixels()
                .flat_map(|p| [if p[0] == NO_HIT { NO_HIT } else { p[channel] }, 0.0, 0.0, 1.0])
                .collect();
            let values = FloatImage { width: image.width, height: image.height, data };
            heat_map(&values, top, unit, title)
        }
        Picture::AsIs => {
            let bytes = image.data.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect();
            RgbaImage::from_raw(image.width, image.height, bytes).expect("size matches")
        }
    }
}

/// The rows [`heat_map`] adds under the image for its scale.
pub const LEGEND: u32 = 44;

/// A per-pixel quantity (channel 0 of `values`: the `steps` output's fetches, the bench's
/// hit error) as a picture on a colour scale from 0 to `top` (None: the largest value;
/// larger values take the top colour), pixels holding a negative value (nothing drawn) in
/// grey, and the scale with its `unit` drawn underneath.
pub fn heat_map(values: &FloatImage, top: Option<f32>, unit: &str, title: &str) -> RgbaImage {
    let steps = values;
    let largest = steps.pixels().map(|p| p[0]).fold(0.0f32, f32::max).max(1.0);
    let max = top.unwrap_or(largest);
    let (w, h) = (steps.width, steps.height);
    let legend = LEGEND;
    let mut img = RgbaImage::from_pixel(w, h + legend, Rgba([24, 24, 28, 255]));
    for (i, p) in steps.pixels().enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let c = if p[0] < 0.0 { Rgba([70, 70, 74, 255]) } else { heat(p[0] / max) };
        img.put_pixel(x, y, c);
    }
    // The scale: a bar from 0 to max with its end labels.
    let bar = (h + 4)..(h + 16);
    for x in 0..w {
        let c = heat(x as f32 / (w - 1).max(1) as f32);
        for y in bar.clone() {
            img.put_pixel(x, y, c);
        }
    }
    let text = Rgba([230, 230, 230, 255]);
    draw_text(&mut img, 2, h + 20, "0", 1, text);
    let label = format!("{max:.0}{} {unit}", if largest > max { "+" } else { "" });
    let x = w.saturating_sub(label.len() as u32 * 8 + 2);
    draw_text(&mut img, x, h + 20, &label, 1, text);
    draw_text(&mut img, 2, h + 32, title, 1, Rgba([180, 180, 190, 255]));
    img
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
    let (pad, label_h, title_h) = (8u32, 24u32, 32u32);
    let ncols = rows.iter().map(|(_, r)| r.len()).max().unwrap_or(0) as u32;
    // Wide enough for the pictures and for every line of text (16 pixels a character).
    let text = std::iter::once(title.chars().count()).chain(rows.iter().map(|(l, _)| l.chars().count()));
    let width = (pad + ncols * (cell + pad)).max(2 * pad + 16 * text.max().unwrap_or(0) as u32);
    let top = title_h + label_h; // title, then the column headings
    let height = top + rows.len() as u32 * (label_h + cell + pad);
    let mut sheet = RgbaImage::from_pixel(width.max(1), height, Rgba([24, 24, 28, 255]));
    draw_text(&mut sheet, pad, 8, title, 2, Rgba([240, 240, 240, 255]));
    for (c, name) in columns.iter().enumerate() {
        let x = pad + c as u32 * (cell + pad);
        draw_text(&mut sheet, x, title_h, name, 2, Rgba([180, 180, 190, 255]));
    }
    for (r, (label, images)) in rows.iter().enumerate() {
        let y = top + r as u32 * (label_h + cell + pad);
        draw_text(&mut sheet, pad, y + 4, label, 2, Rgba([230, 210, 150, 255]));
        for (c, image) in images.iter().enumerate() {
            let x = pad + c as u32 * (cell + pad);
            image::imageops::overlay(&mut sheet, image, x as i64, (y + label_h) as i64);
        }
    }
    sheet
}

/// A figure: a title, a row of labelled panels and caption lines under them (8×8 font at
/// scale 1 for labels and caption, 2 for the title).
pub fn figure_panel(title: &str, panels: &[(String, RgbaImage)], caption: &[String]) -> RgbaImage {
    let cell = panels.first().map(|(_, i)| i.width()).unwrap_or(64);
    let cell_h = panels.first().map(|(_, i)| i.height()).unwrap_or(64);
    let (pad, title_h, label_h, line_h) = (8u32, 28u32, 14u32, 12u32);
    let grid = pad + panels.len() as u32 * (cell + pad);
    let longest = caption.iter().map(|l| l.chars().count() as u32 * 8).max().unwrap_or(0);
    let width = grid.max(2 * pad + longest).max(2 * pad + 16 * title.chars().count() as u32);
    let height = title_h + label_h + cell_h + pad + caption.len() as u32 * line_h + pad;
    let mut img = RgbaImage::from_pixel(width, height, Rgba([24, 24, 28, 255]));
    draw_text(&mut img, pad, 6, title, 2, Rgba([240, 240, 240, 255]));
    for (k, (label, panel)) in panels.iter().enumerate() {
        let x = pad + k as u32 * (cell + pad);
        draw_text(&mut img, x, title_h, label, 1, Rgba([230, 210, 150, 255]));
        image::imageops::overlay(&mut img, panel, x as i64, (title_h + label_h) as i64);
    }
    let top = title_h + label_h + cell_h + pad;
    for (k, line) in caption.iter().enumerate() {
        draw_text(&mut img, pad, top + k as u32 * line_h, line, 1, Rgba([200, 200, 205, 255]));
    }
    img
}

/// Draws `text` with the public-domain 8×8 font, each font pixel `scale`² image pixels.
pub fn draw_text(img: &mut RgbaImage, x: u32, y: u32, text: &str, scale: u32, color: Rgba<u8>) {
    use font8x8::UnicodeFonts;
    // The 8×8 font has no dashes beyond ASCII.
    let text = text.replace(['–', '—'], "-");
    for (k, ch) in text.chars().enumerate() {
        let glyph = font8x8::BASIC_FONTS
            .get(ch)
            .or_else(|| font8x8::LATIN_FONTS.get(ch))
            .or_else(|| font8x8::BASIC_FONTS.get('?'))
            .unwrap_or([0; 8]);
        for (gy, bits) in glyph.iter().enumerate() {
            for gx in 0..8u32 {
                if bits >> gx & 1 == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let px = x + (k as u32 * 8 + gx) * scale + dx;
                        let py = y + gy as u32 * scale + dy;
                        if px < img.width() && py < img.height() {
                            img.put_pixel(px, py, color);
                        }
                    }
                }
            }
        }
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
