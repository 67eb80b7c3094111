//! What the cone bakers share: the bilinear field's cells and a search over them.
//!
//! A *cell* is the square between four texel centres, (i, j) to (i + 1, j + 1); over it the
//! depth the tracers sample (GL_LINEAR) is the bilinear patch of its corners. Both cone
//! bakers compute, per texel p, the least of a bound that each cell puts on p's cone; they
//! differ only in that bound ([`CellBound`]). The answer is a minimum over every cell, so
//! two ways of computing it must agree exactly:
//! - [`min_over_all_cells`] tries every cell for every texel (Θ(N⁴)), the reference;
//! - [`min_by_search`] descends a min-depth pyramid over the cells, nearest bound first, and skips any
//!   block whose lower bound (its distance over the rise of its shallowest corner) cannot
//!   change the *stored* map: once the cone found so far is stored as byte k, only a cell
//!   bounding it below the least ratio stored as k matters. So it returns, per texel, a
//!   ratio of one of the cells, never below the exact minimum and stored as the same byte —
//!   the same map — in parallel over bands of rows (rayon). For the relaxed bound, which
//!   only cells whose surface falls away from p obey, each block also carries the range of
//!   its slopes ([`Slopes`]), so whole blocks that cannot fall away from p are skipped; and
//!   for a rule that bounds by squares ([`CellBound::square_side`]) each 4 × 4 block holds
//!   what a plane tilted along each axis asks of it ([`Slants`]), which refutes blocks whose
//!   cells nearly tie the cone where distance and rise taken apart do not.
//!
//! Distances wrap, as the materials tile: the cells a texel p sees are a window of offsets
//! from it, by default each cell once at its nearest copy (a ∈ [−W/2, W/2), b ∈ [−H/2, H/2)),
//! which is all a bound that only grows with distance needs.

use rayon::prelude::*;
use std::sync::atomic::{AtomicU16, Ordering};

use super::Progress;
use crate::assets::DepthField;

/// The widest ratio stored: 45°, as Dummer's map.
pub const MAX_RATIO: f64 = 1.0;

/// The byte a ratio is stored as: sqrt(c) in 8 bits, rounded down (Dummer 2006 stores the
/// square root; rounding down means the cone read back is never wider than the one found).
pub fn stored(c: f64) -> u8 {
    // `as` truncates toward zero, which for the non-negative root is the floor (a library
    // call on the baseline x86-64 target).
    (c.clamp(0.0, MAX_RATIO).sqrt() * 255.0) as u8
}

/// The least ratio stored as the same byte as `c`: below it the map would change.
pub fn bucket_floor(c: f64) -> f64 {
    floors()[stored(c) as usize].min(c)
}

/// Per byte k, the least ratio stored as k, computed once.
pub fn floors() -> &'static [f64; 256] {
    static FLOORS: std::sync::OnceLock<[f64; 256]> = std::sync::OnceLock::new();
    FLOORS.get_or_init(|| {
        std::array::from_fn(|k| {
            let k = k as u8;
            let mut t = (k as f64 / 255.0).powi(2);
            while stored(t) < k {
                t = f64::from_bits(t.to_bits() + 1);
            }
            while t > 0.0 && stored(f64::from_bits(t.to_bits() - 1)) == k {
                t = f64::from_bits(t.to_bits() - 1);
            }
            t
        })
    })
}

/// The depth of byte k, k / 255: what the relief map's alpha holds, and so every depth a
/// baker's field has ([`DepthField::from_height`], [`DepthField::from_relief_map`]), bit
/// for bit.
const DEPTHS: [f64; 256] = {
    let mut t = [0.0; 256];
    let mut k = 0;
    while k < 256 {
        t[k] = k as f64 / 255.0;
        k += 1;
    }
    t
};

/// The depth of byte `k` ([`DEPTHS`]).
#[inline(always)]
pub(super) fn depth_of(k: u8) -> f64 {
    DEPTHS[k as usize]
}

/// The byte of a depth k / 255.
///
/// # Panics
/// On any other depth: the cells hold bytes, and every baker's field is made of them.
pub(super) fn byte_of(depth: f64) -> u8 {
    let k = (depth.clamp(0.0, 1.0) * 255.0).round() as u8;
    assert!(depth_of(k) == depth, "depth {depth} is no byte k / 255: the bakers' fields hold bytes");
    k
}

/// Per cell: its corners' depths, its shallowest corner and the gradient of its patch at
/// each corner (depth per texel along x and y). The depths are held as their bytes
/// ([`DEPTHS`]): 5 bytes a cell where f64s took 40, so that the cells a texel's search
/// reads stay in the caches (at 1024², 5 MiB against 40).
pub struct Cells {
    pub width: usize,
    pub height: usize,
    /// Corner bytes t00, t10, t01, t11 per cell.
    corners: Vec<[u8; 4]>,
    /// The byte of its shallowest corner, per cell.
    least: Vec<u8>,
}

impl Cells {
    /// # Panics
    /// Where a depth of `d` is no byte k / 255 (see [`byte_of`]).
    pub fn new(d: &DepthField) -> Cells {
        let (w, h) = (d.width, d.height);
        let bytes: Vec<u8> = d.data.iter().map(|&v| byte_of(v)).collect();
        let at = |i: usize, j: usize| bytes[(j % h) * w + i % w];
        let mut corners = Vec::with_capacity(w * h);
        for j in 0..h {
            for i in 0..w {
                corners.push([at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)]);
            }
        }
        let least = corners.iter().map(|c| c[0].min(c[1]).min(c[2]).min(c[3])).collect();
        Cells { width: w, height: h, corners, least }
    }

    /// The corner depths t00, t10, t01, t11 of a cell (by index).
    #[inline(always)]
    pub fn corners(&self, cell: usize) -> [f64; 4] {
        self.corners[cell].map(depth_of)
    }

    /// The depth of a cell's shallowest corner.
    #[inline(always)]
    pub fn min(&self, cell: usize) -> f64 {
        depth_of(self.least[cell])
    }

    /// Index of the cell at offset (a, b) from texel (pi, pj), wrapped.
    #[inline]
    pub fn index(&self, pi: usize, pj: usize, a: i64, b: i64) -> usize {
        let (w, h) = (self.width as i64, self.height as i64);
        wrap(pj as i64 + b, h) as usize * self.width + wrap(pi as i64 + a, w) as usize
    }

    /// The cell's patch in 255ths of depth, exactly, from its corners' bytes:
    /// 255 · D = t00 + A·x + B·y + C·x·y (x, y in texels from its first corner), as (A, B, C).
    pub fn patch_bytes(&self, cell: usize) -> (i32, i32, i32) {
        let [t00, t10, t01, t11] = self.corners[cell].map(i32::from);
        (t10 - t00, t01 - t00, t00 - t10 - t01 + t11)
    }

    /// The patch's gradient (∂D/∂x, ∂D/∂y) at corner k (0: (0,0), 1: (1,0), 2: (0,1),
    /// 3: (1,1)) in 255ths of depth per texel, exactly: (A + C·y, B + C·x).
    pub fn gradient_bytes(&self, cell: usize, k: usize) -> (i32, i32) {
        let (a, b, c) = self.patch_bytes(cell);
        let (x, y) = ((k & 1) as i32, (k >> 1) as i32);
        (a + c * y, b + c * x)
    }

    /// Length in texture units of a gradient given per texel.
    pub fn slope(&self, g: (f64, f64)) -> f64 {
        slope(g, self.width, self.height)
    }

    /// Distance in texture units of an offset of (gx, gy) texels.
    /// Computed as sqrt(H²·gx² + W²·gy²) / (W·H): exact inside the root for whole texels,
    /// the form the distance-transform baker computes too (`cone_distance.rs`).
    pub fn distance(&self, gx: f64, gy: f64) -> f64 {
        self.scaled_distance_squared(gx, gy).sqrt() / (self.width * self.height) as f64
    }

    /// H²·gx² + W²·gy²: the square of [`Cells::distance`] times W·H, for comparisons
    /// that can leave the root out.
    pub fn scaled_distance_squared(&self, gx: f64, gy: f64) -> f64 {
        let (w, h) = (self.width as f64, self.height as f64);
        (h * h) * (gx * gx) + (w * w) * (gy * gy)
    }
}

/// A cell's shallowest corner.
#[inline]
pub fn shallowest(c: [f64; 4]) -> f64 {
    c[0].min(c[1]).min(c[2]).min(c[3])
}

/// A cell's bilinear patch from its corners t00, t10, t01, t11: D(x, y) = t00 + A·x + B·y +
/// C·x·y, x and y in texels from its first corner (what [`Cells::patch_bytes`] gives in 255ths).
#[derive(Clone, Copy)]
pub struct Patch {
    pub t00: f64,
    pub a: f64,
    pub b: f64,
    pub c: f64,
}

impl Patch {
    #[inline(always)]
    pub fn of([t00, t10, t01, t11]: [f64; 4]) -> Patch {
        Patch { t00, a: t10 - t00, b: t01 - t00, c: t00 - t10 - t01 + t11 }
    }

    /// D(x, y).
    #[inline(always)]
    pub fn depth(&self, x: f64, y: f64) -> f64 {
        self.t00 + self.a * x + self.b * y + self.c * x * y
    }

    /// (∂D/∂x, ∂D/∂y) at (x, y).
    #[inline(always)]
    pub fn gradient(&self, x: f64, y: f64) -> (f64, f64) {
        (self.a + self.c * y, self.b + self.c * x)
    }
}

/// The gradient of a cell given by its corners at its corner k (as [`Cells::gradient_bytes`]).
fn gradient(corners: [f64; 4], k: usize) -> (f64, f64) {
    Patch::of(corners).gradient((k & 1) as f64, (k >> 1) as f64)
}

/// [`Cells::slope`] on a field of `w` × `h` texels.
fn slope(g: (f64, f64), w: usize, h: usize) -> f64 {
    ((g.0 * w as f64).powi(2) + (g.1 * h as f64).powi(2)).sqrt()
}

/// The conservative bound a cell *around* the apex (distance 0) puts on its cone: 1 / L, L
/// the steepest gradient of its patch (at a corner), or the cap where the cell does not
/// reach above the apex (`rise` ≤ 0) or is flat. On a field of `w` × `h` texels.
pub fn apex_cell_bound(corners: [f64; 4], rise: f64, (w, h): (usize, usize)) -> f64 {
    if rise <= 0.0 {
        return MAX_RATIO;
    }
    let steepest = (0..4).map(|c| slope(gradient(corners, c), w, h)).fold(0.0, f64::max);
    if steepest > 0.0 {
        (1.0 / steepest).min(MAX_RATIO)
    } else {
        MAX_RATIO
    }
}

/// `i` mod `n`, for i within a few tile widths (no division on the common paths).
#[inline]
fn wrap(i: i64, n: i64) -> i64 {
    if (0..n).contains(&i) {
        i
    } else if (n..2 * n).contains(&i) {
        i - n
    } else if (-n..0).contains(&i) {
        i + n
    } else {
        i.rem_euclid(n)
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
    /// search prunes with. A bound whose own value is ≥ `best` (a threshold no smaller cone
    /// matters above) may return [`MAX_RATIO`] instead of computing it.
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

    /// Whether a cell bounds p's cone only if `f = ∇D · (y − p)` is positive at one of its
    /// corners, its patch's gradient there dotted with the corner's offset from p (the
    /// relaxed rule: the surface falls away from p there); the search then skips whole blocks
    /// where no corner can.
    fn falls_only(&self) -> bool {
        false
    }

    /// Lower bounds on the part of cell `k` that can bound the cone of a texel from whose
    /// row or column the cell lies as `strip` says: its depth (1 where no part can) and how
    /// far beyond the cell's near edge along the strip it begins (texels, at most 1), by
    /// which the search refutes such cells before calling [`CellBound::bound`]. The cell's
    /// shallowest corner and 0 by default.
    fn strip_depth(&self, cells: &Cells, k: usize, _strip: Strip) -> (f64, f64) {
        (cells.min(k), 0.0)
    }

    /// The side (texels) of the squares the bound takes apart, where away from p it is
    /// never below the least over the squares S of `distance(S) / (p.depth − depth of S's
    /// shallowest corner)` (MAX_RATIO where none is below `best`): then a block that lies
    /// wholly above a plane tilted toward p cannot narrow the cone ([`Slants`]). None: no
    /// such squares (the search does not try that test).
    fn square_side(&self) -> Option<f64> {
        None
    }
}

/// Where a cell lies beside a texel's row or column: for a row, a cell whose edges lie
/// `across` and `across + 1` texels from the texel's row (`across` = b ∈ −2..=1: the two
/// rows of cells on the texel's row and one beyond each) and whose corners lie at least
/// [`Strip::REACH`] texels from the texel's column, on the side `ahead` (a ≥ REACH) or
/// behind it (a ≤ −REACH − 1); `rows` false for the same along a column. On smooth fields
/// these cells are the search's near ties: along a straight line on a slope the distance
/// over the rise is nearly the same from cell to cell, while few of the cells fall away
/// from the texel (see [`CellBound::strip_depth`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strip {
    pub rows: bool,
    pub across: i64,
    pub ahead: bool,
}

impl Strip {
    /// The least distance along the strip, in texels, of a strip's cells from the texel.
    pub const REACH: i64 = 4;

    /// The sixteen strips, in the order of [`Strip::of`].
    pub const ALL: [Strip; 16] = {
        let mut all = [Strip { rows: true, across: -2, ahead: false }; 16];
        let mut k = 0;
        while k < 16 {
            all[k] = Strip { rows: k < 8, across: (k % 8 / 2) as i64 - 2, ahead: k % 2 == 1 };
            k += 1;
        }
        all
    };

    /// The strip (as its index in [`Strip::ALL`]) of the cell at offset (a, b) from a
    /// texel, if any.
    #[inline(always)]
    pub fn of(a: i64, b: i64) -> Option<usize> {
        let along = |t: i64| {
            if t >= Self::REACH {
                Some(1)
            } else if t < -Self::REACH {
                Some(0)
            } else {
                None
            }
        };
        if (-2..=1).contains(&b) {
            along(a).map(|ahead| (b + 2) as usize * 2 + ahead)
        } else if (-2..=1).contains(&a) {
            along(b).map(|ahead| 8 + (a + 2) as usize * 2 + ahead)
        } else {
            None
        }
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

/// The most cell subsets a rule may name, subset 0 (every cell) included.
const SUBSETS: usize = 5;

/// One level of the pyramid: `w` × `h` blocks of 2^level cells a side, per block the minimum
/// depth of its cells in each subset and (for a rule that [falls only](CellBound::falls_only))
/// its slopes, in two arrays: every block the search reaches is tested by its depth, few of
/// them by their slopes, and the four children's depths take 20 bytes (where as nodes
/// with their slopes they would take 68). Stored with
/// the rows paired, (x, y) at (y / 2)·2w + 2x + y mod 2, so that the four children of a block
/// lie side by side in memory.
struct Level {
    w: usize,
    h: usize,
    min: Vec<[u8; SUBSETS]>,
    slopes: Vec<Slopes>,
}

impl Level {
    #[inline]
    fn index(&self, x: usize, y: usize) -> usize {
        (y >> 1) * 2 * self.w + (x << 1) + (y & 1)
    }

    /// The blocks of this level that make block (x, y) of the level above (one to four).
    fn under(&self, x: usize, y: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        (2 * y..(2 * y + 2).min(self.h))
            .flat_map(move |cy| (2 * x..(2 * x + 2).min(self.w)).map(move |cx| (cx, cy)))
    }
}

/// Every block of a level of `w` × `h` blocks set to `value(x, y)`, in `out` held as
/// [`Level::index`] holds them: a pair of rows at a time (a pair lies together in memory),
/// in parallel.
fn fill_blocks<T: Send>((w, h): (usize, usize), out: &mut [T], value: impl Fn(usize, usize) -> T + Sync) {
    out.par_chunks_mut(2 * w).enumerate().for_each(|(pair, out)| {
        for (dy, y) in (2 * pair..(2 * pair + 2).min(h)).enumerate() {
            for x in 0..w {
                out[2 * x + dy] = value(x, y);
            }
        }
    });
}

/// A pyramid over the cells on the torus: level 0 is the cells, each level above merges
/// 2 × 2 blocks (the last block of a row or column may be narrower where a side is not a
/// power of two), up to one block. A texel's window may hold several copies of a block;
/// the search tells them apart by the offset of their first cell.
struct Pyramid {
    levels: Vec<Level>,
}

impl Pyramid {
    /// `subsets`: membership per extra subset; `slopes`: whether to summarise the slopes.
    fn new(cells: &Cells, subsets: &[Member<'_>], slopes: bool) -> Pyramid {
        assert!(subsets.len() < SUBSETS, "at most {} cell subsets", SUBSETS - 1);
        let (w, h) = (cells.width, cells.height);
        let mut levels = Vec::new();
        let (mut lw, mut lh) = (w, h);
        loop {
            let len = lh.div_ceil(2) * 2 * lw;
            let slopes = if slopes { vec![Slopes::NONE; len] } else { Vec::new() };
            levels.push(Level { w: lw, h: lh, min: vec![[NO_CELL; SUBSETS]; len], slopes });
            if lw == 1 && lh == 1 {
                break;
            }
            (lw, lh) = (lw.div_ceil(2), lh.div_ceil(2));
        }
        let base = &mut levels[0];
        fill_blocks((w, h), &mut base.min, |i, j| {
            let k = j * w + i;
            let mut min = [NO_CELL; SUBSETS];
            min[0] = cells.least[k];
            for (s, member) in subsets.iter().enumerate() {
                if member(cells, k) {
                    min[s + 1] = min[0];
                }
            }
            min
        });
        for l in 1..levels.len() {
            let (done, rest) = levels.split_at_mut(l);
            let (prev, next) = (&done[l - 1], &mut rest[0]);
            fill_blocks((next.w, next.h), &mut next.min, |x, y| {
                let mut min = [NO_CELL; SUBSETS];
                for (cx, cy) in prev.under(x, y) {
                    let child = prev.min[prev.index(cx, cy)];
                    for s in 0..SUBSETS {
                        min[s] = min[s].min(child[s]);
                    }
                }
                min
            });
        }
        if slopes {
            let exact = levels.len().min(Slopes::EXACT + 1);
            levels[..exact]
                .par_iter_mut()
                .enumerate()
                .for_each(|(level, out)| Slopes::fill(cells, level, out));
            for l in exact..levels.len() {
                let (done, rest) = levels.split_at_mut(l);
                Slopes::merge(&done[l - 1], l, &mut rest[0]);
            }
        }
        Pyramid { levels }
    }
}

/// Per block of the pyramid, what rules out that any of its cells falls away from a texel p
/// ([`CellBound::falls_only`]): the range of the patches' gradients at the cells' corners
/// (gx, gy per texel) and the largest `g · (corner − centre)` over those corners, the centre
/// being the block's nominal centre. At a corner y with gradient g,
/// `f = g · (y − p) = g · (y − c) + g · (c − p)`, at most `m + max over the range of g · (c − p)`:
/// where that is not positive, no corner falls away from p and the block cannot bound its cone.
/// Held in integers: the depths are bytes k / 255, so a corner's gradient is a whole number
/// of 255ths per texel (`g`, within ±255) and, the corners lying on whole or half texels from
/// the centre, `m` a whole number of 510ths (12 bytes a block, where f32s took 20). Up to
/// level [`Slopes::EXACT`] `m` is that largest value exactly; above, a whole number at least
/// as large, merged from the children ([`Slopes::merge`]).
///
/// Corners where the gradient is zero are left out: f = 0 there, which is not falling. On
/// the terraces of an 8-bit field most cells are flat, and ranges that took in their zero
/// gradients paired the flat corners' g = 0 in `g · (c − p)` with a step's g in `m`, so
/// that a block whose only steps face p passed the test. A block with no step at all has
/// the empty ranges of [`Slopes::NONE`] and never passes.
#[derive(Clone, Copy)]
struct Slopes {
    /// Least and most gx, in 255ths of depth per texel.
    gx: [i16; 2],
    /// Least and most gy, likewise.
    gy: [i16; 2],
    /// The most g · (corner − centre), in 510ths of depth.
    m: i32,
}

impl Slopes {
    const NONE: Slopes = Slopes { gx: [i16::MAX, i16::MIN], gy: [i16::MAX, i16::MIN], m: i32::MIN };

    /// Levels up to this one are filled from the cells' corners, exactly; those above from
    /// their children ([`Slopes::merge`]).
    const EXACT: usize = 1;

    /// The slopes of every block of `level` from those of its children (level − 1): the
    /// ranges their union, exactly, and `m` at most the most over the children of their
    /// own `m` plus the most of g · (child's centre − block's centre) over their ranges —
    /// never below the exact `m`, so a block is never refuted that [`Slopes::fill`] would
    /// let through. (Each exact level is a pass over every corner of the field.)
    fn merge(prev: &Level, level: usize, out: &mut Level) {
        // The children's centres lie half a child's span (in texels: that many half texels)
        // either way of the block's along each axis.
        let half = 1i32 << (level - 1);
        fill_blocks((out.w, out.h), &mut out.slopes, |x, y| {
            let mut s = Slopes::NONE;
            for (cx, cy) in prev.under(x, y) {
                let child = prev.slopes[prev.index(cx, cy)];
                if child.m == i32::MIN {
                    continue;
                }
                let (ox, oy) =
                    (if cx % 2 == 0 { -half } else { half }, if cy % 2 == 0 { -half } else { half });
                let most = |g: [i16; 2], o: i32| (g[0] as i32 * o).max(g[1] as i32 * o);
                s.gx = [s.gx[0].min(child.gx[0]), s.gx[1].max(child.gx[1])];
                s.gy = [s.gy[0].min(child.gy[0]), s.gy[1].max(child.gy[1])];
                s.m = s.m.max(child.m + most(child.gx, ox) + most(child.gy, oy));
            }
            s
        });
    }

    /// The slopes of every block of one level, from every corner of its cells (gathered a
    /// row of blocks at a time).
    fn fill(cells: &Cells, level: usize, out: &mut Level) {
        let (w, h) = (cells.width, cells.height);
        let span = 1usize << level;
        let mut row = vec![Slopes::NONE; out.w];
        for j0 in (0..h).step_by(span) {
            row.fill(Slopes::NONE);
            for j in j0..(j0 + span).min(h) {
                // Corner positions from the block's centre in half texels: 2 (j − j0) − span
                // for the cell's first row of corners, 2 more for its second.
                let oy = 2 * (j - j0) as i32 - span as i32;
                for i in 0..w {
                    let s = &mut row[i / span];
                    let ox = 2 * (i % span) as i32 - span as i32;
                    for k in 0..4 {
                        let (gx, gy) = cells.gradient_bytes(j * w + i, k);
                        if gx == 0 && gy == 0 {
                            continue; // f = 0 there: not falling
                        }
                        let (x, y) = (ox + 2 * (k & 1) as i32, oy + 2 * (k >> 1) as i32);
                        let (gx16, gy16) = (gx as i16, gy as i16);
                        s.gx = [s.gx[0].min(gx16), s.gx[1].max(gx16)];
                        s.gy = [s.gy[0].min(gy16), s.gy[1].max(gy16)];
                        s.m = s.m.max(gx * x + gy * y);
                    }
                }
            }
            for (x, s) in row.iter().enumerate() {
                let at = out.index(x, j0 / span);
                out.slopes[at] = *s;
            }
        }
    }

    /// Whether some corner of the block may fall away from a texel p, the block's centre
    /// lying between `cx.0` and `cx.1` texels from p along x and between `cy.0` and `cy.1`
    /// along y (g · c is bilinear in the gradient and the centre: its largest value over
    /// the ranges is at their ends). In 510ths of depth, as `m`.
    #[inline]
    fn may_fall(&self, cx: (f64, f64), cy: (f64, f64)) -> bool {
        if self.m == i32::MIN {
            return false; // no corner with a nonzero gradient
        }
        Slopes::admits(self.m as f64, Slopes::most(self.gx, cx), Slopes::most(self.gy, cy))
    }

    /// The largest g · c along one axis over the slopes `g` (least, most) and the centre's
    /// offsets `c` (from, to), in 510ths of depth.
    #[inline(always)]
    fn most(g: [i16; 2], c: (f64, f64)) -> f64 {
        let (g0, g1) = (2.0 * g[0] as f64, 2.0 * g[1] as f64);
        (g0 * c.0).max(g0 * c.1).max(g1 * c.0).max(g1 * c.1)
    }

    /// Whether a block whose largest g · (corner − centre) is `m` may fall away from p, the
    /// largest g · (c − p) being `tx` along x and `ty` along y ([`Slopes::most`]). Exact, with
    /// no slack: all three are whole numbers of 510ths (gradients in whole 255ths, centres on
    /// whole or half texels from p), so their sum is the bound on f itself, and where it is 0
    /// no corner has f > 0, which the relaxed bound's own test asks, in exact 255ths too.
    /// (The relative slack this had, from when f was rounded, took three magnitudes and a
    /// product in the search's most frequent test: 7.91 → 7.45 G instructions on the 512²
    /// diagonal wave, the same blocks passed, the same maps.)
    #[inline(always)]
    fn admits(m: f64, tx: f64, ty: f64) -> bool {
        m + (tx + ty) > 0.0
    }
}

/// The texels of `bits` (indices in a tile), in increasing order.
#[inline(always)]
fn each_bit(mut bits: u16) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (bits != 0).then(|| {
            let k = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            k
        })
    })
}

/// A subset of a block that holds no cell: depth 1, the deepest, which no texel lies below,
/// so the block bounds no cone (its rise is never positive).
const NO_CELL: u8 = u8::MAX;

/// A copy of a block waiting in the search: the square of its lower bound on the ratio, its
/// level and place in the pyramid, and the offset from p of its first cell.
#[derive(Clone, Copy)]
struct Pending {
    key: f64,
    level: u32,
    x: u32,
    y: u32,
    a: i32,
    b: i32,
}

/// Pruning compares squares, with this much slack, so rounding never drops a block whose
/// exact bound is below the best ratio (keeping a few more costs nothing but time).
const SLACK: f64 = 1.0 + 1e-9;

/// Blocks of this level (4 × 4 cells) taken from the stack are first tried by their
/// [`Slants`]. (Levels 2 and 3 both, 8 bars held: 6.21 G instructions on the 512² low
/// bumps where level 2 alone took 6.33 G, but 7.40 G on the diagonal wave, the slowest
/// field, where it took 7.32 G.)
const SLANTED: usize = 2;

/// The bars at which [`Slants`] are held: k / SLANT_STEPS for k = 0 ..= SLANT_STEPS. (With
/// 32, as many blocks were refuted as with 8 — 33.1 against 33.0 % of those tried on the
/// 512² diagonal wave — at more cost to build; 4 took 7.27 G instructions there, 8 7.32 G,
/// 2 7.29 G.)
const SLANT_STEPS: usize = 4;

/// Blocks at this level or below (2 × 2 cells) are searched cell by cell.
const DIRECT: usize = 1;

/// Texels searched together: a tile of up to `TILE` × `TILE` neighbours shares one descent of
/// the pyramid (a block is opened while it may narrow any of their cones), and each texel
/// tests the small blocks at the bottom on its own. Neighbours open nearly the same blocks,
/// so the tile opens each once where every texel opened it alone (measured on the waves at
/// 512², one thread: 198 block tests per texel alone, 104 in tiles — 26 shared, 78 of the
/// texels' own at the bottom; tiles of 8² were no faster).
const TILE: usize = 4;

/// How much more area a group's shared bound may search than its texels' own bounds, in
/// sum, before the group is split. Measured on 1024² fields, one bake each, 2 threads: 4
/// against 1.5 took the low bumps of `bench bake` from 3.9 s to 3.5 s (the slowest field),
/// a hemisphere and white noise 5–10 % less; 1 and 2 were slower, and never splitting no
/// faster than 4.
const COHERENT: f64 = 4.0;

/// The search, depth first: a block's children are tried in order of their lower bound
/// (the least first), and a block whose bound cannot narrow the cone found so far is
/// skipped — the neighbours' cells give a good cone from the start, so diving to the cells
/// costs less than keeping every block in a heap (measured: 20–30 % less on smooth fields).
/// The same values as [`min_over_all_cells`].
pub fn min_by_search<R: CellBound>(d: &DepthField, cells: &Cells, rule: &R, progress: &Progress) -> Vec<f64> {
    let (w, h) = (d.width, d.height);
    let pyramid = Pyramid::new(cells, &rule.subsets(), rule.falls_only());
    let search = Search::new(d, cells, rule, &pyramid);
    let mut out = vec![0.0; w * h];
    progress.start(h as u64);
    // Bands of rows, each searched in order so texels can start from their neighbours',
    // taken by the workers one at a time as they come free, narrower toward the end so that
    // none waits long for the last ([`band_rows`]).
    let workers = rayon::current_num_threads().max(1);
    let mut bands = Vec::new();
    let (mut rest, mut j0) = (&mut out[..], 0);
    while !rest.is_empty() {
        let rows = band_rows(rest.len() / w, workers);
        let (band, tail) = rest.split_at_mut(rows * w);
        bands.push((j0, band));
        (rest, j0) = (tail, j0 + rows);
    }
    let queue = std::sync::Mutex::new(bands.into_iter());
    let next = || queue.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).next();
    rayon::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|_| {
                while let Some((j0, rows)) = next() {
                    search.band(j0, rows, progress);
                }
            });
        }
    });
    out
}

/// The rows of the next band when `left` rows remain for `workers`: [`BAND`] while many
/// remain, then about a (2 · workers)th of what remains, in whole tiles (at least one), so
/// the last bands are short and the workers finish together. (Bands of 32 rows throughout
/// left one of two workers idle for the last 0.23 s of 4.6 on the 1024² diagonal wave.)
fn band_rows(left: usize, workers: usize) -> usize {
    let share = left.div_ceil(2 * workers).div_ceil(TILE) * TILE;
    share.clamp(TILE, BAND).min(left)
}

/// Rows searched in order by one worker, each tile starting from its neighbours' cells:
/// the first row of a band has no neighbour below to start from.
const BAND: usize = 8 * TILE;

/// What every texel's search shares: the field, its cells and their pyramids.
struct Search<'a, R: CellBound> {
    d: &'a DepthField,
    cells: &'a Cells,
    rule: &'a R,
    levels: &'a [Level],
    top: usize,
    shallowest_cell: f64,
    /// No block of the pyramid is shallower.
    floor: f64,
    /// 1/w² and 1/h²: texels to texture units, squared.
    inverse_squares: (f64, f64),
    subset_of: [usize; 9],
    /// Whether blocks whose cells cannot fall away from p are skipped ([`Slopes`]).
    falls_only: bool,
    /// Per cell (by rows), its depths by strip ([`CellBound::strip_depth`]), each computed
    /// when first asked for; empty for a rule that does not [fall only](CellBound::falls_only).
    strips: Vec<[AtomicU16; 16]>,
    /// Per block of 2 × 2 cells (level 1, by rows), the least of its cells' strip parts for
    /// each way it can lie wholly on a texel's strips ([`Search::block_off_strip`]), held as
    /// [`Search::strips`] holds a cell's and computed likewise when first asked for.
    block_strips: Vec<[AtomicU16; 12]>,
    window: (std::ops::Range<i64>, std::ops::Range<i64>),
    /// The bar of a texel with no bound yet.
    widest_bar: f64,
    /// Per block of level [`SLANTED`], for a rule with [squares](CellBound::square_side).
    slants: Option<Slants>,
}

impl<'a, R: CellBound> Search<'a, R> {
    fn new(d: &'a DepthField, cells: &'a Cells, rule: &'a R, pyramid: &'a Pyramid) -> Search<'a, R> {
        let (w, h) = (d.width, d.height);
        let top = pyramid.levels.len() - 1;
        let shallowest_cell = depth_of(cells.least.iter().copied().min().unwrap_or(NO_CELL));
        Search {
            d,
            cells,
            rule,
            levels: &pyramid.levels,
            top,
            // A texel at the shallowest depth has nothing to search.
            shallowest_cell,
            floor: shallowest_cell,
            inverse_squares: (1.0 / (w * w) as f64, 1.0 / (h * h) as f64),
            // The subset for a block by the side of p it lies on along x and y (−1, 0, +1).
            subset_of: std::array::from_fn(|k| {
                let (qx, qy) = ((k / 3) as i8 - 1, (k % 3) as i8 - 1);
                if qx != 0 && qy != 0 {
                    rule.subset(qx, qy)
                } else {
                    0
                }
            }),
            falls_only: rule.falls_only(),
            strips: if rule.falls_only() {
                (0..w * h).into_par_iter().map(|_| Default::default()).collect()
            } else {
                Vec::new()
            },
            block_strips: if rule.falls_only() && pyramid.levels.len() > 1 {
                let pairs = &pyramid.levels[1];
                (0..pairs.w * pairs.h).into_par_iter().map(|_| Default::default()).collect()
            } else {
                Vec::new()
            },
            window: (rule.window(w), rule.window(h)),
            widest_bar: bucket_floor(MAX_RATIO),
            slants: rule
                .square_side()
                .filter(|_| pyramid.levels.len() > SLANTED)
                .map(|side| Slants::new(d, &pyramid.levels[SLANTED], side)),
        }
    }
}

/// Per block of the pyramid's level [`SLANTED`], what a plane tilted toward a texel p
/// along an axis asks of it. For any unit vector n, |y − p| ≥ n · (y − p), so a square S of
/// the rule's ([`CellBound::square_side`], side σ) whose shallowest corner is z lies at
/// least n · (z − p) − δ from p, δ = σ·|n| the most n · y varies across S (in texture
/// units), and narrows p's cone below `bar` only where β · D(z) + n · (z − p) < β · d_p + δ
/// (β = bar). Over a cell the left side is bilinear, least at a corner: a block none of
/// whose texel points satisfies it holds no such square. With n along +x from p and the
/// block's first column a texels from it, n · (y − p) = (a + c) / W at the point's column
/// c, so the block is refuted where ψ(β) + a / W ≥ β · d_p + δ, ψ(β) = min over its points
/// of β · D + c / W; likewise along −x (c counted from the far side), +y and −y. ψ is the
/// least of lines in β, so concave: it is held at β = k / [`SLANT_STEPS`], rounded down,
/// and read between by its chord, which lies below it. On smooth fields the blocks the
/// search spends its time on lie along the texel's row or column, on the way to cells
/// whose bound nearly ties the cone (the nearest corner and the shallowest, taken apart,
/// refute such a block only when it is small), and there n along the axis is nearly the
/// direction to every point of the block.
struct Slants {
    /// Per block (by rows of the level), ψ at the held bars along +x, −x, +y and −y.
    psi: Vec<[[f32; SLANT_STEPS + 1]; 4]>,
    /// Blocks per row of the level.
    w: usize,
    /// δ along x and along y (σ / W, σ / H).
    delta: (f64, f64),
    /// 1 / W and 1 / H: texels to texture units.
    inverse: (f64, f64),
}

impl Slants {
    /// The slants of `level` ([`SLANTED`]) over field `d`, for squares of `side` texels.
    fn new(d: &DepthField, level: &Level, side: f64) -> Slants {
        let (w, h) = (d.width, d.height);
        let span = 1usize << SLANTED;
        let (iw, ih) = (1.0 / w as f64, 1.0 / h as f64);
        let psi = (0..level.w * level.h)
            .into_par_iter()
            .map(|k| {
                let (x0, y0) = (k % level.w * span, k / level.w * span);
                let (sw, sh) = ((x0 + span).min(w) - x0, (y0 + span).min(h) - y0);
                let mut psi = [[f64::INFINITY; SLANT_STEPS + 1]; 4];
                for r in 0..=sh {
                    let row = (y0 + r) % h * w;
                    for c in 0..=sw {
                        let depth = d.data[row + (x0 + c) % w];
                        let along =
                            [c as f64 * iw, (sw - c) as f64 * iw, r as f64 * ih, (sh - r) as f64 * ih];
                        for (psi, e) in psi.iter_mut().zip(along) {
                            for (step, slot) in psi.iter_mut().enumerate() {
                                *slot = slot.min(step as f64 / SLANT_STEPS as f64 * depth + e);
                            }
                        }
                    }
                }
                // Rounded down by far more than f32's rounding.
                psi.map(|line| line.map(|v| (v - 1e-6) as f32))
            })
            .collect();
        Slants { psi, w: level.w, delta: (side * iw, side * ih), inverse: (iw, ih) }
    }

    /// Whether block copy `node` (level [`SLANTED`], `size` cells) holds no square that
    /// could narrow the cone of any of the `live` texels of `rect` (offsets from its first
    /// texel): the plane along the axis on which the block lies farthest from the
    /// rectangle's centre. Blocks within a texel of one of the texels are not tried (the
    /// cells around an apex are bounded by their slope, not their squares).
    fn refute(
        &self,
        node: Pending,
        (sw, sh): (i64, i64),
        rect: Rect,
        live: &Live,
        best: &[Best; TILE * TILE],
    ) -> bool {
        let inverse = self.inverse;
        let (a, b) = (node.a as i64, node.b as i64);
        let (ex, ey) = (rect.w as i64 - 1, rect.h as i64 - 1);
        if a <= ex && a + sw >= 0 && b <= ey && b + sh >= 0 {
            return false;
        }
        let cx = (2 * a + sw - ex) as f64 * inverse.0;
        let cy = (2 * b + sh - ey) as f64 * inverse.1;
        let dir = if cx.abs() >= cy.abs() { (cx < 0.0) as usize } else { 2 + (cy < 0.0) as usize };
        let psi = &self.psi[node.y as usize * self.w + node.x as usize][dir];
        let delta = if dir < 2 { self.delta.0 } else { self.delta.1 };
        each_bit(live.bits).all(|k| {
            let ((u, v), dp) = live.at[k];
            let (u, v) = (u as i64, v as i64);
            // n · (y − p) at the block's near side, texture units.
            let near = match dir {
                0 => (a - u) as f64 * inverse.0,
                1 => (u - a - sw) as f64 * inverse.0,
                2 => (b - v) as f64 * inverse.1,
                _ => (v - b - sh) as f64 * inverse.1,
            };
            let beta = best[k].bar * SLACK;
            let t = beta * SLANT_STEPS as f64;
            let step = (t as usize).min(SLANT_STEPS - 1);
            let f = t - step as f64;
            let chord = psi[step] as f64 * (1.0 - f) + psi[step + 1] as f64 * f;
            chord + near >= beta * dp + delta + 1e-9
        })
    }
}

/// A [`CellBound::strip_depth`] as [`Search::strips`] holds it: 1 + the depth in
/// [`STRIP_UNIT`]s rounded down (never above the depth it holds) times 8 + the eighths of
/// a texel beyond the near edge rounded down (at most 7); [`NO_PART`] where no part can
/// bound a cone, 0 while not computed. (A byte, in eighths of a step below the cell's least
/// corner, refuted fewer cells: 86.4 G instructions where this took 83.9 G on the 1024²
/// diagonal wave.)
fn encode_strip_part((depth, beyond): (f64, f64)) -> u16 {
    if depth >= 1.0 {
        return NO_PART;
    }
    // Below by more than the rounding of the bound's own depths.
    let units = ((depth - 1e-9).max(0.0) / STRIP_UNIT).floor() as u16;
    pack_strip_part(units, (beyond * 8.0).floor().clamp(0.0, 7.0) as u16)
}

/// The held form of a strip part of `units` [`STRIP_UNIT`]s deep beginning `eighths` of a
/// texel beyond the near edge (at most 7).
#[inline(always)]
fn pack_strip_part(units: u16, eighths: u16) -> u16 {
    1 + units * 8 + eighths
}

/// [`pack_strip_part`] undone: the units and the eighths.
#[inline(always)]
fn unpack_strip_part(held: u16) -> (u16, u16) {
    let held = held - 1;
    (held >> 3, held & 7)
}

/// A strip part as [`encode_strip_part`] holds it: its depth and start (never above those
/// encoded; [`NO_PART`] decodes deeper than 1).
#[inline(always)]
fn decode_strip_part(held: u16) -> (f64, f64) {
    let (units, eighths) = unpack_strip_part(held);
    (units as f64 * STRIP_UNIT, eighths as f64 / 8.0)
}

/// The unit of the strip depths held: 8190 of them span the depths 0 to 1 (32 to a byte's
/// step), so that with the eighths beside them 0 and [`NO_PART`] stay free.
const STRIP_UNIT: f64 = 1.0 / 8190.0;

/// A strip's part that bounds no cone ([`encode_strip_part`]): decoded, deeper than 1.
const NO_PART: u16 = u16::MAX;

/// One worker's reusable buffers.
struct Scratch {
    stack: Vec<Pending>,
    xs: Vec<(u32, i64)>,
    ys: Vec<(u32, i64)>,
}

/// The best bound found so far for one texel: the ratio, the least ratio stored as the same
/// byte (blocks are searched only for cells bounding the cone below it), and its cell.
#[derive(Clone, Copy)]
struct Best {
    ratio: f64,
    bar: f64,
    by: Option<(i64, i64)>,
}

impl Best {
    /// Whether `v` (the bound of `cell`) narrowed the bar.
    fn offer(&mut self, v: f64, cell: (i64, i64)) -> bool {
        if v < self.ratio {
            let bar = self.bar;
            self.ratio = v;
            self.bar = bucket_floor(v);
            self.by = Some(cell);
            self.bar != bar
        } else {
            false
        }
    }
}

/// The texels a block's bound holds for: offsets are measured from the first, the others
/// lie up to `extra` texels further along +x and +y; none deeper than `depth`, none with a
/// bar above `bar`.
#[derive(Clone, Copy)]
struct Group {
    extra: (i64, i64),
    depth: f64,
    bar: f64,
}

/// The texels of a rectangle still searching: as bits by index in the tile, and per index
/// the texel's place (u, v) in the rectangle and its depth.
struct Live {
    bits: u16,
    at: [((usize, usize), f64); TILE * TILE],
}

const _: () = assert!(TILE * TILE <= u16::BITS as usize, "a tile's texels are bits of a u16");

/// A rectangle of a tile's texels: its first texel (u0, v0) in the tile and its size.
#[derive(Clone, Copy)]
struct Rect {
    u0: usize,
    v0: usize,
    w: usize,
    h: usize,
}

impl Rect {
    /// The live texels in it, as indices v · TILE + u, with their depths.
    fn members(self, live: &[Option<f64>; TILE * TILE]) -> impl Iterator<Item = (usize, f64)> + '_ {
        (self.v0..self.v0 + self.h)
            .flat_map(move |v| (self.u0..self.u0 + self.w).map(move |u| v * TILE + u))
            .filter_map(|k| live[k].map(|dp| (k, dp)))
    }

    /// The bound its live texels share (bar 0 when none lives). Texel k lets a block of
    /// shallowest depth m through while its distance is below bar_k · (d_k − m); the most of
    /// these lines over k is convex in m, so below its chord between `floor` (no block is
    /// shallower) and the deepest texel's depth D, where it is 0: bar · (D − m) with
    /// bar = max_k bar_k · (d_k − floor) / (D − floor), at most the widest bar and
    /// tighter where the deeper texels have the narrower cones.
    fn group(self, live: &[Option<f64>; TILE * TILE], best: &[Best; TILE * TILE], floor: f64) -> Group {
        let (depth, most) = self.members(live).fold((f64::NEG_INFINITY, 0.0f64), |(depth, most), (k, dp)| {
            (depth.max(dp), most.max(best[k].bar * (dp - floor)))
        });
        // Rounded up by far more than the rounding of the terms.
        let bar = if depth > floor { most / (depth - floor) * (1.0 + 1e-12) } else { 0.0 };
        Group { extra: (self.w as i64 - 1, self.h as i64 - 1), depth, bar }
    }

    /// Its quarters (one to four: none empty).
    fn quarters(self) -> impl Iterator<Item = Rect> {
        let (hw, hh) = (self.w.div_ceil(2), self.h.div_ceil(2));
        [
            (0, 0, hw, hh),
            (hw, 0, self.w - hw, hh),
            (0, hh, hw, self.h - hh),
            (hw, hh, self.w - hw, self.h - hh),
        ]
        .into_iter()
        .filter(|&(_, _, w, h)| w > 0 && h > 0)
        .map(move |(du, dv, w, h)| Rect { u0: self.u0 + du, v0: self.v0 + dv, w, h })
    }
}

/// The blocks of `span` cells along an axis of `n` cells on the torus that hold the offsets
/// [lo, hi) from a texel at index `p`, each as (block, offset from p of its first cell);
/// a block appears once per copy.
fn blocks_along(p: usize, n: usize, span: usize, (lo, hi): (i64, i64), out: &mut Vec<(u32, i64)>) {
    out.clear();
    let mut a = lo;
    while a < hi {
        let t = wrap(p as i64 + a, n as i64);
        let x = t as usize / span;
        let first = (x * span) as i64;
        out.push((x as u32, a - (t - first)));
        a += ((x + 1) * span).min(n) as i64 - t;
    }
}

impl<R: CellBound> Search<'_, R> {
    /// The texels of the rows from `j0` that `rows` holds, searched a row of tiles at a time
    /// from the bottom, each tile starting from the cells that bounded its neighbours' cones.
    fn band(&self, j0: usize, rows: &mut [f64], progress: &Progress) {
        let w = self.d.width;
        let mut scratch = Scratch { stack: Vec::with_capacity(256), xs: Vec::new(), ys: Vec::new() };
        // Per column, the cell that bounded the cone of the last texel searched in it, as an
        // offset from that texel.
        let mut below: Vec<Option<(i64, i64)>> = vec![None; w];
        let band_rows = rows.len() / w;
        for r0 in (0..band_rows).step_by(TILE) {
            let th = TILE.min(band_rows - r0);
            progress.advance(th as u64);
            // Per row of the tile, the cell that bounded the cone of the texel to its left.
            let mut left = [None; TILE];
            for i0 in (0..w).step_by(TILE) {
                let tw = TILE.min(w - i0);
                let found = self.tile((i0, j0 + r0), (tw, th), &left, &below[i0..i0 + tw], &mut scratch);
                for v in 0..th {
                    for u in 0..tw {
                        rows[(r0 + v) * w + i0 + u] = found[v * TILE + u].0;
                    }
                    left[v] = found[v * TILE + tw - 1].1;
                }
                for u in 0..tw {
                    below[i0 + u] = found[(th - 1) * TILE + u].1;
                }
            }
        }
    }

    /// The cone ratios of the tw × th texels from (i0, j0), at [v · TILE + u], and the cells
    /// that bound them. `left[v]` bounded the cone of the texel left of row v, `below[u]` that
    /// of the texel below column u (as offsets from those texels): mostly the same cell
    /// bounds the neighbours' cones, so its bound (one of the candidates, so never below the
    /// answer) lets the search prune from the first block on. Each texel tries the cells of
    /// the rows and columns beside its own too (six in all): on the 1024² low bumps that
    /// took the bake from 3.4–3.55 s to 2.95–3.0 s (four rounds each, in turn), the other
    /// shapes within the noise, every map the same.
    fn tile(
        &self,
        (i0, j0): (usize, usize),
        (tw, th): (usize, usize),
        left: &[Option<(i64, i64)>; TILE],
        below: &[Option<(i64, i64)>],
        scratch: &mut Scratch,
    ) -> [(f64, Option<(i64, i64)>); TILE * TILE] {
        let w = self.d.width;
        let (wx, wy) = &self.window;
        let none = Best { ratio: MAX_RATIO, bar: self.widest_bar, by: None };
        let mut best = [none; TILE * TILE];
        // The texels still searching, with their depths.
        let mut live: [Option<f64>; TILE * TILE] = [None; TILE * TILE];
        for v in 0..th {
            for u in 0..tw {
                let (pi, pj) = (i0 + u, j0 + v);
                let dp = self.d.data[pj * w + pi];
                let apex = Apex { i: pi, j: pj, depth: dp };
                let best = &mut best[v * TILE + u];
                let (ui, vi) = (u as i64, v as i64);
                let l =
                    |r: usize| left.get(r).copied().flatten().map(|(a, b)| (a - ui - 1, b + r as i64 - vi));
                let bl =
                    |c: usize| below.get(c).copied().flatten().map(|(a, b)| (a + c as i64 - ui, b - vi - 1));
                let hints = [
                    l(v),
                    bl(u),
                    v.checked_sub(1).and_then(l),
                    l(v + 1),
                    u.checked_sub(1).and_then(bl),
                    bl(u + 1),
                ];
                for (n, hint) in hints.iter().enumerate() {
                    // Neighbours' cells are often the same cell: each tried once.
                    let Some((a, b)) = *hint else { continue };
                    if wx.contains(&a) && wy.contains(&b) && !hints[..n].contains(hint) {
                        best.offer(self.rule.bound(self.cells, apex, a, b, best.bar), (a, b));
                    }
                }
                // Only cells within bar · (dp − shallowest anywhere) of p can narrow the cone.
                if best.bar * (dp - self.shallowest_cell) > 0.0 {
                    live[v * TILE + u] = Some(dp);
                }
            }
        }
        self.descend((i0, j0), Rect { u0: 0, v0: 0, w: tw, h: th }, &live, &mut best, scratch);
        best.map(|b| (b.ratio, b.by))
    }

    /// The search for the live texels of a rectangle of the tile at (i0, j0): one descent
    /// for all of them, or, where their bounds differ so much that the shared bound would
    /// open far more blocks than theirs (white noise: each texel's cone ends at its own
    /// neighbour), one per quarter.
    fn descend(
        &self,
        (i0, j0): (usize, usize),
        rect: Rect,
        live: &[Option<f64>; TILE * TILE],
        best: &mut [Best; TILE * TILE],
        scratch: &mut Scratch,
    ) {
        let (w, h) = (self.d.width, self.d.height);
        let (wx, wy) = &self.window;
        let members = || rect.members(live);
        let group = |best: &[Best; TILE * TILE]| rect.group(live, best, self.floor);
        let mut all = group(best);
        if all.bar == 0.0 {
            return;
        }
        let extra = all.extra;
        // Reaches in texels (the larger scale): the group's bound sees cells within
        // reach + extent of the first texel where each texel alone sees its own reach.
        let scale = w.max(h) as f64;
        let reach = all.bar * (all.depth - self.shallowest_cell);
        if rect.w * rect.h > 1 {
            let (n, own) = members().fold((0.0, 0.0), |(n, sum), (k, dp)| {
                let r = best[k].bar * (dp - self.shallowest_cell) * scale;
                (n + 1.0, sum + r * r)
            });
            let shared = reach * scale + extra.0.max(extra.1) as f64;
            if n * shared * shared > COHERENT * own {
                for q in rect.quarters() {
                    self.descend((i0, j0), q, live, best, scratch);
                }
                return;
            }
        }
        // Offsets are measured from the rectangle's first texel.
        let (gi, gj) = (i0 + rect.u0, j0 + rect.v0);
        let mut texels = Live { bits: 0, at: [((0, 0), 0.0); TILE * TILE] };
        for (k, dp) in members() {
            texels.at[k] = ((k % TILE - rect.u0, k / TILE - rect.v0), dp);
            texels.bits |= 1 << k;
        }
        // Start from the blocks of the level whose blocks are about half the reach, rather
        // than from the top of the pyramid.
        let (rx, ry) = ((reach * w as f64).ceil() as i64 + 1, (reach * h as f64).ceil() as i64 + 1);
        let level = (0..=self.top).find(|&l| (2i64 << l) >= rx && (2i64 << l) >= ry).unwrap_or(self.top);
        let span = 1usize << level;
        let Scratch { stack, xs, ys } = scratch;
        stack.clear();
        blocks_along(gi, w, span, ((-rx - 1).max(wx.start), (rx + 1 + extra.0).min(wx.end + extra.0)), xs);
        blocks_along(gj, h, span, ((-ry - 1).max(wy.start), (ry + 1 + extra.1).min(wy.end + extra.1)), ys);
        for &(y, b) in ys.iter() {
            for &(x, a) in xs.iter() {
                let node = Pending { key: 0.0, level: level as u32, x, y, a: a as i32, b: b as i32 };
                if let Some(key) = self.lower_node(node, all) {
                    stack.push(Pending { key, ..node });
                }
            }
        }
        stack.sort_by(|a, b| b.key.total_cmp(&a.key));
        while let Some(node) = stack.pop() {
            if node.key >= all.bar * all.bar * SLACK {
                continue;
            }
            let level = node.level as usize;
            // Small blocks: every texel on its own, every cell directly (cheaper than
            // another level of blocks).
            if level <= DIRECT {
                // The shared bound depends only on the bars.
                if self.small_block(node, rect, (gi, gj), &texels, best) {
                    all = group(best);
                }
                continue;
            }
            if level == SLANTED {
                if let Some(slants) = &self.slants {
                    if slants.refute(node, self.size(node), rect, &texels, best) {
                        continue;
                    }
                }
            }
            // The children's axes, two along x and two along y, each made once.
            let (cl, child) = (&self.levels[level - 1], level as u32 - 1);
            let span = 1i64 << child;
            // (Two calls rather than `[0, 1].map`, which the compiler left out of line in
            // some builds: 11.76 G instructions on the 512² egg crate where this takes 11.06.)
            let child_axes =
                |first: u32, offset: i32, blocks: usize, cells: usize, extra: i64, window, scale| {
                    let one = |c: usize| {
                        let k = first as usize * 2 + c;
                        if k >= blocks {
                            return None;
                        }
                        let size = ((k as i64 + 1) * span).min(cells as i64) - k as i64 * span;
                        let a = offset as i64 + c as i64 * span;
                        Self::axis(a, size, child, extra, window, scale)
                            .map(|axis| (k as u32, a as i32, axis))
                    };
                    [one(0), one(1)]
                };
            let xs = child_axes(node.x, node.a, cl.w, w, all.extra.0, wx, self.inverse_squares.0);
            let ys = child_axes(node.y, node.b, cl.h, h, all.extra.1, wy, self.inverse_squares.1);
            let base = stack.len();
            for &(y, b, ay) in ys.iter().flatten() {
                for &(x, a, ax) in xs.iter().flatten() {
                    if let Some(key) = self.lower((cl, cl.index(x as usize, y as usize)), ax, ay, all) {
                        stack.push(Pending { key, level: child, x, y, a, b });
                    }
                }
            }
            stack[base..].sort_unstable_by(|a, b| b.key.total_cmp(&a.key));
        }
    }

    /// Each of the `live` texels tested on its own against block copy `node`, as
    /// [`Search::lower`] tests a group of one, from the block's [`Lines`] seen from the
    /// rectangle's columns and rows: the texels it passes for. What depends only on a
    /// texel's column or row is made once per column and row; the texel's own test adds two
    /// terms, one each, and compares.
    #[inline(always)]
    fn own_tests(
        &self,
        node: Pending,
        (xs, ys): (&Lines, &Lines),
        live: &Live,
        best: &[Best; TILE * TILE],
    ) -> u16 {
        let block = &self.levels[node.level as usize];
        let at = block.index(node.x as usize, node.y as usize);
        let m = if self.falls_only {
            let m = block.slopes[at].m;
            if m == i32::MIN {
                return 0; // no corner with a nonzero gradient: none falls
            }
            m as f64
        } else {
            0.0
        };
        let depths: [f64; 9] = std::array::from_fn(|k| depth_of(block.min[at][self.subset_of[k]]));
        let mut passed = 0u16;
        for k in each_bit(live.bits) {
            let ((u, v), dp) = live.at[k];
            let rise = dp - depths[xs.side[u] + ys.side[v]];
            // Without branches: which way a texel goes is not to be predicted.
            let limit = best[k].bar * rise;
            let near = (rise > 0.0) & (xs.gap2[u] + ys.gap2[v] < limit * limit * SLACK);
            // [`Slopes::may_fall`] at the texel's own centres.
            let falls = !self.falls_only || Slopes::admits(m, xs.fall[u], ys.fall[v]);
            passed |= ((near & falls) as u16) << k;
        }
        passed
    }

    /// Block copy `node`'s [`Lines`] seen from the columns and the rows of `rect`.
    #[inline(always)]
    fn lines(&self, node: Pending, rect: Rect) -> (Lines, Lines) {
        let (wx, wy) = &self.window;
        let block = &self.levels[node.level as usize];
        // Slopes are held (and asked) only for a rule that falls only.
        let (gx, gy) = if self.falls_only {
            let slopes = &block.slopes[block.index(node.x as usize, node.y as usize)];
            (slopes.gx, slopes.gy)
        } else {
            ([0; 2], [0; 2])
        };
        let (sw, sh) = self.size(node);
        (
            Lines::new(node.a as i64, sw, node.level, rect.w, wx, self.inverse_squares.0, gx, 3),
            Lines::new(node.b as i64, sh, node.level, rect.h, wy, self.inverse_squares.1, gy, 1),
        )
    }

    /// A small block copy `node` (level ≤ [`DIRECT`]) for each of the `live` texels (offsets
    /// from (gi, gj)): the block tested for each texel on its own ([`Search::own_tests`]),
    /// and the cells of those it passes for. Whether a bar narrowed. Kept out of line: the
    /// walk above it runs tighter without it (8.62 → 8.48 G instructions on the 512²
    /// diagonal wave, 11.57 → 11.39 G on the egg crate).
    #[inline(never)]
    fn small_block(
        &self,
        node: Pending,
        rect: Rect,
        (gi, gj): (usize, usize),
        live: &Live,
        best: &mut [Best; TILE * TILE],
    ) -> bool {
        let level = node.level as usize;
        let mut narrowed = false;
        let (xs, ys) = self.lines(node, rect);
        let passed = self.own_tests(node, (&xs, &ys), live, best);
        if passed == 0 {
            return false;
        }
        let (cx, cy) = (node.a as i64, node.b as i64);
        let cells = &self.levels[0];
        let span = 1usize << level;
        let (x0, y0) = (node.x as usize * span, node.y as usize * span);
        for k in each_bit(passed) {
            let ((u, v), dp) = live.at[k];
            let (x, y) = ((xs.lo[u], xs.hi[u]), (ys.lo[v], ys.hi[v]));
            let best = &mut best[k];
            // A block lying wholly on the texel's strips is refuted first by its cells' strip
            // parts taken together: the cells of most blocks that reach here on smooth fields.
            if level == 1 && self.falls_only && self.block_off_strip(node, x, y, dp, best.bar) {
                continue;
            }
            // Then its cells, each by its own lower bound as `lower` would test it
            // at level 0 (its subset's depth by the side of the texel it lies on,
            // a cell lying wholly on one side along each axis), and only those that
            // pass by the rule.
            let (u, v) = (u as i64, v as i64);
            let apex = Apex { i: gi + u as usize, j: gj + v as usize, depth: dp };
            for b in y.0..y.1 {
                // Whole texels between the texel and the cell: b or −b − 1.
                let gb = (b ^ (b >> 63)) as f64;
                let row = y0 + (b - (cy - v)) as usize;
                for a in x.0..x.1 {
                    let column = x0 + (a - (cx - u)) as usize;
                    let cell = cells.index(column, row);
                    let m = cells.min[cell][self.subset_of[6 * (a >= 0) as usize + 2 * (b >= 0) as usize]];
                    let ga = (a ^ (a >> 63)) as f64;
                    let dist2 = ga * ga * self.inverse_squares.0 + gb * gb * self.inverse_squares.1;
                    if !may_narrow(dist2, dp - depth_of(m), best.bar) {
                        continue;
                    }
                    if let Some(strip) = Strip::of(a, b).filter(|_| self.falls_only) {
                        if self.off_strip(strip, (ga, gb), (column, row), dp, best.bar) {
                            continue;
                        }
                    }
                    narrowed |= best.offer(self.rule.bound(self.cells, apex, a, b, best.bar), (a, b));
                }
            }
        }
        narrowed
    }

    /// Whether cell `k` (by rows), on `strip` from a texel at depth `dp` and `gaps` whole
    /// texels from it along x and y, cannot narrow its cone below `bar` by the part of it
    /// that may fall away from the texel ([`CellBound::strip_depth`]): that part begins
    /// further along the strip. Kept out of line: inlined, it slowed the loop it is asked in
    /// more than it saved.
    #[inline(never)]
    fn off_strip(&self, strip: usize, (ga, gb): (f64, f64), cell: (usize, usize), dp: f64, bar: f64) -> bool {
        let (depth, beyond) = self.strip_depth(cell, strip);
        let (ga, gb) = if Strip::ALL[strip].rows { (ga + beyond, gb) } else { (ga, gb + beyond) };
        let dist2 = ga * ga * self.inverse_squares.0 + gb * gb * self.inverse_squares.1;
        !may_narrow(dist2, dp - depth, bar)
    }

    /// Whether the 2 × 2 cells of block `node` (level 1), whose offsets from a texel at depth
    /// `dp` are `x` and `y`, all lie on the texel's strips along one side of its row or
    /// column, and cannot narrow its cone below `bar` by any of their strip parts: the least
    /// of the parts' depths, and the least of where they begin along the strip from the
    /// block's near edge (its cells' own [`Search::off_strip`] tests, each weakened to the
    /// block's least). Across the strip the gap is 0: a block's two rows or columns on a
    /// strip include one of the two on the texel's row or column.
    #[inline(always)]
    fn block_off_strip(&self, node: Pending, x: (i64, i64), y: (i64, i64), dp: f64, bar: f64) -> bool {
        if x.1 - x.0 != 2 || y.1 - y.0 != 2 {
            return false;
        }
        // Along the strip and across it: offsets of the block's first cell, and whether rows.
        let (along, across, rows) = if (-2..=0).contains(&y.0) {
            (x.0, y.0, true)
        } else if (-2..=0).contains(&x.0) {
            (y.0, x.0, false)
        } else {
            return false;
        };
        let ahead = if along >= Strip::REACH {
            true
        } else if along + 1 < -Strip::REACH {
            false
        } else {
            return false;
        };
        let place = (!rows as usize) * 6 + (ahead as usize) * 3 + (across + 2) as usize;
        let (depth, start) = self.block_strip_part(node, place);
        // Whole texels from the texel to the block's near edge along the strip.
        let near = if ahead { along } else { -along - 2 } as f64 + start;
        let dist2 = near * near * if rows { self.inverse_squares.0 } else { self.inverse_squares.1 };
        !may_narrow(dist2, dp - depth, bar)
    }

    /// Block `node`'s (level 1) least strip part at placement `place` (rows or columns,
    /// ahead or behind, the across offset of its first row or column: −2, −1 or 0), computed
    /// from its four cells' parts the first time it is asked for: the least depth and the
    /// least start measured from the block's near edge.
    #[inline(always)]
    fn block_strip_part(&self, node: Pending, place: usize) -> (f64, f64) {
        let slot = &self.block_strips[node.y as usize * self.levels[1].w + node.x as usize][place];
        let mut held = slot.load(Ordering::Relaxed);
        if held == 0 {
            held = self.block_strip_held(node, place);
            slot.store(held, Ordering::Relaxed);
        }
        decode_strip_part(held)
    }

    /// [`Search::block_strip_part`] as held ([`encode_strip_part`]), from the cells' parts.
    #[inline(never)]
    fn block_strip_held(&self, node: Pending, place: usize) -> u16 {
        let (rows, ahead, across) = (place < 6, place % 6 >= 3, (place % 3) as i64 - 2);
        // The offset from a texel of the block's first cell in this placement, the nearest
        // along the strip: every cell's strip is then the one `Strip::of` gives it.
        let along = if ahead { Strip::REACH } else { -Strip::REACH - 2 };
        let (a0, b0) = if rows { (along, across) } else { (across, along) };
        let (mut units, mut start) = (u16::MAX, u16::MAX);
        for r in 0..2 {
            for c in 0..2 {
                let strip = Strip::of(a0 + c, b0 + r).expect("a placement lies on the strips");
                // Whole texels from the block's near edge along the strip.
                let off = if rows { c } else { r };
                let off = if ahead { off } else { 1 - off };
                let part = self
                    .strip_held((node.x as usize * 2 + c as usize, node.y as usize * 2 + r as usize), strip);
                if part != NO_PART {
                    let (u, eighths) = unpack_strip_part(part);
                    units = units.min(u);
                    start = start.min(off as u16 * 8 + eighths);
                }
            }
        }
        if units == u16::MAX {
            NO_PART
        } else {
            pack_strip_part(units, start.min(7))
        }
    }

    /// The [`CellBound::strip_depth`] of cell `k` (by rows) on strip `strip`, computed the
    /// first time it is asked for (by whichever worker asks: they compute the same).
    #[inline]
    fn strip_depth(&self, cell: (usize, usize), strip: usize) -> (f64, f64) {
        decode_strip_part(self.strip_held(cell, strip))
    }

    /// [`Search::strip_depth`] as held ([`encode_strip_part`]).
    #[inline]
    fn strip_held(&self, (column, row): (usize, usize), strip: usize) -> u16 {
        let k = row * self.d.width + column;
        let slot = &self.strips[k][strip];
        let mut held = slot.load(Ordering::Relaxed);
        if held == 0 {
            held = encode_strip_part(self.rule.strip_depth(self.cells, k, Strip::ALL[strip]));
            slot.store(held, Ordering::Relaxed);
        }
        held
    }

    /// The cells a block has along x and y (the last of a row or column may be narrower).
    #[inline(always)]
    fn size(&self, node: Pending) -> (i64, i64) {
        let span = 1usize << node.level;
        let (w, h) = (self.d.width, self.d.height);
        (
            (((node.x as usize + 1) * span).min(w) - node.x as usize * span) as i64,
            (((node.y as usize + 1) * span).min(h) - node.y as usize * span) as i64,
        )
    }

    /// One axis of a block's copy seen from a group of texels: its `size` cells from the
    /// first at offset `a` from the group's first texel, the group's texels up to `extra`
    /// further along; None when none of its cells lies in a texel's window.
    #[inline(always)]
    fn axis(
        a: i64,
        size: i64,
        level: u32,
        extra: i64,
        window: &std::ops::Range<i64>,
        scale: f64,
    ) -> Option<Axis> {
        let (lo, hi) = (a.max(window.start), (a + size).min(window.end + extra));
        if lo >= hi {
            return None;
        }
        // Texel k sees the block's cells at offsets [lo − k, hi − k), k in 0..=extra.
        let side = if lo - extra >= 0 {
            2
        } else if hi <= 0 {
            0
        } else {
            1
        };
        // The least gap over the group, in whole texels: max(lo − extra, −hi, 0).
        let gap = (lo - extra).max(-hi).max(0) as f64;
        let half = (1i64 << level) as f64 / 2.0;
        Some(Axis { side, gap2: gap * gap * scale, centre: a as f64 + half, extra: extra as f64 })
    }

    /// A block's copy in the pyramid (`block` at `at`) seen from a group along its two
    /// axes: the square of its lower bound for every texel of the group (distance over the
    /// rise of its shallowest cell among those of the subset that can constrain them from
    /// where it lies), None when it cannot narrow the cone of any.
    #[inline(always)]
    fn lower(&self, (block, at): (&Level, usize), x: Axis, y: Axis, group: Group) -> Option<f64> {
        let shallowest = depth_of(block.min[at][self.subset_of[x.side * 3 + y.side]]);
        self.lower_with(shallowest, (block, at), x, y, group)
    }

    /// [`Search::lower`] with the depth of the block's shallowest cell in the subset its
    /// axes' sides pick already read.
    #[inline(always)]
    fn lower_with(
        &self,
        shallowest: f64,
        (block, at): (&Level, usize),
        x: Axis,
        y: Axis,
        group: Group,
    ) -> Option<f64> {
        let (rise, dist2) = (group.depth - shallowest, x.gap2 + y.gap2);
        if !may_narrow(dist2, rise, group.bar) {
            return None;
        }
        if self.falls_only
            && !block.slopes[at].may_fall((x.centre - x.extra, x.centre), (y.centre - y.extra, y.centre))
        {
            return None;
        }
        Some(dist2 / (rise * rise))
    }

    /// The axes of a block copy `node` seen from a group.
    #[inline(always)]
    fn axes(&self, node: Pending, extra: (i64, i64)) -> Option<(Axis, Axis)> {
        let (sw, sh) = self.size(node);
        let (wx, wy) = &self.window;
        let x = Self::axis(node.a as i64, sw, node.level, extra.0, wx, self.inverse_squares.0)?;
        let y = Self::axis(node.b as i64, sh, node.level, extra.1, wy, self.inverse_squares.1)?;
        Some((x, y))
    }

    /// [`Search::lower`] of a block copy `node`.
    #[inline(always)]
    fn lower_node(&self, node: Pending, group: Group) -> Option<f64> {
        let (x, y) = self.axes(node, group.extra)?;
        let level = &self.levels[node.level as usize];
        self.lower((level, level.index(node.x as usize, node.y as usize)), x, y, group)
    }
}

/// Whether a block or cell whose least squared distance from a group is `dist2` (texture
/// units) and whose shallowest cell rises `rise` above the deepest texel may narrow a cone
/// whose bar is `bar`: the search's one pruning test, squares compared with [`SLACK`].
#[inline(always)]
fn may_narrow(dist2: f64, rise: f64, bar: f64) -> bool {
    let limit = bar * rise;
    rise > 0.0 && dist2 < limit * limit * SLACK
}

/// One axis of a block's copy seen from a group ([`Search::axis`]): the side of the group
/// it lies on (0, 1 straddling, 2), the square of its least gap from the group in texture
/// units, its nominal centre and the group's extent along the axis.
#[derive(Clone, Copy)]
struct Axis {
    side: usize,
    gap2: f64,
    centre: f64,
    extra: f64,
}

/// One axis of a block's copy seen from each column (or row) of a rectangle on its own
/// ([`Search::own_tests`]): per column, what [`Search::axis`] gives a group of one — the
/// offsets [lo, hi) of the block's cells, the side it lies on (times `weight`, so that
/// the x and y sides add to the index of [`Search::subset_of`]), the square of its gap,
/// infinite where the window holds none of its cells — and the most the block's slopes
/// along this axis take toward the column ([`Slopes::may_fall`]'s term for it).
#[derive(Clone, Copy)]
struct Lines {
    lo: [i64; TILE],
    hi: [i64; TILE],
    side: [usize; TILE],
    gap2: [f64; TILE],
    fall: [f64; TILE],
}

impl Lines {
    /// The `size` cells of a block of `level` from offset `a` of the rectangle's first
    /// column, seen from its first `count` columns; `g`: the block's least and most slope
    /// along the axis.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn new(
        a: i64,
        size: i64,
        level: u32,
        count: usize,
        window: &std::ops::Range<i64>,
        scale: f64,
        g: [i16; 2],
        weight: usize,
    ) -> Lines {
        let mut lines =
            Lines { lo: [0; TILE], hi: [0; TILE], side: [0; TILE], gap2: [0.0; TILE], fall: [0.0; TILE] };
        let half = (1i64 << level) as f64 / 2.0;
        for u in 0..count.min(TILE) {
            let a = a - u as i64;
            // [`Search::axis`] for a group of one, written out with the offsets it leaves out
            // (through it, with its Option, the 512² egg crate took 1 % more instructions).
            let (lo, hi) = (a.max(window.start), (a + size).min(window.end));
            let side = if lo >= 0 {
                2
            } else if hi <= 0 {
                0
            } else {
                1
            };
            let gap = lo.max(-hi).max(0) as f64;
            let c = a as f64 + half;
            lines.lo[u] = lo;
            lines.hi[u] = hi;
            lines.side[u] = side * weight;
            lines.gap2[u] = if lo < hi { gap * gap * scale } else { f64::INFINITY };
            lines.fall[u] = Slopes::most(g, (c, c));
        }
        lines
    }
}

/// The conservative bound: a cell reaching shallower than the apex bounds the cone by its
/// distance over that rise; one of the four cells around the apex (distance 0) by the
/// steepest gradient of its patch.
pub struct Conservative;

impl CellBound for Conservative {
    fn bound(&self, cells: &Cells, p: Apex, a: i64, b: i64, _best: f64) -> f64 {
        let k = cells.index(p.i, p.j, a, b);
        let dp = p.depth;
        let rise = dp - cells.min(k);
        if rise <= 0.0 {
            return MAX_RATIO;
        }
        let (gx, gy) = (gap(a as f64, a as f64 + 1.0), gap(b as f64, b as f64 + 1.0));
        if gx == 0.0 && gy == 0.0 {
            apex_cell_bound(cells.corners(k), rise, (cells.width, cells.height))
        } else {
            (cells.distance(gx, gy) / rise).min(MAX_RATIO)
        }
    }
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

    /// The search's ratios against the brute force's: each is a real candidate (never below
    /// the exact minimum) and stored as the same byte.
    pub fn assert_same_map(fast: &[f64], brute: &[f64], name: &str) {
        assert_eq!(fast.len(), brute.len());
        for (k, (f, b)) in fast.iter().zip(brute).enumerate() {
            assert!(f >= b, "{name}: texel {k}: {f} below the exact {b}");
            assert_eq!(super::stored(*f), super::stored(*b), "{name}: texel {k}: {f} vs exact {b}");
        }
    }

    /// Ratios stored as the same bytes as the brute force's (what the map holds; the
    /// transforms keep only the byte, returning the least ratio stored as it).
    pub fn assert_same_bytes(fast: &[f64], brute: &[f64], name: &str) {
        assert_eq!(fast.len(), brute.len());
        for (k, (f, b)) in fast.iter().zip(brute).enumerate() {
            assert_eq!(super::stored(*f), super::stored(*b), "{name}: texel {k}: {f} vs exact {b}");
        }
    }

    /// Fields with many cells on the texels' strips ([`super::Strip`]): a random one and a
    /// wave along the diagonal, whose near ties lie along them.
    pub fn strip_fields() -> Vec<(&'static str, HeightMap)> {
        let tau = std::f64::consts::TAU;
        let diagonal = field(24, 24, |u, v| 0.5 + 0.45 * (tau * (u + v)).sin());
        vec![("random 16²", random(16, 16, 5)), ("diagonal wave 24²", diagonal)]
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

#[cfg(test)]
mod tests {
    use super::samples::strip_fields;
    use super::{byte_of, depth_of, Apex, CellBound, Cells, Pending, Pyramid, Search, Strip, MAX_RATIO};
    use crate::assets::{DepthField, HeightMap};

    #[test]
    fn the_cells_hold_the_depths_of_the_field_bit_for_bit() {
        // The table is filled at compile time; the fields divide at run time.
        for k in 0..=255u8 {
            let v = std::hint::black_box(k as f64) / 255.0;
            assert_eq!(depth_of(k).to_bits(), v.to_bits(), "byte {k}");
            assert_eq!(byte_of(v), k);
        }
        let h = HeightMap { width: 3, height: 2, data: vec![0.0, 0.25, 0.5, 0.75, 1.0, 0.1] };
        let d = DepthField::from_height(&h);
        let cells = super::Cells::new(&d);
        for k in 0..6 {
            let (i, j) = (k % 3, k / 3);
            let expect = [d.texel(i, j), d.texel(i + 1, j), d.texel(i, j + 1), d.texel(i + 1, j + 1)];
            assert_eq!(cells.corners(k as usize), expect, "cell {k}");
            assert_eq!(cells.min(k as usize), expect.iter().copied().fold(1.0, f64::min));
        }
    }

    /// The relaxed rule's search over each of the strip fields, for `check` (the field's
    /// name, its cells and the search).
    fn on_strip_fields(
        mut check: impl FnMut(&str, &Cells, &Search<'_, crate::assets::bakers::relaxed_cone::Relaxed>),
    ) {
        use crate::assets::bakers::relaxed_cone::Relaxed;
        for (name, h) in strip_fields() {
            let d = DepthField::from_height(&h);
            let cells = Cells::new(&d);
            let pyramid = Pyramid::new(&cells, &Relaxed.subsets(), true);
            check(name, &cells, &Search::new(&d, &cells, &Relaxed, &pyramid));
        }
    }

    /// Every texel of the square field `d` and every copy in its `window` of every block of
    /// `level`: the texel as an apex and the block copy, by its first cell's offset from it.
    fn each_block_copy(
        d: &DepthField,
        (wx, wy): &(std::ops::Range<i64>, std::ops::Range<i64>),
        level: u32,
        mut visit: impl FnMut(Apex, Pending),
    ) {
        let (n, span) = (d.width as i64, 1i64 << level);
        for j in 0..d.height {
            for i in 0..d.width {
                let apex = Apex { i, j, depth: d.data[j * d.width + i] };
                for b in wy.clone().filter(|b| (j as i64 + b).rem_euclid(n) % span == 0) {
                    for a in wx.clone().filter(|a| (i as i64 + a).rem_euclid(n) % span == 0) {
                        let (x, y) =
                            ((i as i64 + a).rem_euclid(n) / span, (j as i64 + b).rem_euclid(n) / span);
                        let node =
                            Pending { key: 0.0, level, x: x as u32, y: y as u32, a: a as i32, b: b as i32 };
                        visit(apex, node);
                    }
                }
            }
        }
    }

    #[test]
    fn a_block_on_a_strip_is_refuted_only_where_none_of_its_cells_bounds_the_cone() {
        // The search skips a 2 × 2 block lying wholly on a texel's strips by the least of its
        // cells' strip parts: for every texel and every such copy of a block, at the bar of
        // the least bound its cells put on the texel's cone (just above it), the block must not
        // be skipped; below that bar it may be, and on these fields often is.
        use crate::assets::bakers::relaxed_cone::Relaxed;
        on_strip_fields(|name, cells, search| {
            let (mut on_strips, mut skipped) = (0, 0);
            let (wx, wy) = &search.window;
            each_block_copy(search.d, &search.window, 1, |apex, node| {
                let (a, b, (i, j)) = (node.a as i64, node.b as i64, (apex.i, apex.j));
                if search.axes(node, (0, 0)).is_none() {
                    return;
                }
                let (x, y) = ((a, (a + 2).min(wx.end)), (b, (b + 2).min(wy.end)));
                if Strip::of(a, b).is_none() || Strip::of(a + 1, b + 1).is_none() {
                    return;
                }
                let least = [(0, 0), (1, 0), (0, 1), (1, 1)]
                    .map(|(c, r)| Relaxed.bound(cells, apex, a + c, b + r, MAX_RATIO))
                    .into_iter()
                    .fold(MAX_RATIO, f64::min);
                if least < MAX_RATIO {
                    assert!(
                        !search.block_off_strip(node, x, y, apex.depth, least * (1.0 + 1e-6)),
                        "{name}: texel ({i}, {j}), block at ({a}, {b}) skipped, a cell bounds it at {least}"
                    );
                }
                on_strips += 1;
                skipped += search.block_off_strip(node, x, y, apex.depth, least) as usize;
            });
            assert!(skipped * 4 > on_strips, "{name}: {skipped} of {on_strips} blocks on strips skipped");
        });
    }

    #[test]
    fn a_block_is_refuted_by_its_slants_only_where_none_of_its_cells_bounds_the_cone() {
        // For every texel alone and every copy of every 4 × 4 block in its window, at a bar
        // just above the least bound the block's cells put on its cone, the slants must not
        // refute the block; at that least itself they may, and on these fields often do.
        use super::{Best, Live, Rect, SLANTED, TILE};
        use crate::assets::bakers::relaxed_cone::Relaxed;
        on_strip_fields(|name, cells, search| {
            let slants = search.slants.as_ref().expect("the relaxed rule has squares");
            let (mut tried, mut refuted) = (0, 0);
            let rect = Rect { u0: 0, v0: 0, w: 1, h: 1 };
            each_block_copy(search.d, &search.window, SLANTED as u32, |apex, node| {
                let (a, b, (i, j)) = (node.a as i64, node.b as i64, (apex.i, apex.j));
                let live = Live { bits: 1, at: [((0, 0), apex.depth); TILE * TILE] };
                let (sw, sh) = search.size(node);
                let least = (0..sh)
                    .flat_map(|r| (0..sw).map(move |c| (c, r)))
                    .map(|(c, r)| Relaxed.bound(cells, apex, a + c, b + r, MAX_RATIO))
                    .fold(MAX_RATIO, f64::min);
                let at = |bar: f64| {
                    let best = [Best { ratio: bar, bar, by: None }; TILE * TILE];
                    slants.refute(node, (sw, sh), rect, &live, &best)
                };
                if least < MAX_RATIO {
                    assert!(
                        !at(least * (1.0 + 1e-6)),
                        "{name}: texel ({i}, {j}), block at ({a}, {b}) refuted, a cell bounds it at {least}"
                    );
                }
                tried += 1;
                refuted += at(least) as usize;
            });
            assert!(refuted * 4 > tried, "{name}: {refuted} of {tried} blocks refuted");
        });
    }

    #[test]
    fn the_bands_cover_every_row_once_in_whole_tiles_and_narrow_toward_the_end() {
        use super::{band_rows, BAND, TILE};
        for workers in 1..=4 {
            for h in [1, 3, 4, 7, 32, 33, 100, 512, 1024, 4099] {
                let (mut rows, mut widths) = (0, Vec::new());
                while rows < h {
                    let band = band_rows(h - rows, workers);
                    assert!((1..=BAND).contains(&band), "{h} rows, {workers} workers: a band of {band}");
                    rows += band;
                    assert!(band % TILE == 0 || rows == h, "{h} rows: a band of {band} in the middle");
                    widths.push(band);
                }
                assert_eq!(rows, h, "{h} rows, {workers} workers");
                assert!(widths.windows(2).all(|p| p[1] <= p[0]), "{h} rows: {widths:?} widen");
                if h >= 2 * workers * BAND {
                    assert_eq!(widths[0], BAND, "{h} rows: {widths:?}");
                    assert!(*widths.last().unwrap() <= TILE, "{h} rows: {widths:?}");
                }
            }
        }
    }

    #[test]
    fn slopes_merged_from_the_children_hold_their_ranges_and_never_fall_below_the_corners() {
        use super::{Level, Slopes};
        use crate::assets::bakers::relaxed_cone::Relaxed;
        let mut merged_levels = 0;
        for (name, h) in super::samples::inputs().into_iter().chain(strip_fields()) {
            let d = DepthField::from_height(&h);
            let cells = Cells::new(&d);
            let pyramid = Pyramid::new(&cells, &Relaxed.subsets(), true);
            for (level, merged) in pyramid.levels.iter().enumerate().skip(Slopes::EXACT + 1) {
                // The same level filled from every corner, as the levels below are.
                let mut exact = Level {
                    w: merged.w,
                    h: merged.h,
                    min: merged.min.clone(),
                    slopes: merged.slopes.clone(),
                };
                exact.slopes.fill(Slopes::NONE);
                Slopes::fill(&cells, level, &mut exact);
                for y in 0..merged.h {
                    for x in 0..merged.w {
                        let (m, e) = (merged.slopes[merged.index(x, y)], exact.slopes[exact.index(x, y)]);
                        let at = format!("{name}: level {level} block ({x}, {y})");
                        assert_eq!((m.gx, m.gy), (e.gx, e.gy), "{at}: ranges");
                        assert!(m.m >= e.m, "{at}: merged {} below the corners' {}", m.m, e.m);
                        assert_eq!(m.m == i32::MIN, e.m == i32::MIN, "{at}: a block without slopes");
                    }
                }
                merged_levels += 1;
            }
        }
        assert!(merged_levels >= 10, "only {merged_levels} levels merged");
    }

    #[test]
    #[should_panic(expected = "no byte")]
    fn a_depth_that_is_no_byte_is_refused() {
        byte_of(0.3);
    }
}
