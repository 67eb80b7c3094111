//! The depth field the tracers see: `1 − h` in 8 bits (the relief texture's alpha), rows
//! bottom-up (row 0 is v = 0, as the texture is uploaded), sampled as OpenGL samples it
//! with `GL_LINEAR` + `GL_REPEAT` (texel centres at ((i + ½)/W, (j + ½)/H)). One piece for
//! everything that reasons about that field on the CPU: the bench's ground truth
//! (`truth`) and the cone bakers.

use glam::DVec2;
use image::RgbaImage;

use super::HeightMap;

/// The depth field a tracer sees, rows bottom-up (row 0 is v = 0).
#[derive(Debug, Clone)]
pub struct DepthField {
    pub width: usize,
    pub height: usize,
    /// Depth in [0, 1] per texel, row-major, bottom row first.
    pub data: Vec<f64>,
}

impl DepthField {
    /// From the baked relief texture (alpha = depth), an image stored top row first.
    pub fn from_relief_map(map: &RgbaImage) -> DepthField {
        let (w, h) = (map.width() as usize, map.height() as usize);
        let mut data = vec![0.0; w * h];
        for (x, y, p) in map.enumerate_pixels() {
            let j = h - 1 - y as usize;
            data[j * w + x as usize] = p[3] as f64 / 255.0;
        }
        DepthField { width: w, height: h, data }
    }

    /// From a height map, quantised as the `normal` baker stores it in alpha:
    /// `round((1 − h) · 255) / 255`.
    pub fn from_height(height: &HeightMap) -> DepthField {
        let (w, h) = (height.width as usize, height.height as usize);
        let mut data = vec![0.0; w * h];
        for row in 0..h {
            for x in 0..w {
                // The byte the baker stores, divided as the texture read divides it.
                let byte = ((1.0 - height.data[row * w + x]).clamp(0.0, 1.0) * 255.0).round();
                data[(h - 1 - row) * w + x] = byte as f64 / 255.0;
            }
        }
        DepthField { width: w, height: h, data }
    }

    /// A field from a function of the texel's centre (u, v), for tests.
    pub fn from_fn(width: usize, height: usize, f: impl Fn(f64, f64) -> f64) -> DepthField {
        let mut data = Vec::with_capacity(width * height);
        for j in 0..height {
            for i in 0..width {
                data.push(f((i as f64 + 0.5) / width as f64, (j as f64 + 0.5) / height as f64));
            }
        }
        DepthField { width, height, data }
    }

    /// Texel (i, j), wrapped (GL_REPEAT).
    pub fn texel(&self, i: i64, j: i64) -> f64 {
        let i = i.rem_euclid(self.width as i64) as usize;
        let j = j.rem_euclid(self.height as i64) as usize;
        self.data[j * self.width + i]
    }

    /// GL_LINEAR at (u, v).
    pub fn sample(&self, uv: DVec2) -> f64 {
        let x = uv.x * self.width as f64 - 0.5;
        let y = uv.y * self.height as f64 - 0.5;
        let (i, j) = (x.floor(), y.floor());
        let (fx, fy) = (x - i, y - j);
        let (i, j) = (i as i64, j as i64);
        let (t00, t10, t01, t11) =
            (self.texel(i, j), self.texel(i + 1, j), self.texel(i, j + 1), self.texel(i + 1, j + 1));
        t00 + (t10 - t00) * fx + (t01 - t00) * fy + (t00 - t10 - t01 + t11) * fx * fy
    }

    /// GL_LINEAR at (u, v) as Mesa's llvmpipe computes it for an 8-bit texture: weights
    /// rounded to 1/256, each of the three lerps (two along x, one along y) done in
    /// integers and rounded to 8 bits. `tests/truth.rs` shows it equals the GPU on every
    /// sample; the exact patch of [`DepthField::sample`] (what the ground truth intersects)
    /// differs from it by less than one 8-bit step.
    pub fn sample_unorm8(&self, uv: DVec2) -> f64 {
        let x = uv.x * self.width as f64 - 0.5;
        let y = uv.y * self.height as f64 - 0.5;
        let (i, j) = (x.floor() as i64, y.floor() as i64);
        let wx = ((x - x.floor()) * 256.0).round() as i64;
        let wy = ((y - y.floor()) * 256.0).round() as i64;
        let t = |i: i64, j: i64| (self.texel(i, j) * 255.0).round() as i64;
        let lerp = |a: i64, b: i64, w: i64| a + (((b - a) * w + 128) >> 8);
        let bottom = lerp(t(i, j), t(i + 1, j), wx);
        let top = lerp(t(i, j + 1), t(i + 1, j + 1), wx);
        lerp(bottom, top, wy) as f64 / 255.0
    }
}
