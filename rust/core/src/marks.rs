//! The pixels an antialiased frame multisamples: those where its preview shows an edge.
//!
//! Inside a surface, a pixel multisampled with one shade a triangle differs from the preview's
//! pixel only by where in the pixel it was shaded; only where coverage changes within the pixel,
//! at a surface's silhouette, where one surface meets another or where a surface folds over
//! itself, do its samples tell another story. Those pixels border a pixel of another surface
//! (or of none) in the preview's surface plane, or of another layer of the same surface
//! ([`OVER_ITSELF`]), or, on a surface that may pass through itself or whose facets each have
//! their own colour, a pixel of a clearly other colour. A convex surface smoothly shaded (an
//! ellipsoidal belly or tendon) has no such edges inside: its colour changes fast only with its
//! shading, near its silhouette and at its highlights, where multisampling would shade as the
//! preview does; nor has a bone, but where its layers meet. So an antialiased frame draws its
//! preview, marks each pixel that differs from one of its four neighbours, and both of them
//! ([`EdgeMarks::mark_edges`]), multisamples the marked pixels alone and resolves them over the
//! preview: about a tenth of the arm's covered pixels.
//!
//! A straight edge between two surfaces crosses a pixel's square only within half a diagonal of
//! its centre, so one of its four neighbours' centres lies across it; the pixels whose samples
//! it divides are marked. What no pixel centre sees is missed: a surface thinner than a pixel that
//! falls between the centres is not drawn, where multisampling everywhere would show it faintly.

use std::ops::Range;

use crate::simd::far_pixels;

/// The bit of a number in the surface plane that says no change of colour inside that surface
/// is an edge: set for a surface smoothly shaded that cannot hide itself or records where it
/// does ([`OVER_ITSELF`]), whose colour changes fast only with its shading, and in
/// [`NO_PART`](crate::framebuffer::NO_PART), the background's, which is one colour.
pub const NO_INNER_EDGES: u16 = 1 << 15;

/// The bit of a number in the surface plane that says the surface covers itself at that pixel:
/// a pixel of a surface that may fold over itself ([`SelfOverlap::AtFolds`]) that its own
/// front faces cover more than once, whichever is drawn first. Where a fold of the surface
/// hides another layer of it, the pixels of the layer in front carry it and those of the layer
/// behind, beside the fold's edge, do not: the edge is one between two surface numbers, found
/// without reading colours. (It also rings what the front layer hides, where nothing shows an
/// edge: those pixels are multisampled and keep their colour.)
///
/// [`SelfOverlap::AtFolds`]: crate::render::SelfOverlap::AtFolds
pub const OVER_ITSELF: u16 = 1 << 14;

/// Both bits a surface number carries beside its drawable's index.
pub const SURFACE_CLASS: u16 = NO_INNER_EDGES | OVER_ITSELF;

/// Colour channels (sRGB levels) by which two pixels of the same surface must differ for the edge
/// between them to be multisampled: a surface's shading changes by a level or two from pixel to
/// pixel, a fold of a surface over itself by many more.
pub const EDGE_LEVELS: u8 = 8;

/// A bit for each pixel of a frame: whether it is multisampled; and each marked pixel's rank,
/// its place among the marked pixels in reading order, where
/// [`MarkedSamples`](crate::framebuffer::MarkedSamples) keeps its samples.
#[derive(Clone, Debug, Default)]
pub struct EdgeMarks {
    bits: Vec<u64>,
    /// For each word of `bits`, how many pixels are marked in the words before it.
    ranks: Vec<u32>,
    /// u64 words a row of pixels.
    words: usize,
}

impl EdgeMarks {
    /// Every pixel of a `width` × `height` frame marked: multisampling everywhere, as the
    /// tests compare with.
    #[cfg(test)]
    pub fn all(width: u32, height: u32) -> EdgeMarks {
        let mut marks = EdgeMarks::default();
        marks.reset(width, height);
        for y in 0..height as usize {
            for x in 0..width as usize {
                marks.set(x, y);
            }
        }
        marks.rank();
        marks
    }

    /// No pixel marked, for a frame of `width` × `height` pixels; allocates only when the
    /// frame is larger than any before.
    pub(crate) fn reset(&mut self, width: u32, height: u32) {
        self.words = (width as usize).div_ceil(64);
        self.bits.clear();
        self.bits.resize(self.words * height as usize, 0);
        self.ranks.clear();
        self.ranks.resize(self.bits.len(), 0);
    }

    /// Marks pixel (`x`, `y`); [`EdgeMarks::rank`] must follow before the marks are read.
    #[cfg(test)]
    pub(crate) fn set(&mut self, x: usize, y: usize) {
        set(&mut self.bits, y * self.words, x);
    }

    /// Ranks the marked pixels, after they are set.
    pub(crate) fn rank(&mut self) {
        let mut before = 0;
        for (rank, bits) in self.ranks.iter_mut().zip(&self.bits) {
            *rank = before;
            before += bits.count_ones();
        }
    }

    /// Marks the edges of a frame of `width` × `height` pixels drawn without antialiasing, from
    /// its colour and surface planes: each pair of side-by-side or stacked pixels of different
    /// surfaces, or of the same surface with a colour channel more than [`EDGE_LEVELS`] apart
    /// where its number lacks [`NO_INNER_EDGES`]. `columns(y)` says which columns of row
    /// `y` may hold something drawn (beyond them the frame is all background; a pixel beside
    /// them is looked at too), or `None` where the frame has not even cleared the row (it
    /// stands for background, whatever the planes hold there; nothing drawn lies beside it, as a
    /// frame clears a row beyond each drawing's).
    pub fn mark_edges(
        &mut self,
        (color, surfaces): (&[u8], &[u16]),
        (width, height): (u32, u32),
        columns: impl Fn(usize) -> Option<Range<usize>>,
    ) {
        self.reset(width, height);
        let (w, h) = (width as usize, height as usize);
        for y in 0..h {
            let Some(here) = columns(y) else { continue };
            // This row's columns and those of the row below, for the pairs stacked across them.
            let below = if y + 1 < h { columns(y + 1) } else { None };
            let union = [&here, below.as_ref().unwrap_or(&(0..0))]
                .into_iter()
                .filter(|r| !r.is_empty())
                .fold(None, |u: Option<Range<usize>>, r| match u {
                    Some(u) => Some(u.start.min(r.start)..u.end.max(r.end)),
                    None => Some(r.clone()),
                });
            let Some(union) = union else { continue };
            let from = union.start.saturating_sub(1);
            let to = (union.end + 1).min(w);
            let row = (
                &color[y * w * 4..(y + 1) * w * 4],
                &surfaces[y * w..(y + 1) * w],
            );
            let row_bits = y * self.words;
            // Pairs side by side: pixel x and the one on its right.
            for_differing(row, row, from..to.min(w - 1), 1, |x| {
                set(&mut self.bits, row_bits, x);
                set(&mut self.bits, row_bits, x + 1);
            });
            if below.is_some() {
                let next = (y + 1) * w;
                let below = (&color[next * 4..(next + w) * 4], &surfaces[next..next + w]);
                for_differing(row, below, from..to, 0, |x| {
                    set(&mut self.bits, row_bits, x);
                    set(&mut self.bits, row_bits + self.words, x);
                });
            }
        }
        self.rank();
    }

    /// How many pixels are marked.
    pub fn count(&self) -> usize {
        match (self.ranks.last(), self.bits.last()) {
            (Some(&rank), Some(bits)) => (rank + bits.count_ones()) as usize,
            _ => 0,
        }
    }

    /// Bytes held (capacity, not length).
    pub fn bytes(&self) -> usize {
        self.bits.capacity() * 8 + self.ranks.capacity() * 4
    }

    /// The marks for the rasterizer to read.
    pub fn view(&self) -> Marked<'_> {
        Marked {
            bits: &self.bits,
            ranks: &self.ranks,
            words: self.words,
        }
    }
}

/// Sets the bit of pixel `x` of the row whose words start at `row`.
#[inline(always)]
fn set(bits: &mut [u64], row: usize, x: usize) {
    bits[row + x / 64] |= 1 << (x % 64);
}

/// Calls `differs(x)` for each pixel `x` of `xs` in row `a` that differs from pixel
/// `x + offset` of row `b` (each row its colour and surfaces; `xs` shifted by `offset` within
/// `b`, which holds them all): in surface, or in a red, green or blue channel by more than
/// [`EDGE_LEVELS`] within a surface whose number lacks [`NO_INNER_EDGES`]. Four pixels at a
/// time: their surfaces first, and their colours ([`far_pixels`]) only where a pair within one
/// surface may have an edge between them; a short last group is padded with pixels alike.
#[inline(always)]
fn for_differing(
    (colour_a, surface_a): (&[u8], &[u16]),
    (colour_b, surface_b): (&[u8], &[u16]),
    xs: Range<usize>,
    offset: usize,
    mut differs: impl FnMut(usize),
) {
    let mut x = xs.start;
    while x < xs.end {
        let n = (xs.end - x).min(4);
        let quad = |c: &[u8], at: usize| -> [u8; 16] {
            match n {
                4 => c[at * 4..at * 4 + 16].try_into().expect("four pixels"),
                _ => {
                    let mut padded = [0; 16];
                    padded[..n * 4].copy_from_slice(&c[at * 4..(at + n) * 4]);
                    padded
                }
            }
        };
        let (a, b) = (&surface_a[x..x + n], &surface_b[x + offset..x + offset + n]);
        // Most groups: four pairs within surfaces smooth inside.
        if n == 4 && a == b && a.iter().all(|&s| s & NO_INNER_EDGES != 0) {
            x += 4;
            continue;
        }
        let apart = (0..n).fold(0, |m, k| m | ((a[k] != b[k]) as u32) << k);
        // Pairs within a surface that may have edges inside: their colours tell.
        let inner = (0..n).fold(0, |m, k| m | ((a[k] & NO_INNER_EDGES == 0) as u32) << k);
        let mut pixels = apart;
        if inner & !apart != 0 {
            let far = far_pixels(&quad(colour_a, x), &quad(colour_b, x + offset), EDGE_LEVELS);
            pixels |= far & inner;
        }
        while pixels != 0 {
            differs(x + pixels.trailing_zeros() as usize);
            pixels &= pixels - 1;
        }
        x += n;
    }
}

/// A frame's [`EdgeMarks`] as the rasterizer reads them.
#[derive(Clone, Copy, Debug)]
pub struct Marked<'a> {
    bits: &'a [u64],
    ranks: &'a [u32],
    words: usize,
}

impl Marked<'_> {
    /// Whether pixel (`x`, `y`) is marked.
    #[cfg(test)]
    pub fn has(&self, x: usize, y: usize) -> bool {
        self.rank(x, y).is_some()
    }

    /// The rank of pixel (`x`, `y`) where it is marked: where
    /// [`MarkedSamples`](crate::framebuffer::MarkedSamples) keeps its samples.
    #[inline(always)]
    pub fn rank(&self, x: usize, y: usize) -> Option<usize> {
        let word = y * self.words + x / 64;
        let (bits, bit) = (self.bits[word], 1u64 << (x % 64));
        (bits & bit != 0).then(|| (self.ranks[word] + (bits & (bit - 1)).count_ones()) as usize)
    }

    /// Whether any pixel of row `y` from column `x0` to `x1` (inclusive) is marked.
    #[inline(always)]
    pub fn any(&self, y: usize, x0: usize, x1: usize) -> bool {
        let row = &self.bits[y * self.words..(y + 1) * self.words];
        let (first, last) = (x0 / 64, x1 / 64);
        let low = !0u64 << (x0 % 64);
        let high = !0u64 >> (63 - x1 % 64);
        if first == last {
            return row[first] & low & high != 0;
        }
        row[first] & low != 0
            || row[first + 1..last].iter().any(|&w| w != 0)
            || row[last] & high != 0
    }

    /// The marked columns of row `y` from `x0` to `x1` (inclusive), left to right, each with
    /// its pixel's rank ([`Marked::rank`]).
    #[inline(always)]
    pub fn columns(&self, y: usize, x0: usize, x1: usize) -> MarkedColumns<'_> {
        let row = y * self.words..(y + 1) * self.words;
        let (row, ranks) = (&self.bits[row.clone()], &self.ranks[row]);
        let first = x0 / 64;
        let low = row.get(first).map_or(0, |w| w & !(!0u64 << (x0 % 64)));
        MarkedColumns {
            row,
            ranks,
            word: first,
            bits: row.get(first).map_or(0, |w| w & (!0u64 << (x0 % 64))),
            rank: ranks.get(first).map_or(0, |r| r + low.count_ones()),
            end: x1 + 1,
        }
    }
}

/// The marked columns of part of a row and their ranks ([`Marked::columns`]).
pub struct MarkedColumns<'a> {
    row: &'a [u64],
    ranks: &'a [u32],
    word: usize,
    /// The bits of `word` not yet given.
    bits: u64,
    /// The rank of the next marked pixel.
    rank: u32,
    /// The first column past the range.
    end: usize,
}

impl Iterator for MarkedColumns<'_> {
    /// A column and its pixel's rank.
    type Item = (usize, usize);

    #[inline(always)]
    fn next(&mut self) -> Option<(usize, usize)> {
        while self.bits == 0 {
            self.word += 1;
            if self.word * 64 >= self.end || self.word >= self.row.len() {
                return None;
            }
            self.bits = self.row[self.word];
            self.rank = self.ranks[self.word];
        }
        let x = self.word * 64 + self.bits.trailing_zeros() as usize;
        self.bits &= self.bits - 1;
        let rank = self.rank as usize;
        self.rank += 1;
        (x < self.end).then_some((x, rank))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_ranks_and_any_read_the_bits_between_their_bounds() {
        let mut marks = EdgeMarks::default();
        marks.reset(200, 2);
        marks.set(150, 0);
        for x in [0, 5, 63, 64, 65, 130, 199] {
            marks.set(x, 1);
        }
        marks.rank();
        let view = marks.view();
        // Ranks count in reading order: (150, 0) is the first marked pixel.
        let got: Vec<(usize, usize)> = view.columns(1, 5, 130).collect();
        assert_eq!(got, vec![(5, 2), (63, 3), (64, 4), (65, 5), (130, 6)]);
        assert_eq!(view.columns(1, 6, 62).count(), 0);
        assert_eq!(
            view.columns(1, 131, 199).collect::<Vec<_>>(),
            vec![(199, 7)]
        );
        assert_eq!(view.columns(0, 0, 199).collect::<Vec<_>>(), vec![(150, 0)]);
        assert_eq!(marks.count(), 8);
        for y in 0..2 {
            for x in 0..200 {
                let rank = view
                    .columns(y, 0, 199)
                    .find(|&(c, _)| c == x)
                    .map(|(_, r)| r);
                assert_eq!(view.rank(x, y), rank, "({x}, {y})");
            }
        }
        for (x0, x1) in [(0, 199), (1, 4), (6, 62), (66, 129), (64, 64), (131, 198)] {
            let expected = (x0..=x1).any(|x| view.has(x, 1));
            assert_eq!(view.any(1, x0, x1), expected, "{x0}..={x1}");
        }
    }

    #[test]
    fn both_pixels_of_an_edge_are_marked_and_smooth_shading_is_not() {
        // A 6×4 frame: surface 0 in columns 0 to 2 with a gentle ramp of colour, 1 beyond,
        // and column 0 of rows 2 and 3 much brighter than its neighbours.
        let (w, h) = (6usize, 4usize);
        let mut color = vec![0u8; w * h * 4];
        let mut surfaces = vec![0u16; w * h];
        for y in 0..h {
            for x in 0..w {
                let p = y * w + x;
                surfaces[p] = if x < 3 { 0 } else { 1 };
                let level = 100 + x as u8 * 2 + if x == 0 && y >= 2 { 40 } else { 0 };
                color[p * 4..p * 4 + 4].copy_from_slice(&[level, level, level, 255]);
            }
        }
        let mut marks = EdgeMarks::default();
        let all = |_| Some(0..w);
        let marked = |marks: &EdgeMarks| -> Vec<(usize, usize)> {
            let view = marks.view();
            (0..h)
                .flat_map(|y| (0..w).map(move |x| (x, y)))
                .filter(|&(x, y)| view.has(x, y))
                .collect()
        };
        marks.mark_edges((&color, &surfaces), (w as u32, h as u32), all);
        let mut expected: Vec<(usize, usize)> = (0..h).flat_map(|y| [(2, y), (3, y)]).collect();
        let surface_edge = expected.clone();
        expected.extend([(0, 1), (0, 2), (1, 2), (0, 3), (1, 3)]);
        expected.sort_by_key(|&(x, y)| (y, x));
        assert_eq!(marked(&marks), expected);
        assert_eq!(marks.count(), expected.len());
        // Surface 0 convex and smoothly shaded: its bright step is shading, not an edge; the
        // edge between the surfaces stays.
        let smooth: Vec<u16> = surfaces
            .iter()
            .map(|&s| if s == 0 { s | NO_INNER_EDGES } else { s })
            .collect();
        marks.mark_edges((&color, &smooth), (w as u32, h as u32), all);
        let mut expected = surface_edge;
        expected.sort_by_key(|&(x, y)| (y, x));
        assert_eq!(marked(&marks), expected);
        // Rows not yet cleared stand for background whatever they hold: no edge with them, and
        // none within them; a row with nothing drawn is looked at beside the rows that have.
        let columns = |y: usize| match y {
            0 => Some(0..0),
            1 | 2 => Some(1..2),
            _ => None,
        };
        marks.mark_edges((&color, &surfaces), (w as u32, h as u32), columns);
        // Columns 0 to 2 of rows 0 to 2 are looked at, each with its right-hand neighbour:
        // the surface edge between columns 2 and 3, the step between rows 1 and 2 of column 0 and
        // the one from column 0 to 1 in row 2; row 3, not cleared, has none of its own.
        let mut expected = vec![(0, 1), (0, 2), (1, 2)];
        expected.extend((0..3).flat_map(|y| [(2, y), (3, y)]));
        expected.sort_by_key(|&(x, y)| (y, x));
        assert_eq!(marked(&marks), expected);
    }
}
