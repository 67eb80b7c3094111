//! The conservative cone map by distance transforms: the same map as the brute force, in
//! O(L·N²) for L distinct depth levels (at most 256), whatever the shape — on square fields
//! the baker's path, which keeps each ratio as the byte it is stored as; the pair of
//! restricted transforms below, for other fields, gives the brute force's ratios bit for
//! bit. The pyramid search of [`super::cells`] is faster on some rough fields but several
//! times slower on smooth ones.
//!
//! A cell's distance from a texel p is the distance from p to the cell's nearest corner
//! (texel centres are lattice points, cells the unit squares between them). So for a depth
//! level m, mark every lattice point q that is a corner of a cell whose shallowest corner is
//! at most m (the 3 × 3 texels around q reach m); the distance D_m(p) from p to the nearest
//! mark bounds every such cell's distance from below, and
//!
//! `c(p) = min over levels m < d_p of D_m(p) / (d_p − m)`,
//!
//! each term a real cell's bound or above one, and the least term the least bound — except
//! for the four cells around p, which the conservative rule bounds by their slope, not their
//! distance 0. Marks within one texel (Chebyshev) of p can come from those cells, so D_m
//! counts only marks two or more texels away along x or along y — two separable distance
//! transforms, each a restricted scan along one axis then a lower envelope of parabolas
//! along the other (Felzenszwalb & Huttenlocher 2012) — and the 16 cells with a corner within
//! one texel of p are evaluated exactly as the brute force does. Distances are the integers
//! H²·dx² + W²·dy² (texture units times W·H, squared) and the division is the brute force's,
//! so the ratios are bit for bit its own. The field tiles: scans and envelopes run over the
//! repeated rows and columns.

use rayon::prelude::*;

use super::cells::Conservative;
use super::cells::{
    apex_cell_bound, byte_of, depth_of, floors, offsets, shallowest, stored, Apex, CellBound, Cells,
    MAX_RATIO,
};
use super::Progress;
use crate::assets::DepthField;

const FAR: i64 = i64::MAX / 4;

/// Along one periodic line of `n` marks: for each position x, the least `weight · t²` over
/// marked positions at offset t from x with |t| ≥ 2 (any copy), or FAR.
fn scan_two_away(marks: &[bool], weight: i64, out: &mut [i64]) {
    let n = marks.len() as i64;
    // Forward over the line repeated (positions −2n …): the nearest mark at or before x − 2 …
    let mut last = i64::MIN;
    for copy in -2..1 {
        for (k, &mark) in marks.iter().enumerate() {
            let e = copy * n + k as i64;
            if mark {
                last = e;
            }
            let x = e + 2;
            if (0..n).contains(&x) {
                out[x as usize] = if last == i64::MIN { FAR } else { x - last };
            }
        }
    }
    // … then backward: the nearest at or after x + 2; keep the nearer, squared and weighted.
    let mut next = i64::MAX;
    for copy in (0..3).rev() {
        for (k, &mark) in marks.iter().enumerate().rev() {
            let e = copy * n + k as i64;
            if mark {
                next = e;
            }
            let x = e - 2;
            if (0..n).contains(&x) {
                let t = out[x as usize].min(if next == i64::MAX { FAR } else { next - x });
                out[x as usize] = if t >= FAR { FAR } else { weight * t * t };
            }
        }
    }
}

/// Scratch for [`Envelope::fill`], kept per thread: a line's parabolas below the cut, and
/// those of the lower envelope (vertex, f + w·r²).
#[derive(Default)]
struct Envelope {
    points: Vec<(i64, i64)>,
    /// The envelope's parabolas left to right, (vertex, lifted value): the first `len`.
    env: Vec<(i64, i64)>,
    len: usize,
}

impl Envelope {
    /// Along one periodic line f of n positions: into `out[x]`, the least
    /// `f[r] + weight · (x − r)²` over every r (the nearest copy of each is within n/2 of
    /// x) with `f[r] < cut`, or FAR where that least is not below `cut` (pass FAR for no
    /// cut): exactly the least over every r wherever it is below `cut`, so callers that
    /// need only small distances leave the rest of the parabolas out. The lower envelope of
    /// parabolas (Felzenszwalb & Huttenlocher), in integers: parabola v leaves the envelope
    /// when the one after it overtakes it no later than it overtook the one before,
    /// compared by cross-multiplying.
    fn fill<T: Copy + Into<i64>>(&mut self, f: &[T], weight: i64, cut: i64, out: &mut [i64]) {
        let n = f.len() as i64;
        self.build(f, weight, cut, (0, n - 1));
        self.write(weight, cut, out);
    }

    /// The lower envelope of the parabolas of f below `cut` (as [`Envelope::fill`]) that
    /// can come below it somewhere in `lo..=hi` (a stretch of the periodic line), for
    /// [`Envelope::write`] or [`Envelope::at`].
    fn build<T: Copy + Into<i64>>(&mut self, f: &[T], weight: i64, cut: i64, (lo, hi): (i64, i64)) {
        let n = f.len() as i64;
        // Copies beyond the cut's reach (weight · t² ≥ cut) cannot come below it anywhere.
        let reach = ((cut as f64 / weight as f64).sqrt().ceil() as i64).saturating_add(1);
        let half = (n / 2 + 1).min(reach);
        self.points.clear();
        // The columns within reach of the stretch: where they span less than the line, each
        // once, at its offset along the stretch (r may lie outside 0..n), no copies needed;
        // else every column, with copies either side.
        let (from, to) = (lo - reach, hi + reach);
        // As parts of the line, each read at its offset plus a shift: the whole line (and
        // `half` copies), or the stretch's parts before 0, within the line and past its end.
        let (parts, copies) = if to - from + 1 >= n {
            ([(0..0, 0), (0..n, 0), (0..0, 0)], half)
        } else {
            ([(from..0, n), (from.max(0)..to.min(n - 1) + 1, 0), (n..to + 1, -n)], 0)
        };
        for (part, shift) in parts {
            for r in part {
                let fr: i64 = f[(r + shift) as usize].into();
                if fr < cut && fr < FAR {
                    self.points.push((r, fr));
                }
            }
        }
        // The cross products fit in 64 bits when every lifted value (below cut + weight · r²)
        // times a span of vertices does; else 128.
        let lifted_bound = cut.min(FAR) as i128 + weight as i128 * ((n + half) as i128).pow(2);
        if lifted_bound * (n + 2 * half) as i128 * 2 < i64::MAX as i128 {
            self.lower::<false>(n, weight, copies);
        } else {
            self.lower::<true>(n, weight, copies);
        }
    }

    /// The envelope's least value at each of `xs` (ascending) into `out`, FAR where it is
    /// empty: parabola j + 1 takes over from j at x once it is no higher there (consecutive
    /// parabolas of the envelope cross once, the later one below to the right), so the
    /// parabola that holds x is found by comparing values, no breakpoint divided out; and
    /// as that test is true for every j before the holder and false from it on, by
    /// galloping from the last x's holder — one test where x's are dense, a logarithm of
    /// the parabolas passed where they are sparse.
    fn at(&self, xs: impl Iterator<Item = u32>, weight: i64, out: &mut [i64]) {
        let env = &self.env[..self.len];
        if env.is_empty() {
            out.fill(FAR);
            return;
        }
        let last = env.len() - 1;
        let mut k = 0;
        for (o, x) in out.iter_mut().zip(xs) {
            let x = x as i64;
            // Parabola j at x is h_j − w·v_j² + w·(x − v_j)² = (h_j − 2w·v_j·x) + w·x²:
            // the parabolas are compared without the term they share.
            let slope = 2 * weight * x;
            let value = |j: usize| env[j].1 - env[j].0 * slope;
            let passed = |j: usize| value(j + 1) <= value(j);
            if k < last && passed(k) {
                // passed(lo) holds; the holder is in lo + 1 ..= hi.
                let (mut lo, mut hi, mut step) = (k, last, 1);
                while lo + step < last {
                    if !passed(lo + step) {
                        hi = lo + step;
                        break;
                    }
                    lo += step;
                    step *= 2;
                }
                while hi - lo > 1 {
                    let mid = (lo + hi) / 2;
                    if passed(mid) {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                k = hi;
            }
            *o = value(k) + weight * x * x;
        }
    }

    /// The envelope of `points` with copies `half` either side (none if 0: the points lie
    /// along a stretch shorter than the line), cross products in 128 bits if `WIDE`.
    fn lower<const WIDE: bool>(&mut self, n: i64, weight: i64, half: i64) {
        let Envelope { points, env, len } = self;
        // Room for every point and its copies.
        if env.len() <= points.len() * 3 {
            env.resize(points.len() * 3 + 1, (0, 0));
        }
        *len = 0;
        let mut add = |r: i64, fr: i64| push::<WIDE>(env, len, r, fr + weight * r * r);
        if half == 0 {
            for &(r, fr) in points.iter() {
                add(r, fr);
            }
            return;
        }
        // The points within `half` of the line's end, one tile to the left; all of them;
        // those within `half` of its start, one tile to the right.
        let tail = points.partition_point(|&(r, _)| r < n - half);
        let head = points.partition_point(|&(r, _)| r < half);
        for &(r, fr) in &points[tail..] {
            add(r - n, fr);
        }
        for &(r, fr) in points.iter() {
            add(r, fr);
        }
        for &(r, fr) in &points[..head] {
            add(r + n, fr);
        }
    }

    /// The envelope's values below `cut` into `out`, FAR elsewhere: parabola k is the least
    /// from the first x where it is no higher than parabola k − 1,
    /// (h_k − h_{k−1}) / (2·weight·(v_k − v_{k−1})) rounded up, to where k + 1 takes over.
    fn write(&self, weight: i64, cut: i64, out: &mut [i64]) {
        let env = &self.env[..self.len];
        let n = out.len() as i64;
        out.fill(FAR);
        let mut from = 0;
        for (k, &(v, h)) in env.iter().enumerate() {
            let to = match env.get(k + 1) {
                None => n,
                Some(&(v1, h1)) => ceil_div_within(h1 - h, 2 * weight * (v1 - v), n),
            };
            let base = h - weight * v * v;
            for x in from..to {
                let value = base + weight * (x - v) * (x - v);
                if value < cut {
                    out[x as usize] = value;
                }
            }
            from = to;
        }
    }
}

/// Adds parabola (r, lifted hr) to the envelope `env[..len]`'s right end, first popping
/// those it hides: v while r overtakes v at or before v overtook the one before it.
#[inline(always)]
fn push<const WIDE: bool>(env: &mut [(i64, i64)], len: &mut usize, r: i64, hr: i64) {
    let mut k = *len;
    assert!(k < env.len(), "room for one more parabola");
    while k >= 2 {
        let ((u, hu), (v, hv)) = (env[k - 2], env[k - 1]);
        let pop = if WIDE {
            (hr - hv) as i128 * (v - u) as i128 <= (hv - hu) as i128 * (r - v) as i128
        } else {
            (hr - hv) * (v - u) <= (hv - hu) * (r - v)
        };
        if !pop {
            break;
        }
        k -= 1;
    }
    env[k] = (r, hr);
    *len = k + 1;
}

/// ⌈num / den⌉ clamped to 0..=n, for den > 0: estimated in floating point (a division of
/// integers is several times slower), then made exact in integers.
fn ceil_div_within(num: i64, den: i64, n: i64) -> i64 {
    if num <= 0 {
        return 0;
    }
    // Truncated, plus one: at or above the quotient rounded up (f64::ceil is a library call
    // on the baseline x86-64 target).
    let estimate = num as f64 / den as f64;
    if estimate > (n + 1) as f64 {
        return n;
    }
    let (num, den) = (num as i128, den as i128);
    let mut q = estimate as i64 as i128 + 1;
    while q > 0 && (q - 1) * den >= num {
        q -= 1;
    }
    while q * den < num {
        q += 1;
    }
    (q as i64).min(n)
}

/// The 3 × 3 texels around each texel of row `j`, left to right (`[row][column]`, offsets
/// −1 to 1, wrapped).
fn windows(d: &DepthField, j: usize) -> impl Iterator<Item = [[f64; 3]; 3]> + '_ {
    let (w, h) = (d.width, d.height);
    let before = |k: usize, n: usize| if k == 0 { n - 1 } else { k - 1 };
    let after = |k: usize, n: usize| if k + 1 == n { 0 } else { k + 1 };
    let rows = [before(j, h), j, after(j, h)].map(|r| &d.data[r * w..(r + 1) * w]);
    (0..w).map(move |i| {
        let columns = [before(i, w), i, after(i, w)];
        rows.map(|row| columns.map(|c| row[c]))
    })
}

/// Per lattice point (texel) q: the shallowest corner of the four cells around it, the
/// shallowest of the 3 × 3 texels around q.
fn reach(d: &DepthField) -> Vec<f64> {
    let w = d.width;
    let mut reach = vec![0.0; w * d.height];
    reach.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
        for (r, t) in row.iter_mut().zip(windows(d, j)) {
            *r = t.iter().flatten().fold(f64::INFINITY, |m, &v| m.min(v));
        }
    });
    reach
}

/// Per texel p: the bound the four cells around it put on its cone, by their slope
/// ([`apex_cell_bound`], what the brute force computes for them). A cell's slope does not
/// depend on the apex, only whether it reaches above it does, so each cell's bound is
/// computed once (per band of rows, with the row of cells below the band) and each texel
/// takes the least of its four cells' that reach above it.
fn apex_bounds(d: &DepthField) -> Vec<f64> {
    const BAND: usize = 32;
    let (w, h) = (d.width, d.height);
    let mut best = vec![MAX_RATIO; w * h];
    best.par_chunks_mut(w * BAND).enumerate().for_each(|(b, band)| {
        let j0 = b * BAND;
        let rows = band.len() / w;
        // Cells of rows j0 − 1 … j0 + rows − 1 (cell (i, j): texels i, i + 1 of rows j, j + 1,
        // wrapped): their shallowest corner and their bound where they reach above an apex.
        let mut cells = vec![(0.0, 0.0); w * (rows + 1)];
        for (r, row) in cells.chunks_mut(w).enumerate() {
            let j = (j0 + r + h - 1) % h;
            let (lo, hi) = (&d.data[j * w..(j + 1) * w], &d.data[(j + 1) % h * w..((j + 1) % h + 1) * w]);
            for (i, cell) in row.iter_mut().enumerate() {
                let k = if i + 1 == w { 0 } else { i + 1 };
                let corners = [lo[i], lo[k], hi[i], hi[k]];
                *cell = (shallowest(corners), apex_cell_bound(corners, 1.0, (w, h)));
            }
        }
        for (r, out) in band.chunks_mut(w).enumerate() {
            let (below, here) = (&cells[r * w..(r + 1) * w], &cells[(r + 1) * w..(r + 2) * w]);
            let depths = &d.data[(j0 + r) * w..(j0 + r + 1) * w];
            for (i, (slot, &dp)) in out.iter_mut().zip(depths).enumerate() {
                // The cells at offsets (−1, −1), (0, −1), (−1, 0), (0, 0).
                let left = if i == 0 { w - 1 } else { i - 1 };
                for &(top, bound) in [&below[left], &below[i], &here[left], &here[i]] {
                    if dp - top > 0.0 {
                        *slot = slot.min(bound);
                    }
                }
            }
        }
    });
    best
}

/// The depth levels the transforms run at: the distinct reaches above the deepest texel.
fn levels(d: &DepthField, reach: &[f64]) -> Vec<f64> {
    let deepest = d.data.iter().copied().fold(0.0, f64::max);
    let mut levels: Vec<f64> = reach.iter().copied().filter(|&m| m < deepest).collect();
    levels.sort_by(f64::total_cmp);
    levels.dedup();
    levels
}

/// How many distance transforms [`cone_ratios_by_distance`] would run on `d`.
pub fn level_count(d: &DepthField) -> usize {
    levels(d, &reach(d)).len()
}

/// The cone ratios of the brute force, by distance transforms (`cells` = `Cells::new(d)`).
pub fn cone_ratios_by_distance(d: &DepthField, cells: &Cells, progress: &Progress) -> Vec<f64> {
    let (w, h) = (d.width, d.height);
    let reach = reach(d);
    let levels = levels(d, &reach);
    // Distances in texture units · W·H, squared: H²·dx² + W²·dy².
    let (wx, wy) = ((h * h) as i64, (w * w) as i64);
    let scale = (w * h) as f64;
    let mut best = vec![MAX_RATIO; w * h];
    progress.start(levels.len() as u64 + 1);
    let mut marks = vec![false; w * h];
    let (mut along_x, mut along_y) = (vec![FAR; w * h], vec![FAR; w * h]);
    let mut columns = vec![FAR; w * h];
    let mut column_marks = vec![false; w * h];
    let mut dist = vec![FAR; w * h];
    let (mut a_dist, mut down) = (vec![FAR; w * h], vec![FAR; w * h]);
    for &m in &levels {
        progress.advance(1);
        for (k, mark) in marks.iter_mut().enumerate() {
            *mark = reach[k] <= m;
        }
        // A: |dx| ≥ 2 — the restricted scan along each row, then the envelope down each
        // column (columns stored transposed: column i at i·H).
        along_x.par_chunks_mut(w).zip(marks.par_chunks(w)).for_each(|(out, row)| scan_two_away(row, wx, out));
        transpose(&along_x, w, h, &mut columns);
        a_dist
            .par_chunks_mut(h)
            .zip(columns.par_chunks(h))
            .for_each_init(Envelope::default, |e, (out, col)| e.fill(col, wy, FAR, out));
        // B: |dy| ≥ 2 — the restricted scan down each column, then the envelope along rows.
        transpose(&marks, w, h, &mut column_marks);
        down.par_chunks_mut(h)
            .zip(column_marks.par_chunks(h))
            .for_each(|(out, col)| scan_two_away(col, wy, out));
        transpose(&down, h, w, &mut along_y);
        dist.par_chunks_mut(w)
            .zip(along_y.par_chunks(w))
            .for_each_init(Envelope::default, |e, (out, row)| e.fill(row, wx, FAR, out));
        // dist is row-major (B); a_dist column-major (A).
        best.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
            for (i, slot) in row.iter_mut().enumerate() {
                let dp = d.data[j * w + i];
                if dp <= m {
                    continue;
                }
                let q = dist[j * w + i].min(a_dist[i * h + j]);
                // Only worth the root and divisions if it can narrow the cone (with slack).
                let limit = *slot * (dp - m) * scale;
                if q >= FAR || q as f64 > limit * limit * (1.0 + 1e-9) {
                    continue;
                }
                let v = ((q as f64).sqrt() / scale) / (dp - m);
                if v < *slot {
                    *slot = v;
                }
            }
        });
    }
    // The cells with a corner within one texel of p, exactly (the apex cells by slope).
    let (ax, ay) = (offsets(w), offsets(h));
    best.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
        for (i, slot) in row.iter_mut().enumerate() {
            let apex = Apex { i, j, depth: d.data[j * w + i] };
            for b in (-2..=1).filter(|b| ay.contains(b)) {
                for a in (-2..=1).filter(|a| ax.contains(a)) {
                    *slot = slot.min(Conservative.bound(cells, apex, a, b, *slot));
                }
            }
        }
    });
    progress.advance(1);
    best.iter().map(|&c| c.min(MAX_RATIO)).collect()
}

/// `src` (rows of `w`, `h` rows) into `dst` as rows of `h` (its columns).
fn transpose<T: Copy + Send + Sync>(src: &[T], w: usize, h: usize, dst: &mut [T]) {
    dst.par_chunks_mut(h).enumerate().for_each(|(i, column)| {
        for (j, v) in column.iter_mut().enumerate() {
            *v = src[j * w + i];
        }
    });
}

/// The conservative cone ratios of a square field (W = H ≥ 3) by **one** distance transform
/// per depth level, the brute force's map byte for byte. On a square grid a lattice point q
/// next to p (along an axis or a diagonal) can stand in for the cells it touches: the value
/// |p − q| / (d_p − m) it gives is never below the least bound of a real cell — the four
/// cells around p are bounded by their steepest slope, which is at least their rise over
/// the distance to their shallowest corner, and where that corner is diagonal the cell
/// beside it (not around p) holds it at the axis neighbour's distance. So only p itself is
/// left out of the transform, not its 3 × 3 neighbourhood, and one transform does what the
/// two restricted ones of [`cone_ratios_by_distance`] do: down each column, the nearest mark
/// in another row (two sweeps over the rows, every column at once); along each row, the
/// lower envelope of those columns' parabolas, and the nearest mark in the same row. The
/// four cells around p are evaluated exactly, as the brute force does. Θ(L·N²) for L
/// depth levels (at most 256: the field is the 8-bit one the tracers sample), whatever the
/// field's shape.
///
/// **Ratios as bytes.** What the map holds of a ratio is its byte ([`stored`]), so each
/// texel keeps only that (a byte where an f64 took eight: the state a worker sweeps stays
/// in the caches) and narrows only where a level's ratio falls below the least ratio
/// stored as it ([`floors`]): the same bytes as the brute force, each returned as the least
/// ratio stored as it, which is what a tracer reads back.
///
/// **Texels sit out the levels where they cannot narrow.** The levels run in blocks of up
/// to [`BLOCK`]. The marks of a block's last level are a superset of every earlier level's,
/// so the distance to them, D_end(p), bounds D_m(p) from below for every level m of the
/// block: where D_end(p) ≥ best(p) · (d_p − m) already, no mark of level m can narrow p's
/// cone, nor of any later level of the block (the right side only shrinks). The bound
/// prunes well only where best(p) is near its final value, so before the blocks run,
/// every block's last level runs alone, every texel taking part: each is a real level, its
/// ratios upper bounds, and together they come near the final cones — and the distances
/// that level finds for every texel are D_end, kept as its block's bound (one extra level
/// per block; blocks shorter than [`MIN_BOUNDED`] run without). Then in each block a row's
/// envelope is built and read only at the texels still in — only from the columns within
/// their reach, read by walking its parabolas, no breakpoint divided out — and the block's
/// last level, already run, is left out. The ends run by groups of [`GROUP`] blocks: the
/// group's last block's for every texel first, and its distances (a superset of marks,
/// exact as far as the group's first level reaches) leave out of the group's other end
/// levels the texels that can narrow nowhere in their block.
/// Down the columns only the strips that got a mark at the level are swept again. None of
/// this changes a bit of the result: a texel that sits a level out would have been refused
/// by the per-texel test (a distance at least its bound), and a column distance left out
/// of a later level's envelope because it did not change gives a wider cone there than the
/// bound or the level that saw it.
pub fn cone_ratios_square(d: &DepthField, progress: &Progress) -> Vec<f64> {
    let n = d.width;
    assert!(d.height == n && (3..=SQUARE_MAX).contains(&n), "a square field of 3 × 3 to {SQUARE_MAX}²");
    let reach = reach(d);
    // The four cells around each apex bound its cone by their slope, as the brute force's.
    // Ratios are kept as the bytes they are stored as: a texel's cone narrows only where a
    // ratio falls below the least of its byte's ([`floors`]), and the map is the same.
    let best: Vec<u8> = apex_bounds(d).iter().map(|&c| stored(c)).collect();
    let bytes: Vec<u8> = d.data.iter().map(|&v| byte_of(v)).collect();
    let deepest = d.data.iter().copied().fold(0.0, f64::max);
    // Lattice points in order of reach; each run of equal reach is a level, adding its
    // points as marks.
    let order = in_order_of_reach(&reach, deepest);
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    let mut start = 0;
    for k in 1..=order.len() {
        if k == order.len() || reach[order[k] as usize] != reach[order[start] as usize] {
            runs.push(start..k);
            start = k;
        }
    }
    // Blocks of consecutive levels, at least four per worker (so that they share the work
    // evenly) and at most BLOCK levels long — longer where their bounds would not fit in
    // BOUNDS_MEMORY. Blocks of MIN_BOUNDED levels or more: first the last level of each
    // alone, for every texel (an upper bound on every cone near its final one), keeping
    // its distances as the block's bound, then each block whole, a texel taking part in a
    // level only while the bound leaves it room to narrow; shorter blocks run whole, every
    // texel.
    let workers = rayon::current_num_threads().max(1);
    let most_blocks = (BOUNDS_MEMORY / (4 * n * n)).max(1);
    let size = runs.len().div_ceil(workers * 4).clamp(1, BLOCK).max(runs.len().div_ceil(most_blocks));
    let bounded = size >= MIN_BOUNDED;
    let blocks: Vec<std::ops::Range<usize>> =
        (0..runs.len()).step_by(size).map(|first| first..(first + size).min(runs.len())).collect();
    progress.start(runs.len() as u64);
    // Each run's reach; the per-point reaches are no longer needed (at 4096², 128 MiB).
    let depth: Vec<f64> = runs.iter().map(|r| reach[order[r.start] as usize]).collect();
    drop(reach);
    let levels = Levels { n, bytes: &bytes, depth: &depth, order: &order, runs: &runs };
    let every: Vec<usize> = (0..blocks.len()).collect();
    let best = if bounded {
        let bounds: Vec<Bound> = blocks.iter().map(|_| Default::default()).collect();
        // The groups' last blocks' end levels for every texel, then the other blocks' for
        // the texels those leave in, then every block whole.
        let (lasts, others): (Vec<usize>, Vec<usize>) =
            every.iter().partition(|&&b| group_last(b, blocks.len()) == b);
        let best = sweep_blocks(&levels, &blocks, &lasts, Pass::Ends(&bounds, false), best, progress);
        let best = sweep_blocks(&levels, &blocks, &others, Pass::Ends(&bounds, true), best, progress);
        sweep_blocks(&levels, &blocks, &every, Pass::Bounded(&bounds), best, progress)
    } else {
        sweep_blocks(&levels, &blocks, &every, Pass::Plain, best, progress)
    };
    let floors = floors();
    best.iter().map(|&k| floors[k as usize]).collect()
}

/// The lattice points shallower than `deepest` in order of reach, those of equal reach in
/// order of index (row by row). A field of bytes (depths k / 255, as every height map
/// gives) is sorted by counting, in one pass; any other by comparison.
fn in_order_of_reach(reach: &[f64], deepest: f64) -> Vec<u32> {
    let bytes: Option<Vec<u8>> = reach
        .par_iter()
        .map(|&r| {
            let k = (r * 255.0).round();
            ((0.0..=255.0).contains(&k) && k / 255.0 == r).then_some(k as u8)
        })
        .collect();
    let points = (0..reach.len() as u32).filter(|&k| reach[k as usize] < deepest);
    let Some(bytes) = bytes else {
        let mut order: Vec<u32> = points.collect();
        order.sort_by(|&a, &b| reach[a as usize].total_cmp(&reach[b as usize]));
        return order;
    };
    let mut start = [0usize; 257];
    for (&b, &r) in bytes.iter().zip(reach) {
        start[b as usize + 1] += (r < deepest) as usize;
    }
    for k in 1..257 {
        start[k] += start[k - 1];
    }
    let mut order = vec![0u32; start[256]];
    for k in points {
        let slot = &mut start[bytes[k as usize] as usize];
        order[*slot] = k;
        *slot += 1;
    }
    order
}

/// The widest square field [`cone_ratios_square`] takes (its lists of texels and its
/// column distances hold 16 bits).
pub const SQUARE_MAX: usize = 1 << 15;

/// The most levels per block of [`cone_ratios_square`] (of 8, 10, 12, 16, 20, 24 and 32,
/// 16 took the fewest instructions on the worst smooth field, callgrind at 512²; white
/// noise, the fastest field, takes more than with longer blocks),
/// the fewest for which a bound pays for the extra level run for every texel, and the
/// most bytes the blocks' bounds may take together (4 a texel each: at 4096² eight
/// blocks, so there they are up to 32 levels long).
const BLOCK: usize = 16;
const MIN_BOUNDED: usize = 8;
const BOUNDS_MEMORY: usize = 512 << 20;

/// What a pass of [`sweep_blocks`] does with the blocks' bounds (per block, the squared
/// distance in texels from each texel to the nearest other mark of the block's last level,
/// rounded down: no level of the block has one nearer).
#[derive(Clone, Copy)]
enum Pass<'a> {
    /// Every level of every block for every texel.
    Plain,
    /// Only each block's last level; the distances it finds are kept as the block's
    /// bound. Run for every texel, or (`true`) only for those that the bound of the last
    /// block of its group ([`GROUP`], run before) leaves room to narrow in the block.
    Ends(&'a [Bound], bool),
    /// Each block whole, a texel sitting out a level where the block's bound already gives
    /// it no narrower cone (each bound is freed once its block has run).
    Bounded(&'a [Bound]),
}

/// A block's bound, written by one worker and then read by several.
type Bound = std::sync::RwLock<Vec<f32>>;

/// Blocks per group: the last block of each group runs its end level for every texel
/// first, and its bound (nearer marks than every earlier block's of the group) then
/// leaves out of the other blocks' end levels the texels that cannot narrow in them.
const GROUP: usize = 4;

/// Each worker takes blocks of consecutive levels in increasing order with marks, distances
/// and best ratios of its own (a level's transform needs nothing from another's), so its
/// marks only grow; a block's results are merged into the shared best, and the next block
/// starts from it (any upper bound is a valid limit to prune by). In [`Pass::Bounded`] a
/// texel sits out a level of the block where the block's last marks, nearer than that
/// level's, already give it no narrower cone.
fn sweep_blocks(
    levels: &Levels,
    blocks: &[std::ops::Range<usize>],
    picked: &[usize],
    pass: Pass,
    best: Vec<u8>,
    progress: &Progress,
) -> Vec<u8> {
    let n = levels.n;
    let workers = rayon::current_num_threads().max(1);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let shared = std::sync::Mutex::new(best);
    (0..workers).into_par_iter().for_each(|_| {
        let mut sweep: Option<Sweep> = None;
        while let Some(&b) = picked.get(next.fetch_add(1, std::sync::atomic::Ordering::Relaxed)) {
            let block = &blocks[b];
            let s = sweep.get_or_insert_with(|| Sweep::new(n));
            s.take(&shared.lock().unwrap_or_else(|e| e.into_inner()));
            if let Pass::Ends(bounds, grouped) = pass {
                let last = block.end - 1;
                s.catch_up(levels, last);
                let bound = if grouped {
                    let outer = bounds[group_last(b, blocks.len())].read().unwrap_or_else(|e| e.into_inner());
                    s.end_level(levels, block.start, last, Some(&outer))
                } else {
                    // Its distances bound the group's earlier blocks too, whose cones
                    // reach farther: exact up to the reach at the group's first level.
                    s.end_level(levels, blocks[b / GROUP * GROUP].start, last, None)
                };
                *bounds[b].write().unwrap_or_else(|e| e.into_inner()) = bound;
                progress.advance(1);
            } else {
                s.catch_up(levels, block.start);
                let bounded = if let Pass::Bounded(bounds) = pass {
                    s.bound = std::mem::take(&mut *bounds[b].write().unwrap_or_else(|e| e.into_inner()));
                    s.lists.resize(n * n, 0);
                    true
                } else {
                    false
                };
                // A bounded block's last level ran in the pass before, for every texel: it
                // has nothing left to narrow.
                let runs = if bounded { block.start..block.end - 1 } else { block.clone() };
                for run in runs {
                    s.level(levels, run, run == block.start, bounded);
                    progress.advance(1);
                }
            }
            let mut best = shared.lock().unwrap_or_else(|e| e.into_inner());
            for (b, v) in best.iter_mut().zip(&s.best) {
                *b = (*b).min(*v);
            }
        }
    });
    shared.into_inner().unwrap_or_else(|e| e.into_inner())
}

/// The last block of block `b`'s group, of `blocks`.
fn group_last(b: usize, blocks: usize) -> usize {
    (b / GROUP * GROUP + GROUP - 1).min(blocks - 1)
}

/// What every worker of [`cone_ratios_square`] reads: the field, the lattice points in
/// order of reach, the runs of equal reach (the levels) and each run's reach.
struct Levels<'a> {
    n: usize,
    /// The field's depths as their bytes.
    bytes: &'a [u8],
    depth: &'a [f64],
    order: &'a [u32],
    runs: &'a [std::ops::Range<usize>],
}

/// One worker's state: the marks of the levels so far, per column its first and last
/// marked row, the current level's column distances, and its own best ratios.
struct Sweep {
    n: usize,
    /// Levels whose marks are in.
    done: usize,
    marks: Vec<bool>,
    first: Vec<u32>,
    last: Vec<u32>,
    /// Per texel, rows to the nearest mark in another row of its column (at most n, which
    /// stands for none nearer than a tile: a ratio of at least 1). In 16 bits, as the
    /// sweeps read and write them at every level.
    vertical: Vec<u16>,
    /// The distances of `vertical` that shrank at this level (else [`Rows::NONE`]), and
    /// the rows holding any.
    fresh: Vec<Rows>,
    dirty: Vec<bool>,
    /// Per strip of columns: whether the level's marks touch it, and whether its `fresh`
    /// may hold distances of an earlier level.
    touched: Vec<bool>,
    stale: Vec<bool>,
    run: Vec<u16>,
    /// Per texel, the byte its cone ratio is stored as so far.
    best: Vec<u8>,
    /// Per texel, the squared distance (texels) to the nearest other mark of the current
    /// block's last level: no level of the block has one nearer.
    bound: Vec<f32>,
    /// Per row (at y · n), the texels still in the current block after the last level that
    /// swept the row (x, in 16 bits: at 4096², 64 MiB a worker), and how many.
    lists: Vec<u16>,
    listed: Vec<u32>,
    scratch: Envelope,
    /// The texels of the row being swept that may narrow at this level (ascending), in
    /// the first of its slots (one per texel of a row).
    active: Vec<u32>,
    /// Squared distances (texels) to the nearest marks: of the active texels, by the
    /// envelope (or of every texel, for the bound); in the row itself, of every texel.
    across: Vec<i64>,
    same_row: Vec<i64>,
}

const NO_ROW: u32 = u32::MAX;

impl Sweep {
    fn new(n: usize) -> Sweep {
        Sweep {
            n,
            done: 0,
            marks: vec![false; n * n],
            first: vec![NO_ROW; n],
            last: vec![NO_ROW; n],
            vertical: vec![u16::MAX; n * n],
            fresh: vec![Rows::NONE; n * n],
            dirty: vec![true; n],
            touched: Vec::new(),
            stale: vec![true; n.div_ceil(STRIP)],
            run: vec![0; n],
            best: vec![stored(MAX_RATIO); n * n],
            bound: Vec::new(),
            lists: Vec::new(),
            listed: vec![0; n],
            scratch: Envelope::default(),
            active: vec![0; n],
            across: vec![0; n],
            same_row: vec![0; n],
        }
    }

    /// Start from the shared best, where it is better than this worker's.
    fn take(&mut self, shared: &[u8]) {
        for (b, s) in self.best.iter_mut().zip(shared) {
            *b = (*b).min(*s);
        }
    }

    /// Put in the marks of level `run`'s points, and each column's first and last marked row.
    fn mark(&mut self, levels: &Levels, run: usize) {
        let n = self.n;
        for &k in &levels.order[levels.runs[run].clone()] {
            let (x, y) = (k as usize % n, (k as usize / n) as u32);
            self.marks[k as usize] = true;
            if self.first[x] == NO_ROW || y < self.first[x] {
                self.first[x] = y;
            }
            if self.last[x] == NO_ROW || y > self.last[x] {
                self.last[x] = y;
            }
        }
    }

    /// Add the marks of every level before `run` not yet in.
    fn catch_up(&mut self, levels: &Levels, run: usize) {
        for r in self.done..run {
            self.mark(levels, r);
        }
        self.done = self.done.max(run);
    }

    /// Level `run` (the last of a block; `first` the level whose reach sets how far the
    /// distances must be exact: the block's first, or its group's) for the texels that may
    /// narrow in the block: their marks, the distance from each to the nearest other mark,
    /// and each deeper one's ratio, as [`Sweep::level`] would narrow it. Returns those
    /// distances, squared and rounded down (f32 holds every integer to 2²⁴ and those above
    /// to within one part in 2²⁴), as the block's bound; then the columns hold the level's
    /// distances. Only distances up to the widest cone a texel of the row could have in the
    /// block matter (its reach at `first`): the row's envelope takes the parabolas below
    /// it, and a texel whose nearest mark lies beyond it gets n², beyond every reach.
    ///
    /// The texels that take part are those with a reach at `first` — and, with an `outer`
    /// bound (a later block's, whose marks are a superset of this block's), room left by it
    /// to narrow there. The rest can narrow at no level of the block (nor of an earlier
    /// block of the group: their reach there is no greater), and their bound is infinite.
    fn end_level(&mut self, levels: &Levels, first: usize, run: usize, outer: Option<&[f32]>) -> Vec<f32> {
        self.mark(levels, run);
        self.done = run + 1;
        let n = self.n;
        let (m, m0) = (levels.depth[run], levels.depth[first]);
        self.columns(true, &[]);
        let (scale, nn) = ((n * n) as f64, (n * n) as i64);
        let (rise, floors) = (Rise::new(m0, n), floors());
        let mut bound = vec![f32::INFINITY; n * n];
        for y in 0..n {
            let depths = &levels.bytes[y * n..(y + 1) * n];
            let best = &mut self.best[y * n..(y + 1) * n];
            let (count, widest) = match outer {
                Some(outer) => {
                    gather::<true>(depths, best, &outer[y * n..(y + 1) * n], &rise, None, &mut self.active)
                }
                None => gather::<false>(depths, best, &[], &rise, None, &mut self.active),
            };
            if count == 0 {
                continue;
            }
            let active = &self.active[..count];
            // With slack for rounding; at most n² + 1 (none nearer than a tile), which
            // keeps the envelope's products in 64 bits.
            let cut = ((widest * widest * (1.0 + 1e-9)).ceil() as i64 + 1).min(nn + 1);
            let span = (active[0] as i64, active[count - 1] as i64);
            self.scratch.build(&self.fresh[y * n..(y + 1) * n], 1, cut, span);
            let across = &mut self.across[..count];
            self.scratch.at(active.iter().copied(), 1, across);
            scan_one_away(&self.marks[y * n..(y + 1) * n], &mut self.same_row);
            let out = &mut bound[y * n..(y + 1) * n];
            for (&a, &x) in across.iter().zip(active) {
                let x = x as usize;
                let q = a.min(self.same_row[x]);
                out[x] = (if q >= cut { nn } else { q.min(nn) } as f64 * (1.0 - 1e-7)) as f32;
                let dp = depth_of(depths[x]);
                if dp > m {
                    narrow(&mut best[x], q, dp, m, (scale, nn), floors);
                }
            }
        }
        bound
    }

    /// Level `run`: its marks, then the transform and each deeper texel's ratio.
    ///
    /// Unless `full`, only what changed since the level before counts (this worker ran
    /// it): a texel's distance to the marks can only shrink as levels are added while its
    /// rise d_p − m shrinks, so an unchanged distance gives a wider cone than the level
    /// before did — or than the bound that kept the texel out of it. So the envelope takes
    /// only the columns whose distance shrank (and the row's new marks), and a row where
    /// nothing changed is skipped. With `bounded`, a texel whose `bound` already gives no
    /// narrower cone at this level sits it out (and every later level of the block).
    fn level(&mut self, levels: &Levels, run: usize, full: bool, bounded: bool) {
        self.mark(levels, run);
        self.done = run + 1;
        let n = self.n;
        let m = levels.depth[run];
        // The level's new marks, in order of index: row by row.
        let new = &levels.order[levels.runs[run].clone()];
        self.columns(full, new);
        let (scale, nn) = ((n * n) as f64, (n * n) as i64);
        let (rise, floors) = (Rise::new(m, n), floors());
        let mut next_new = 0;
        let mut positions: Vec<i64> = Vec::new();
        for y in 0..n {
            positions.clear();
            while next_new < new.len() && new[next_new] as usize / n == y {
                positions.push((new[next_new] as usize % n) as i64);
                next_new += 1;
            }
            if !full && !self.dirty[y] && positions.is_empty() {
                continue;
            }
            let depths = &levels.bytes[y * n..(y + 1) * n];
            let best = &mut self.best[y * n..(y + 1) * n];
            // The texels that may narrow, and the farthest a useful mark can be (texels).
            // In a block, a texel once out stays out (its reach only shrinks), so after the
            // block's first level only the row's texels still in are tested again.
            let (count, row_limit) = if bounded {
                let list = &mut self.lists[y * n..(y + 1) * n];
                let from = (!full).then(|| &list[..self.listed[y] as usize]);
                let bound = &self.bound[y * n..(y + 1) * n];
                let (count, widest) = gather::<true>(depths, best, bound, &rise, from, &mut self.active);
                for (l, &x) in list.iter_mut().zip(&self.active[..count]) {
                    *l = x as u16;
                }
                self.listed[y] = count as u32;
                (count, widest)
            } else {
                gather::<false>(depths, best, &[], &rise, None, &mut self.active)
            };
            if count == 0 {
                continue;
            }
            let active = &self.active[..count];
            // Columns whose own distance is past the row's limit are left out of the
            // envelope: dx² + dy² below (row_limit)², with slack for rounding; n² and
            // beyond give a ratio of at least 1, never narrower than the cap.
            let cut = ((row_limit * row_limit * (1.0 + 1e-9)).ceil() as i64 + 1).min(nn);
            let span = (active[0] as i64, active[count - 1] as i64);
            self.scratch.build(&self.fresh[y * n..(y + 1) * n], 1, cut, span);
            let across = &mut self.across[..count];
            self.scratch.at(active.iter().copied(), 1, across);
            if full {
                scan_one_away(&self.marks[y * n..(y + 1) * n], &mut self.same_row);
                for (a, &x) in across.iter_mut().zip(active) {
                    *a = (*a).min(self.same_row[x as usize]);
                }
            } else {
                nearest_other(&positions, n as i64, active, across);
            }
            for (&q, &x) in across.iter().zip(active) {
                let x = x as usize;
                narrow(&mut best[x], q, depth_of(depths[x]), m, (scale, nn), floors);
            }
        }
    }

    /// Down each column: rows to the nearest mark in another row (either way round the
    /// torus), squared — one sweep down from the column's last mark and one up from its
    /// first, every column of the strips that got one of the level's marks `new` at once
    /// (every strip if `full`). `fresh` keeps the distances that shrank since the last
    /// level (all of them if `full`), `dirty` the rows holding any.
    fn columns(&mut self, full: bool, new: &[u32]) {
        let n = self.n;
        let top = n as u16;
        // Only the columns that got marks can change: the rest keep their distances, and
        // their `fresh` is cleared where an earlier level left some (in strips of STRIP).
        let strips = n.div_ceil(STRIP);
        self.touched.clear();
        self.touched.resize(strips, full);
        for &k in new {
            self.touched[k as usize % n / STRIP] = true;
        }
        let spans = |on: &dyn Fn(usize) -> bool| {
            let mut spans: Vec<std::ops::Range<usize>> = Vec::new();
            for c in (0..strips).filter(|&c| on(c)) {
                let (from, to) = (c * STRIP, ((c + 1) * STRIP).min(n));
                match spans.last_mut() {
                    Some(last) if last.end == from => last.end = to,
                    _ => spans.push(from..to),
                }
            }
            spans
        };
        let stale = spans(&|c| self.stale[c] && !self.touched[c]);
        let spans = spans(&|c| self.touched[c]);
        for y in 0..n {
            for span in &stale {
                self.fresh[y * n + span.start..y * n + span.end].fill(Rows::NONE);
            }
        }
        for (s, &t) in self.stale.iter_mut().zip(&self.touched) {
            *s = t;
        }
        for span in &spans {
            for (r, &last) in self.run[span.clone()].iter_mut().zip(&self.last[span.clone()]) {
                // Rows since the last mark above row 0, through the wrap (none: a tile).
                *r = if last == NO_ROW { top } else { top - 1 - last as u16 };
            }
        }
        for y in 0..n {
            for span in &spans {
                let row = y * n + span.start..y * n + span.end;
                let (marks, out) = (&self.marks[row.clone()], &mut self.fresh[row]);
                for ((o, r), &mark) in out.iter_mut().zip(self.run[span.clone()].iter_mut()).zip(marks) {
                    // Capped at a tile, as every distance is.
                    let above = (*r + 1).min(top);
                    *o = Rows(above);
                    *r = if mark { 0 } else { above };
                }
            }
        }
        for span in &spans {
            for (r, &first) in self.run[span.clone()].iter_mut().zip(&self.first[span.clone()]) {
                // Rows to the first mark below row n − 1, through the wrap.
                *r = if first == NO_ROW { top } else { first as u16 };
            }
        }
        for y in (0..n).rev() {
            let mut dirty = false;
            for span in &spans {
                let row = y * n + span.start..y * n + span.end;
                let marks = &self.marks[row.clone()];
                let (out, old) = (&mut self.fresh[row.clone()], &mut self.vertical[row]);
                dirty |= shrink(out, &mut self.run[span.clone()], marks, old, top, full);
            }
            self.dirty[y] = dirty;
        }
    }
}

/// A texel at depth `dp` whose nearest mark of level `m` (shallower) lies at squared
/// distance `q` texels (or FAR): its cone's byte lowered to that mark's ratio's where the
/// ratio is below the least stored as the texel's byte, the brute force's division
/// (texture units, so N²·q under the root).
#[inline(always)]
fn narrow(best: &mut u8, q: i64, dp: f64, m: f64, (scale, nn): (f64, i64), floors: &[f64; 256]) {
    if q >= FAR {
        return;
    }
    let q = q * nn; // texture units · N², squared: N²·(dx² + dy²)
    let floor = floors[*best as usize];
    let limit = floor * (dp - m) * scale;
    if q as f64 > limit * limit * (1.0 + 1e-9) {
        return;
    }
    let v = ((q as f64).sqrt() / scale) / (dp - m);
    if v < floor {
        *best = stored(v);
    }
}

/// Per depth byte k, a level m's rise (k / 255 − m) times n, or 0 where k is not deeper:
/// times a ratio, the reach of a texel's cone at the level, in texels.
struct Rise([f64; 256]);

impl Rise {
    fn new(m: f64, n: usize) -> Rise {
        Rise(std::array::from_fn(|k| {
            let dp = depth_of(k as u8);
            if dp > m {
                (dp - m) * n as f64
            } else {
                0.0
            }
        }))
    }
}

/// Columns per strip of [`Sweep::columns`].
const STRIP: usize = 16;

/// The texels of a row that may narrow at level m into the first of `active` (ascending;
/// a slot per texel of the row), taken from `from` (ascending, or every texel if None):
/// deeper than m, and reaching past their bound (if `BOUNDED`; with slack for rounding), a
/// cone of `best · (depth − m)` texture units. How many, and the largest such reach, in
/// texels (`n` per unit). Without branches: which texels stay is unpredictable, so each
/// is written and the count steps on only if it stays.
fn gather<const BOUNDED: bool>(
    depths: &[u8],
    best: &[u8],
    bound: &[f32],
    rise: &Rise,
    from: Option<&[u16]>,
    active: &mut [u32],
) -> (usize, f64) {
    match from {
        Some(from) => {
            gather_over::<BOUNDED>(from.iter().map(|&x| x as usize), depths, best, bound, rise, active)
        }
        None => gather_over::<BOUNDED>(0..depths.len(), depths, best, bound, rise, active),
    }
}

/// [`gather`] over the texels `xs`, in a plain loop: the count and the widest reach stay in
/// registers (captured by a closure, they went through memory at every texel).
#[inline(always)]
fn gather_over<const BOUNDED: bool>(
    xs: impl Iterator<Item = usize>,
    depths: &[u8],
    best: &[u8],
    bound: &[f32],
    rise: &Rise,
    active: &mut [u32],
) -> (usize, f64) {
    let (mut count, mut widest) = (0, 0.0f64);
    let floors = floors();
    for x in xs {
        // Not deeper than the level, or a cone already closed: a reach of 0.
        let t = floors[best[x] as usize] * rise.0[depths[x] as usize];
        let stays = (t > 0.0) & (!BOUNDED || bound[x] as f64 <= t * t * (1.0 + 1e-9));
        active[count] = x as u32;
        count += stays as usize;
        let reach = if stays { t } else { 0.0 };
        widest = if reach > widest { reach } else { widest };
    }
    (count, widest)
}

/// One row of the upward sweep of [`Sweep::columns`]: per column, the nearer of the mark
/// above (`out`, rows to it) and below (`run`, rows since it, plus one), capped at a tile,
/// into `old`; `out` keeps it where it shrank (or all, if `full`), else [`Rows::NONE`];
/// `run` steps on past the row's marks (capped at a tile too). Whether any shrank. In
/// lanes of sixteen and without branches, so that it compiles to vector code.
fn shrink(out: &mut [Rows], run: &mut [u16], marks: &[bool], old: &mut [u16], top: u16, full: bool) -> bool {
    const LANES: usize = 16;
    let mut any = [0u16; LANES];
    let lanes = out.len() / LANES * LANES;
    let step = |o: &mut Rows, r: &mut u16, mark: bool, old: &mut u16| -> u16 {
        let below = (*r + 1).min(top);
        let t = o.0.min(below);
        let shrank = (t < *old) | full;
        *old = t;
        o.0 = if shrank { t } else { Rows::NONE.0 };
        *r = if mark { 0 } else { below };
        shrank as u16
    };
    for start in (0..lanes).step_by(LANES) {
        let (o, r) = (&mut out[start..start + LANES], &mut run[start..start + LANES]);
        let (m, d) = (&marks[start..start + LANES], &mut old[start..start + LANES]);
        for k in 0..LANES {
            any[k] |= step(&mut o[k], &mut r[k], m[k], &mut d[k]);
        }
    }
    let mut shrank = any.iter().any(|&a| a != 0);
    for k in lanes..out.len() {
        shrank |= step(&mut out[k], &mut run[k], marks[k], &mut old[k]) != 0;
    }
    shrank
}

/// Rows to a mark along a column (at most a tile, n ≤ [`SQUARE_MAX`]), or none: read by
/// the envelopes as the squared distance — none as 65535², beyond every cut the sweeps
/// pass (at most n² + 1 ≤ 2³⁰ + 1), so that the envelope leaves it out.
#[derive(Clone, Copy)]
struct Rows(u16);

impl Rows {
    const NONE: Rows = Rows(u16::MAX);
}

impl From<Rows> for i64 {
    #[inline]
    fn from(r: Rows) -> i64 {
        (r.0 as i64) * (r.0 as i64)
    }
}

/// Along one periodic line of n positions, with marks at `positions` (ascending): folds
/// into `out[i]` t² to the nearest mark at offset t ≠ 0 from `xs[i]` (either way round;
/// `xs` ascending).
fn nearest_other(positions: &[i64], n: i64, xs: &[u32], out: &mut [i64]) {
    let k = positions.len();
    if k == 0 {
        return;
    }
    let mut j = 0;
    for (slot, &x) in out.iter_mut().zip(xs) {
        let x = x as i64;
        // positions[j]: the first at or after x.
        while j < k && positions[j] < x {
            j += 1;
        }
        let left = if j > 0 { positions[j - 1] } else { positions[k - 1] - n };
        let r = if j < k && positions[j] == x { j + 1 } else { j };
        let right = if r < k { positions[r] } else { positions[r - k] + n };
        let t = (x - left).min(right - x);
        *slot = (*slot).min(t * t);
    }
}

/// Along one periodic line of marks: for each position, t² to the nearest mark at offset
/// t ≠ 0 (any copy), or FAR.
fn scan_one_away(marks: &[bool], out: &mut [i64]) {
    let n = marks.len();
    let mut run = FAR;
    for pass in 0..2 {
        for x in 0..n {
            if pass == 1 {
                out[x] = run.saturating_add(1).min(FAR);
            }
            run = if marks[x] { 0 } else { run.saturating_add(1).min(FAR) };
        }
    }
    run = FAR;
    for pass in 0..2 {
        for x in (0..n).rev() {
            if pass == 1 {
                let t = out[x].min(run.saturating_add(1));
                out[x] = if t >= FAR { FAR } else { t * t };
            }
            run = if marks[x] { 0 } else { run.saturating_add(1).min(FAR) };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{ceil_div_within, in_order_of_reach};

    #[test]
    fn the_rounded_up_quotient_is_the_integer_one_clamped() {
        // A fixed generator over small, large and boundary numerators and denominators.
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut next = |bits: u32| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> (64 - bits)) as i64
        };
        for k in 0..200_000 {
            let n = 1 + next(13);
            let den = 1 + next([3, 20, 40][k % 3]);
            let num = match k % 4 {
                0 => next(50) - next(50),
                1 => den * next(13) + next(2) - 1,
                2 => den * n + next(3) - 4,
                _ => next(62),
            };
            let exact = -((-num).div_euclid(den));
            assert_eq!(ceil_div_within(num, den, n), exact.clamp(0, n), "{num} / {den} within {n}");
        }
    }

    #[test]
    fn points_come_in_order_of_reach_then_of_index_on_fields_of_bytes_and_of_any_depths() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for bytes in [true, false] {
            let reach: Vec<f64> = (0..5000)
                .map(|_| {
                    let k = (next() % 256) as f64;
                    if bytes {
                        k / 255.0
                    } else {
                        k / 255.0 + (next() % 3) as f64 * 1e-3
                    }
                })
                .collect();
            let deepest = 0.9;
            let mut expected: Vec<u32> =
                (0..reach.len() as u32).filter(|&k| reach[k as usize] < deepest).collect();
            expected.sort_by(|&a, &b| reach[a as usize].total_cmp(&reach[b as usize]).then(a.cmp(&b)));
            assert_eq!(in_order_of_reach(&reach, deepest), expected, "bytes: {bytes}");
        }
    }
}
