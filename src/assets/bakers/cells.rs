//! What the cone bakers share: the bilinear field's cells and a search over them.
//!
//! A *cell* is the square between four texel centres, (i, j) to (i + 1, j + 1); over it the
//! depth the tracers sample (GL_LINEAR) is the bilinear patch of its corners. Both cone
//! bakers compute, per texel p, the least of a bound that each cell puts on p's cone; they
//! differ only in that bound ([`CellBound`]). The answer is a minimum over every cell, so
//! two ways of computing it must agree exactly:
//! - [`min_over_all_cells`] tries every cell for every texel (Θ(N⁴)), the reference;
//! - [`min_by_search`] descends a min-depth pyramid over the cells nearest first and skips
//!   any block whose lower bound (its distance over the rise of its shallowest corner)
//!   cannot narrow the cone found so far — the minimum over the same candidates, hence the
//!   same numbers — in parallel over rows (rayon).
//!
//! Distances wrap, as the materials tile: the cells a texel p sees are a window of offsets
//! from it, by default each cell once at its nearest copy (a ∈ [−W/2, W/2), b ∈ [−H/2, H/2)),
//! which is all a bound that only grows with distance needs.

use std::ops::Range;

use rayon::prelude::*;

use super::Progress;
use crate::assets::DepthField;

/// The widest ratio stored: 45°, as Dummer's map.
pub const MAX_RATIO: f64 = 1.0;

/// Per cell: its corners' depths, its shallowest corner and the gradient of its patch at
/// each corner (depth per texel along x and y).
pub struct Cells {
    pub width: usize,
    pub height: usize,
    /// Corner depths t00, t10, t01, t11 per cell.
    pub corners: Vec<[f64; 4]>,
    pub min: Vec<f64>,
}

impl Cells {
    pub fn new(d: &DepthField) -> Cells {
        let (w, h) = (d.width, d.height);
        let mut corners = Vec::with_capacity(w * h);
        for j in 0..h as i64 {
            for i in 0..w as i64 {
                corners.push([d.texel(i, j), d.texel(i + 1, j), d.texel(i, j + 1), d.texel(i + 1, j + 1)]);
            }
        }
        let min = corners.iter().map(|c| c[0].min(c[1]).min(c[2]).min(c[3])).collect();
        Cells { width: w, height: h, corners, min }
    }

    /// Index of the cell at offset (a, b) from texel (pi, pj), wrapped.
    pub fn index(&self, pi: usize, pj: usize, a: i64, b: i64) -> usize {
        let (w, h) = (self.width as i64, self.height as i64);
        ((pj as i64 + b).rem_euclid(h) * w + (pi as i64 + a).rem_euclid(w)) as usize
    }

    /// The patch's gradient (∂D/∂x, ∂D/∂y per texel) at corner k (0: (0,0), 1: (1,0),
    /// 2: (0,1), 3: (1,1)). D = t00 + A·x + B·y + C·x·y, ∇D = (A + C·y, B + C·x).
    pub fn gradient(&self, cell: usize, k: usize) -> (f64, f64) {
        let [t00, t10, t01, t11] = self.corners[cell];
        let (a, b, c) = (t10 - t00, t01 - t00, t00 - t10 - t01 + t11);
        let (x, y) = ((k & 1) as f64, (k >> 1) as f64);
        (a + c * y, b + c * x)
    }

    /// Length in texture units of a gradient given per texel.
    pub fn slope(&self, g: (f64, f64)) -> f64 {
        ((g.0 * self.width as f64).powi(2) + (g.1 * self.height as f64).powi(2)).sqrt()
    }

    /// Distance in texture units of an offset of (gx, gy) texels.
    pub fn distance(&self, gx: f64, gy: f64) -> f64 {
        ((gx / self.width as f64).powi(2) + (gy / self.height as f64).powi(2)).sqrt()
    }
}

/// Distance from 0 to the interval [a0, a1] (texel units).
pub fn gap(a0: f64, a1: f64) -> f64 {
    if a0 > 0.0 {
        a0
    } else if a1 < 0.0 {
        -a1
    } else {
        0.0
    }
}

/// The nearest copy of each cell on the torus: offsets in [−n/2, n − n/2).
pub fn offsets(n: usize) -> std::ops::Range<i64> {
    let n = n as i64;
    -(n / 2)..(n - n / 2)
}

/// The texel whose cone is sought: its indices and depth.
#[derive(Debug, Clone, Copy)]
pub struct Apex {
    pub i: usize,
    pub j: usize,
    pub depth: f64,
}

/// Membership of a cell (by index) in one of a rule's subsets.
pub type Member<'a> = Box<dyn Fn(&Cells, usize) -> bool + Sync + 'a>;

/// What a cell does to a texel's cone.
pub trait CellBound: Sync {
    /// The ratio cell (p.i + a, p.j + b) allows the cone of texel p
    /// ([`MAX_RATIO`] when it does not constrain it); it must be at least
    /// `distance(cell) / (p.depth − min depth of cell)` for a cell away from p, which is what the
    /// search prunes with. `best` is the least ratio found so far: a bound may return any
    /// value ≥ `best` when its own is ≥ `best`.
    fn bound(&self, cells: &Cells, p: Apex, a: i64, b: i64, best: f64) -> f64;

    /// The offsets (along a side of n cells) of the cells a texel sees.
    fn window(&self, n: usize) -> std::ops::Range<i64> {
        offsets(n)
    }

    /// Which of the pyramid's cell subsets can hold a cell that constrains p from a block
    /// lying wholly on one side of p along x (`sx` = ±1) and y (`sy` = ±1); 0 = every cell.
    fn subset(&self, _sx: i8, _sy: i8) -> usize {
        0
    }

    /// The cell subsets: one predicate per extra subset (subset 0 is every cell).
    fn subsets(&self) -> Vec<Member<'_>> {
        Vec::new()
    }
}

/// Every cell for every texel: the reference.
pub fn min_over_all_cells(
    d: &DepthField,
    cells: &Cells,
    rule: &dyn CellBound,
    progress: &Progress,
) -> Vec<f64> {
    let (w, h) = (d.width, d.height);
    let mut out = vec![0.0; w * h];
    progress.start(h as u64);
    out.par_chunks_mut(w).enumerate().for_each(|(pj, row)| {
        progress.advance(1);
        for (pi, slot) in row.iter_mut().enumerate() {
            let dp = d.data[pj * w + pi];
            let mut best = MAX_RATIO;
            for b in rule.window(h) {
                for a in rule.window(w) {
                    best = best.min(rule.bound(cells, Apex { i: pi, j: pj, depth: dp }, a, b, best));
                }
            }
            *slot = best;
        }
    });
    out
}

/// A min-depth pyramid over the cells as texel p sees them. Level 0 is the cells laid out
/// repeatedly, extended index e = cell − window start, so that texel p's window is
/// [p, p + window length) on both axes; padded to a power of two; each level above takes the
/// minimum of 2×2 blocks.
struct Pyramid {
    /// (width, height, minimum depth per node) per level, level 0 first.
    levels: Vec<(usize, usize, Vec<f32>)>,
}

impl Pyramid {
    fn new(cells: &Cells, (wx, wy): (&Range<i64>, &Range<i64>), member: &dyn Fn(usize) -> bool) -> Pyramid {
        let (w, h) = (cells.width, cells.height);
        let ew = (w + (wx.end - wx.start) as usize).next_power_of_two();
        let eh = (h + (wy.end - wy.start) as usize).next_power_of_two();
        let (hw, hh) = (-wx.start, -wy.start);
        let mut base = vec![f32::INFINITY; ew * eh];
        for y in 0..eh {
            let j = (y as i64 - hh).rem_euclid(h as i64) as usize;
            for x in 0..ew {
                let k = j * w + (x as i64 - hw).rem_euclid(w as i64) as usize;
                if member(k) {
                    // Rounded down so a block's bound never exceeds its cells'.
                    base[y * ew + x] = next_down(cells.min[k]);
                }
            }
        }
        let mut levels = vec![(ew, eh, base)];
        while levels.last().is_some_and(|(lw, lh, _)| *lw > 1 || *lh > 1) {
            let (lw, lh, prev) = levels.last().unwrap();
            let (nw, nh) = ((lw / 2).max(1), (lh / 2).max(1));
            let mut next = vec![f32::INFINITY; nw * nh];
            for y in 0..*lh {
                for x in 0..*lw {
                    let k = (y * nh / lh) * nw + x * nw / lw;
                    next[k] = next[k].min(prev[y * lw + x]);
                }
            }
            levels.push((nw, nh, next));
        }
        Pyramid { levels }
    }
}

/// The largest f32 not above `v`.
fn next_down(v: f64) -> f32 {
    let f = v as f32;
    if f as f64 > v {
        f32::from_bits(if f > 0.0 { f.to_bits() - 1 } else { f.to_bits() + 1 })
    } else {
        f
    }
}

/// The search: the same values as [`min_over_all_cells`].
pub fn min_by_search(d: &DepthField, cells: &Cells, rule: &dyn CellBound, progress: &Progress) -> Vec<f64> {
    let (w, h) = (d.width, d.height);
    let (wx, wy) = (rule.window(w), rule.window(h));
    let mut pyramids = vec![Pyramid::new(cells, (&wx, &wy), &|_| true)];
    for member in rule.subsets() {
        pyramids.push(Pyramid::new(cells, (&wx, &wy), &|k| member(cells, k)));
    }
    let top = pyramids[0].levels.len() - 1;
    let (hw, hh) = (-wx.start, -wy.start);
    let (lx, ly) = ((wx.end - wx.start) as usize, (wy.end - wy.start) as usize);
    let mut out = vec![0.0; w * h];
    progress.start(h as u64);
    out.par_chunks_mut(w).enumerate().for_each(|(pj, row)| {
        progress.advance(1);
        let mut stack: Vec<(usize, usize, usize)> = Vec::with_capacity(64);
        for (pi, slot) in row.iter_mut().enumerate() {
            let dp = d.data[pj * w + pi];
            let mut best = MAX_RATIO;
            // Window of extended indices this texel sees.
            let (wx0, wx1, wy0, wy1) = (pi, pi + lx, pj, pj + ly);
            stack.clear();
            stack.push((top, 0, 0));
            while let Some((level, nx, ny)) = stack.pop() {
                let (lw, lh, _) = &pyramids[0].levels[level];
                let (ew, eh) = (pyramids[0].levels[0].0, pyramids[0].levels[0].1);
                let (sx, sy) = ((ew / lw), (eh / lh));
                let (x0, x1) = ((nx * sx).max(wx0), ((nx + 1) * sx).min(wx1));
                let (y0, y1) = ((ny * sy).max(wy0), ((ny + 1) * sy).min(wy1));
                if x0 >= x1 || y0 >= y1 {
                    continue;
                }
                // Offsets of the block's cells from p: a in [a0, a1), b in [b0, b1).
                let (a0, a1) = (x0 as i64 - hw - pi as i64, x1 as i64 - hw - pi as i64);
                let (b0, b1) = (y0 as i64 - hh - pj as i64, y1 as i64 - hh - pj as i64);
                if level == 0 {
                    best = best.min(rule.bound(cells, Apex { i: pi, j: pj, depth: dp }, a0, b0, best));
                    continue;
                }
                let side = |lo: i64, hi: i64| {
                    if lo >= 0 {
                        1
                    } else if hi <= 0 {
                        -1
                    } else {
                        0
                    }
                };
                let (qx, qy) = (side(a0, a1), side(b0, b1));
                let subset = if qx != 0 && qy != 0 { rule.subset(qx, qy) } else { 0 };
                let shallowest = pyramids[subset].levels[level].2[ny * lw + nx] as f64;
                if shallowest >= dp {
                    continue;
                }
                let dist = cells.distance(gap(a0 as f64, a1 as f64), gap(b0 as f64, b1 as f64));
                if dist / (dp - shallowest) >= best {
                    continue;
                }
                // Children, the nearest pushed last (searched first).
                let (cw, ch, _) = &pyramids[0].levels[level - 1];
                let mut kids: [(f64, usize, usize); 4] = [(f64::INFINITY, 0, 0); 4];
                let mut n = 0;
                for cy in [2 * ny, 2 * ny + 1] {
                    for cx in [2 * nx, 2 * nx + 1] {
                        if cx < *cw && cy < *ch && (cw / lw > 1 || cx == nx) && (ch / lh > 1 || cy == ny) {
                            let (csx, csy) = (ew / cw, eh / ch);
                            let ga = gap(
                                (cx * csx) as f64 - (hw + pi as i64) as f64,
                                ((cx + 1) * csx) as f64 - (hw + pi as i64) as f64,
                            );
                            let gb = gap(
                                (cy * csy) as f64 - (hh + pj as i64) as f64,
                                ((cy + 1) * csy) as f64 - (hh + pj as i64) as f64,
                            );
                            kids[n] = (ga * ga + gb * gb, cx, cy);
                            n += 1;
                        }
                    }
                }
                let kids = &mut kids[..n];
                kids.sort_by(|p, q| q.0.total_cmp(&p.0));
                for &(_, cx, cy) in kids.iter() {
                    stack.push((level - 1, cx, cy));
                }
            }
            *slot = best;
        }
    });
    out
}

/// Small height fields the bakers' tests share.
#[cfg(test)]
pub mod samples {
    use crate::assets::HeightMap;

    pub fn field(w: u32, h: u32, f: impl Fn(f64, f64) -> f64) -> HeightMap {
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

    pub fn random(w: u32, h: u32, seed: u64) -> HeightMap {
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

    pub fn inputs() -> Vec<(&'static str, HeightMap)> {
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
            ("one pixel tall", field(11, 1, |u, _| (u * 9.0).sin() * 0.5 + 0.5)),
            ("odd 7×5 waves", field(7, 5, |u, v| (u * 6.3).sin() * (v * 6.3).cos() * 0.5 + 0.5)),
        ]
    }
}
