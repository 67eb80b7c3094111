//! The `cone` baker: a conservative cone map for cone step mapping (thesis §6.4.1,
//! J. Dummer, "Cone Step Mapping: An Iterative Ray-Heightfield Intersection Algorithm",
//! 2006).
//!
//! Over each texel's centre, at the relief's depth there, stands the widest upward-opening
//! cone that no part of the height field enters: a ray inside it cannot meet the surface
//! before it reaches the apex's depth, so a tracer may step to the cone's edge. The ratio
//! `c` is horizontal (texture units) over vertical (depth units, 0 = top, 1 = bottom).
//!
//! **The field is the bilinear one the tracers sample**, not just the texel centres: between
//! four texel centres the depth is the bilinear patch, whose shallowest point is its
//! shallowest corner. So, for the apex p at depth d_p and each cell C (the square between
//! four texel centres) that reaches shallower than d_p:
//! - a cell away from p bounds `c ≤ dist(p, C) / (d_p − min depth of C)`;
//! - one of the four cells around p (distance 0) bounds `c ≤ 1 / L`, L the largest
//!   gradient of its patch (at a corner: the gradient of a bilinear patch is affine), since
//!   inside it the depth cannot fall faster than L along any line from p.
//!
//! c(p) is the least of the bounds, capped at 1 (45°, as Dummer's map), and stored as
//! `sqrt(c)` rounded *down* to 8 bits, so the cone read back is never wider than the one
//! computed. Distances wrap, as the materials tile.
//!
//! Two implementations give the same map: [`cone_map_brute_force`] tries every cell for every
//! texel (Θ(N⁴), the reference for tests); [`cone_map`] searches outward ring by ring and
//! stops when no farther cell can narrow the cone — the minimum over the same candidates,
//! so the same numbers — in parallel over rows (rayon).

use image::RgbaImage;
use rayon::prelude::*;

use super::{Baked, Baker, ParamSpec, TexelFormat};
use crate::assets::{DepthField, HeightMap};

/// `map = "cone"`.
pub struct Cone;

impl Baker for Cone {
    fn name(&self) -> &'static str {
        "cone"
    }
    fn summary(&self) -> &'static str {
        "conservative cone map for cone step mapping (Sec. 6.4.1, Dummer 2006), exact for the bilinear field"
    }
    fn encoding(&self) -> &'static str {
        "RGBA8: R = depth 1 - h (as the normal map's alpha), G = sqrt(cone ratio) rounded down, B = 0, A = 255"
    }
    fn params(&self) -> &'static [ParamSpec] {
        &[]
    }
    fn format(&self) -> TexelFormat {
        TexelFormat::Rgba8
    }
    fn bake(&self, height: &HeightMap, _params: &[f32]) -> Baked {
        Baked::Rgba8(encode(&DepthField::from_height(height), &cone_ratios(height)))
    }
}

/// Per cell (i, j) — corners (i, j), (i+1, j), (i, j+1), (i+1, j+1) — its shallowest corner
/// and the largest gradient of its patch, in depth per texture unit.
struct Cells {
    min: Vec<f64>,
    slope: Vec<f64>,
}

fn cells(d: &DepthField) -> Cells {
    let (w, h) = (d.width, d.height);
    let mut min = vec![0.0; w * h];
    let mut slope = vec![0.0; w * h];
    for j in 0..h {
        for i in 0..w {
            let (t00, t10, t01, t11) = (
                d.texel(i as i64, j as i64),
                d.texel(i as i64 + 1, j as i64),
                d.texel(i as i64, j as i64 + 1),
                d.texel(i as i64 + 1, j as i64 + 1),
            );
            min[j * w + i] = t00.min(t10).min(t01).min(t11);
            // D = t00 + A·x + B·y + C·x·y; ∇D = (A + C·y, B + C·x), largest at a corner.
            let (a, b, c) = (t10 - t00, t01 - t00, t00 - t10 - t01 + t11);
            let g = [(a, b), (a, b + c), (a + c, b), (a + c, b + c)]
                .iter()
                .map(|(gx, gy)| ((gx * w as f64).powi(2) + (gy * h as f64).powi(2)).sqrt())
                .fold(0.0, f64::max);
            slope[j * w + i] = g;
        }
    }
    Cells { min, slope }
}

/// The widest ratio stored: 45°.
pub const MAX_RATIO: f64 = 1.0;

/// Distance from 0 to the interval [a, a + 1] (texel units).
fn gap(a: i64) -> f64 {
    if a > 0 {
        a as f64
    } else if a < -1 {
        (-(a + 1)) as f64
    } else {
        0.0
    }
}

/// The bound cell (pi + a, pj + b) puts on the cone of texel (pi, pj) at depth dp.
fn bound(cells: &Cells, d: &DepthField, pi: usize, pj: usize, dp: f64, a: i64, b: i64) -> f64 {
    let (w, h) = (d.width as i64, d.height as i64);
    let k = ((pj as i64 + b).rem_euclid(h) * w + (pi as i64 + a).rem_euclid(w)) as usize;
    let rise = dp - cells.min[k];
    if rise <= 0.0 {
        return MAX_RATIO;
    }
    let (gx, gy) = (gap(a), gap(b));
    if gx == 0.0 && gy == 0.0 {
        if cells.slope[k] > 0.0 {
            (1.0 / cells.slope[k]).min(MAX_RATIO)
        } else {
            MAX_RATIO
        }
    } else {
        let dist = ((gx / w as f64).powi(2) + (gy / h as f64).powi(2)).sqrt();
        (dist / rise).min(MAX_RATIO)
    }
}

/// The nearest copy of each cell on the torus: offsets a in [−W/2, W/2), b in [−H/2, H/2).
fn offsets(n: usize) -> std::ops::Range<i64> {
    let n = n as i64;
    -(n / 2)..(n - n / 2)
}

/// Cone ratios, every cell for every texel: the reference.
pub fn cone_map_brute_force(height: &HeightMap) -> Vec<f64> {
    let d = DepthField::from_height(height);
    let cells = cells(&d);
    let mut out = vec![0.0; d.width * d.height];
    for pj in 0..d.height {
        for pi in 0..d.width {
            let dp = d.data[pj * d.width + pi];
            let mut best = MAX_RATIO;
            for b in offsets(d.height) {
                for a in offsets(d.width) {
                    best = best.min(bound(&cells, &d, pi, pj, dp, a, b));
                }
            }
            out[pj * d.width + pi] = best;
        }
    }
    out
}

/// Cone ratios by rings of cells around each texel, stopping when the nearest remaining
/// ring is too far to narrow the cone: the same values as [`cone_map_brute_force`].
pub fn cone_ratios(height: &HeightMap) -> Vec<f64> {
    let d = DepthField::from_height(height);
    let cells = cells(&d);
    let shallowest = cells.min.iter().copied().fold(f64::INFINITY, f64::min);
    let (w, h) = (d.width, d.height);
    let (ax, bx) = (offsets(w).start, offsets(w).end);
    let (ay, by) = (offsets(h).start, offsets(h).end);
    let rings = (w.max(h) / 2 + 1) as i64;
    let mut out = vec![0.0; w * h];
    out.par_chunks_mut(w).enumerate().for_each(|(pj, row)| {
        for (pi, slot) in row.iter_mut().enumerate() {
            let dp = d.data[pj * w + pi];
            let mut best = MAX_RATIO;
            for r in 0..rings {
                // Every cell of ring r lies at least r texels away along x or y.
                let near = r as f64 / w.max(h) as f64;
                if dp - shallowest <= 0.0 || near / (dp - shallowest) >= best {
                    break;
                }
                // Ring r: the cells whose larger gap to p is exactly r texels - the border of
                // the square a, b in [−r − 1, r] - within the nearest-copy offsets.
                let (lo, hi) = (-r - 1, r);
                let mut visit = |a: i64, b: i64| {
                    if (ax..bx).contains(&a) && (ay..by).contains(&b) {
                        best = best.min(bound(&cells, &d, pi, pj, dp, a, b));
                    }
                };
                for a in lo..=hi {
                    visit(a, lo);
                    if hi != lo {
                        visit(a, hi);
                    }
                }
                for b in (lo + 1)..hi {
                    visit(lo, b);
                    if hi != lo {
                        visit(hi, b);
                    }
                }
            }
            *slot = best;
        }
    });
    out
}

/// The RGBA8 cone map: depth in R, sqrt(ratio) rounded down in G (image rows top first).
pub fn encode(d: &DepthField, ratios: &[f64]) -> RgbaImage {
    let (w, h) = (d.width as u32, d.height as u32);
    RgbaImage::from_fn(w, h, |x, row| {
        let k = (h - 1 - row) as usize * d.width + x as usize;
        let depth = (d.data[k] * 255.0).round() as u8;
        let cone = (ratios[k].clamp(0.0, 1.0).sqrt() * 255.0).floor() as u8;
        image::Rgba([depth, cone, 0, 255])
    })
}

/// The ratio a tracer reads back from the stored byte: (g / 255)².
pub fn decode_ratio(g: u8) -> f64 {
    (g as f64 / 255.0).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(w: u32, h: u32, f: impl Fn(f64, f64) -> f64) -> HeightMap {
        let mut data = Vec::new();
        for row in 0..h {
            for x in 0..w {
                // Image rows top first: v = 1 at row 0.
                let (u, v) = ((x as f64 + 0.5) / w as f64, 1.0 - (row as f64 + 0.5) / h as f64);
                data.push(f(u, v).clamp(0.0, 1.0) as f32);
            }
        }
        HeightMap { width: w, height: h, data }
    }

    fn random(w: u32, h: u32, seed: u64) -> HeightMap {
        let mut state = seed;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % 1000) as f64 / 999.0
        };
        let values: Vec<f64> = (0..w * h).map(|_| next()).collect();
        field(w, h, |u, v| values[((1.0 - v) * h as f64) as usize * w as usize + (u * w as f64) as usize])
    }

    fn inputs() -> Vec<(&'static str, HeightMap)> {
        vec![
            ("random 16²", random(16, 16, 7)),
            ("random 24×12", random(24, 12, 99)),
            ("steps", field(20, 20, |u, v| if (u * 4.0).floor() as i32 % 2 == 0 { 0.9 } else { 0.2 * v })),
            (
                "hemispheres",
                field(32, 32, |u, v| {
                    let (x, y) = ((u * 2.0).fract() - 0.5, (v * 2.0).fract() - 0.5);
                    (0.16 - x * x - y * y).max(0.0).sqrt() / 0.4
                }),
            ),
            ("flat", field(8, 8, |_, _| 0.5)),
            ("one pixel wide", field(1, 9, |_, v| v)),
        ]
    }

    #[test]
    fn the_fast_baker_equals_the_brute_force_one() {
        for (name, h) in inputs() {
            let fast = cone_ratios(&h);
            let brute = cone_map_brute_force(&h);
            assert_eq!(fast, brute, "{name}");
            let d = DepthField::from_height(&h);
            assert_eq!(encode(&d, &fast), encode(&d, &brute), "{name}");
        }
    }

    #[test]
    fn no_point_inside_a_stored_cone_is_below_the_surface() {
        for (name, h) in inputs() {
            let d = DepthField::from_height(&h);
            let map = Cone.bake(&h, &[]).into_rgba8();
            let mut samples = 0;
            for row in 0..d.height {
                for x in 0..d.width {
                    let j = d.height - 1 - row;
                    let c = decode_ratio(map.get_pixel(x as u32, row as u32)[1]);
                    let dp = d.data[j * d.width + x];
                    let (pu, pv) = ((x as f64 + 0.5) / d.width as f64, (j as f64 + 0.5) / d.height as f64);
                    // Points on the cone's surface (the widest it allows) at 8 depths × 16 directions.
                    for k in 1..=8 {
                        let depth = dp * (1.0 - k as f64 / 8.0);
                        let radius = c * (dp - depth);
                        for a in 0..16 {
                            let t = a as f64 * std::f64::consts::TAU / 16.0;
                            let (u, v) = (pu + radius * t.cos(), pv + radius * t.sin());
                            let surface = d.sample(glam::DVec2::new(u, v));
                            assert!(surface >= depth - 1e-9, "{name}: texel ({x}, {j}) cone {c}: at depth {depth} the surface is at {surface}");
                            samples += 1;
                        }
                    }
                }
            }
            assert!(samples > 0);
        }
    }

    #[test]
    fn a_ramp_gets_the_cone_its_slope_allows_and_the_top_the_widest() {
        // Height rises by 0.5 over the tile along u (depth falls 0.5 per texture unit): in
        // the middle of the ramp the cone is bounded by that slope, c ≤ 1/0.5 (capped at 1),
        // and by the cells a texel further on (c ≥ 1/(2·0.5) there): it stays open.
        let h = field(64, 4, |u, _| u * 0.5);
        let ratios = cone_ratios(&h);
        let d = DepthField::from_height(&h);
        assert!(ratios.iter().all(|&c| (0.0..=MAX_RATIO).contains(&c)));
        let mid = ratios[2 * d.width + 32];
        assert!(mid > 0.25, "a gentle slope keeps the cone open: {mid}");
        // A steep rise closes it: height 0 → 1 across one texel gives c ≤ 1/64 there.
        let cliff = cone_ratios(&field(64, 4, |u, _| if u < 0.5 { 0.0 } else { 1.0 }));
        assert!(cliff[2 * 64 + 31] <= 1.0 / 64.0 + 1e-12, "{}", cliff[2 * 64 + 31]);
        let flat = cone_ratios(&field(8, 8, |_, _| 0.5));
        assert!(flat.iter().all(|&c| c == MAX_RATIO), "nothing rises above a flat field");
    }
}
