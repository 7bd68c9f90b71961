//! SSE2, part of every x86-64 processor, so no run-time detection is needed.

use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Sub};

use super::pixel_bits;

#[derive(Clone, Copy, Debug)]
pub struct F32x4(__m128);

/// Four i32 lanes; additions wrap.
#[derive(Clone, Copy, Debug)]
pub struct I32x4(__m128i);

/// The result of a lane-wise comparison: all ones in a set lane.
#[derive(Clone, Copy, Debug)]
pub struct Mask4(__m128);

// SAFETY (every `unsafe` block below): SSE2 is part of the x86-64 baseline, so its intrinsics
// are always available; loads and stores go through arrays of exactly four lanes.

impl F32x4 {
    // SAFETY: `__m128` is four f32 lanes, the layout of `[f32; 4]`.
    pub const ZERO: F32x4 = F32x4(unsafe { std::mem::transmute::<[f32; 4], __m128>([0.0; 4]) });

    #[inline]
    pub fn splat(v: f32) -> F32x4 {
        F32x4(unsafe { _mm_set1_ps(v) })
    }

    /// Lanes 0–2 are x, y and z; lane 3 is whatever the vector holds there.
    #[inline]
    pub fn from_vec3a(v: glam::Vec3A) -> F32x4 {
        F32x4(v.into())
    }

    /// Four vectors' lanes swapped with their positions: lane j of output i is lane i of input j.
    #[inline]
    pub fn transpose4([a, b, c, d]: [F32x4; 4]) -> [F32x4; 4] {
        unsafe {
            let (ab_low, cd_low) = (_mm_unpacklo_ps(a.0, b.0), _mm_unpacklo_ps(c.0, d.0));
            let (ab_high, cd_high) = (_mm_unpackhi_ps(a.0, b.0), _mm_unpackhi_ps(c.0, d.0));
            [
                F32x4(_mm_movelh_ps(ab_low, cd_low)),
                F32x4(_mm_movehl_ps(cd_low, ab_low)),
                F32x4(_mm_movelh_ps(ab_high, cd_high)),
                F32x4(_mm_movehl_ps(cd_high, ab_high)),
            ]
        }
    }

    #[inline]
    pub fn from_vec4(v: glam::Vec4) -> F32x4 {
        F32x4(v.into())
    }

    /// The lanes' bit patterns.
    #[inline]
    pub fn to_bits(self) -> I32x4 {
        I32x4(unsafe { _mm_castps_si128(self.0) })
    }

    /// Lanes with the given bit patterns.
    #[inline]
    pub fn from_bits(bits: I32x4) -> F32x4 {
        F32x4(unsafe { _mm_castsi128_ps(bits.0) })
    }

    #[inline]
    pub fn ge(self, rhs: F32x4) -> Mask4 {
        Mask4(unsafe { _mm_cmpge_ps(self.0, rhs.0) })
    }

    #[inline]
    pub fn from_array(a: [f32; 4]) -> F32x4 {
        F32x4(unsafe { _mm_loadu_ps(a.as_ptr()) })
    }

    #[inline]
    pub fn to_array(self) -> [f32; 4] {
        let mut out = [0.0; 4];
        unsafe { _mm_storeu_ps(out.as_mut_ptr(), self.0) };
        out
    }

    /// Every lane set to lane `lane` (0..4); a constant `lane` folds to one shuffle.
    #[inline]
    pub fn broadcast(self, lane: usize) -> F32x4 {
        F32x4(unsafe {
            match lane & 3 {
                0 => _mm_shuffle_ps::<0x00>(self.0, self.0),
                1 => _mm_shuffle_ps::<0x55>(self.0, self.0),
                2 => _mm_shuffle_ps::<0xaa>(self.0, self.0),
                _ => _mm_shuffle_ps::<0xff>(self.0, self.0),
            }
        })
    }

    /// Each lane truncated toward zero; only for lanes well within the i32 range.
    #[inline]
    pub fn truncate(self) -> I32x4 {
        I32x4(unsafe { _mm_cvttps_epi32(self.0) })
    }

    #[inline]
    pub fn sqrt(self) -> F32x4 {
        F32x4(unsafe { _mm_sqrt_ps(self.0) })
    }

    #[inline]
    pub fn gt(self, rhs: F32x4) -> Mask4 {
        Mask4(unsafe { _mm_cmpgt_ps(self.0, rhs.0) })
    }
}

impl Mask4 {
    /// Lane i set where bit i of `bits` is: the inverse of [`Mask4::bitmask`] (bits above the
    /// fourth are ignored).
    #[inline]
    pub fn from_bitmask(bits: u32) -> Mask4 {
        Mask4(unsafe {
            let lanes = _mm_setr_epi32(1, 2, 4, 8);
            let set = _mm_and_si128(_mm_set1_epi32(bits as i32), lanes);
            _mm_castsi128_ps(_mm_cmpeq_epi32(set, lanes))
        })
    }

    #[inline]
    pub fn select(self, if_true: F32x4, if_false: F32x4) -> F32x4 {
        F32x4(unsafe {
            _mm_or_ps(
                _mm_and_ps(self.0, if_true.0),
                _mm_andnot_ps(self.0, if_false.0),
            )
        })
    }

    #[inline]
    pub fn and(self, rhs: Mask4) -> Mask4 {
        Mask4(unsafe { _mm_and_ps(self.0, rhs.0) })
    }

    #[inline]
    pub fn bitmask(self) -> u32 {
        unsafe { _mm_movemask_ps(self.0) as u32 }
    }
}

impl I32x4 {
    #[inline]
    pub fn from_array(a: [i32; 4]) -> I32x4 {
        I32x4(unsafe { _mm_setr_epi32(a[0], a[1], a[2], a[3]) })
    }

    #[inline]
    pub fn to_array(self) -> [i32; 4] {
        let mut out = [0; 4];
        unsafe { _mm_storeu_si128(out.as_mut_ptr().cast(), self.0) };
        out
    }

    /// Bit i is set when lane i is negative.
    #[inline]
    pub fn sign_mask(self) -> u32 {
        unsafe { _mm_movemask_ps(_mm_castsi128_ps(self.0)) as u32 }
    }

    /// Each lane converted to the nearest f32 (the default rounding mode, which Rust never
    /// changes).
    #[inline]
    pub fn to_f32(self) -> F32x4 {
        F32x4(unsafe { _mm_cvtepi32_ps(self.0) })
    }
}

impl Add for I32x4 {
    type Output = I32x4;
    #[inline]
    fn add(self, rhs: I32x4) -> I32x4 {
        I32x4(unsafe { _mm_add_epi32(self.0, rhs.0) })
    }
}

macro_rules! binary {
    ($type:ident, $trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for $type {
            type Output = $type;
            #[inline]
            fn $method(self, rhs: $type) -> $type {
                $type(unsafe { $intrinsic(self.0, rhs.0) })
            }
        }
    };
}

binary!(F32x4, Add, add, _mm_add_ps);
binary!(F32x4, Sub, sub, _mm_sub_ps);
binary!(F32x4, Mul, mul, _mm_mul_ps);
binary!(F32x4, Div, div, _mm_div_ps);

/// Bit k set where pixel k of the four RGBA8 pixels `a` and `b` hold differs in red, green or
/// blue by more than `levels`.
#[inline]
pub fn far_pixels(a: &[u8; 16], b: &[u8; 16], levels: u8) -> u32 {
    unsafe {
        let (a, b) = (
            _mm_loadu_si128(a.as_ptr().cast()),
            _mm_loadu_si128(b.as_ptr().cast()),
        );
        let apart = _mm_or_si128(_mm_subs_epu8(a, b), _mm_subs_epu8(b, a));
        let beyond = _mm_subs_epu8(apart, _mm_set1_epi8(levels as i8));
        let near = _mm_movemask_epi8(_mm_cmpeq_epi8(beyond, _mm_setzero_si128())) as u32;
        pixel_bits(!near)
    }
}
