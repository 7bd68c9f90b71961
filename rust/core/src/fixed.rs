//! Fixed-point screen coordinates for the rasterizer.
//!
//! Vertices are snapped to 1/256 of a sample before any coverage decision, and coverage is then
//! decided in exact integer arithmetic. That is what makes the top-left fill rule hold: two
//! triangles sharing an edge see bit-identical edge values of opposite sign, so every sample on
//! the edge goes to exactly one of them, whatever the floating-point rounding of their vertices.
//!
//! Range: the clipper's guard band keeps coordinates within ±[`MAX_COORD_PX`] samples (2²² in
//! FDot8 units, which the rounding in [`FDot8::from_f32`] needs), so
//! coordinates fit 23 bits and edge-function products (the differences of two coordinates
//! multiplied together) fit 48 bits of an `i64`.

use crate::simd::{F32x4, I32x4};

/// Fractional bits of [`FDot8`].
pub const SUBPIXEL_BITS: u32 = 8;

/// One sample in [`FDot8`] units.
pub const SUBPIXEL_ONE: i32 = 1 << SUBPIXEL_BITS;

/// The largest coordinate magnitude, in samples, the rasterizer accepts.
pub const MAX_COORD_PX: f32 = 16384.0;

/// A screen coordinate in samples with 8 fractional bits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FDot8(pub i32);

impl FDot8 {
    /// Rounds to the nearest 1/256 of a sample, ties to even, by the magic-number trick: adding
    /// 1.5·2²³ leaves no fractional bits in an f32, so the addition itself rounds, and for
    /// magnitudes up to 2²² the sum's bit pattern is the magic number's plus the rounded value.
    /// That is plain IEEE arithmetic, identical on x86 and wasm, where `floor`/`round` would be a
    /// libm call on x86 without SSE4.1 (measured at 4% of a flat-shaded frame), and reading the
    /// bits spares the saturating float-to-int conversion (8% of the arm's flat frame).
    #[inline]
    pub fn from_f32(v: f32) -> FDot8 {
        debug_assert!(
            v.abs() <= MAX_COORD_PX,
            "screen coordinate {v} is outside the guard band of ±{MAX_COORD_PX} samples"
        );
        const MAGIC: f32 = 12_582_912.0;
        FDot8((v * SUBPIXEL_ONE as f32 + MAGIC).to_bits() as i32 - MAGIC.to_bits() as i32)
    }

    /// [`FDot8::from_f32`] of four coordinates, the same bits lane for lane (no range check).
    #[inline]
    pub fn from_f32x4(v: F32x4) -> I32x4 {
        const MAGIC: f32 = 12_582_912.0;
        let bits = (v * F32x4::splat(SUBPIXEL_ONE as f32) + F32x4::splat(MAGIC)).to_bits();
        bits + I32x4::from_array([(MAGIC.to_bits() as i32).wrapping_neg(); 4])
    }

    /// The sample column or row containing this coordinate.
    #[cfg(test)]
    pub fn floor_px(self) -> i32 {
        self.0 >> SUBPIXEL_BITS
    }

    /// The coordinate in samples.
    #[cfg(test)]
    pub fn to_f32(self) -> f32 {
        self.0 as f32 / SUBPIXEL_ONE as f32
    }

    /// The centre of sample `px`, where coverage is decided.
    #[inline]
    pub fn sample_centre(px: i32) -> FDot8 {
        debug_assert!(
            (px.unsigned_abs() as f32) < MAX_COORD_PX,
            "sample {px} out of range"
        );
        FDot8((px << SUBPIXEL_BITS) + SUBPIXEL_ONE / 2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_at_a_time_snap_like_one() {
        let mut values: Vec<f32> =
            vec![0.0, -0.0, 0.5, -0.5, 1.0 / 512.0, 3.0 / 512.0, MAX_COORD_PX];
        values.push(-MAX_COORD_PX);
        let mut state = 0x9e37_79b9_u32;
        for _ in 0..20_000 {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            values.push((state as f32 / u32::MAX as f32 - 0.5) * 2.0 * MAX_COORD_PX);
            values.push((state % 4096) as f32 / 512.0 - 4.0);
        }
        for q in values.chunks_exact(4) {
            let four = FDot8::from_f32x4(F32x4::from_array([q[0], q[1], q[2], q[3]])).to_array();
            assert_eq!(four, [0, 1, 2, 3].map(|k| FDot8::from_f32(q[k]).0), "{q:?}");
        }
    }

    #[test]
    fn snapping_rounds_to_the_nearest_256th_ties_to_even() {
        for (v, expected) in [
            (0.0, 0),
            (1.0, 256),
            (0.5, 128),
            (-0.5, -128),
            (1.0 / 512.0, 0),
            (3.0 / 512.0, 2),
            (-3.25, -832),
            (0.3, 77),
            (1000.3, 256077),
            (MAX_COORD_PX, 1 << 22),
            (-MAX_COORD_PX, -(1 << 22)),
        ] {
            assert_eq!(
                FDot8::from_f32(v).0,
                expected,
                "{v} snapped to {:?}",
                FDot8::from_f32(v)
            );
        }
    }

    #[test]
    fn snapping_agrees_with_rounding_across_the_guard_band() {
        let mut v = -MAX_COORD_PX;
        while v <= MAX_COORD_PX {
            let expected = (v as f64 * SUBPIXEL_ONE as f64).round_ties_even() as i32;
            assert_eq!(FDot8::from_f32(v).0, expected, "{v}");
            v += 0.377;
        }
    }

    #[test]
    fn sample_centres_sit_half_a_sample_in() {
        assert_eq!(FDot8::sample_centre(3).to_f32(), 3.5);
        assert_eq!(FDot8::sample_centre(3).floor_px(), 3);
        assert_eq!(FDot8::sample_centre(-1).floor_px(), -1);
    }
}
