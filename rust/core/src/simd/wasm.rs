//! wasm `simd128`, compiled in only when the build enables it (`-C target-feature=+simd128`);
//! the page loads that build where the browser validates SIMD, the scalar one elsewhere.

use std::arch::wasm32::*;
use std::ops::{Add, Div, Mul, Sub};

use super::pixel_bits;

#[derive(Clone, Copy, Debug)]
pub struct F32x4(v128);

/// Four i32 lanes; additions wrap.
#[derive(Clone, Copy, Debug)]
pub struct I32x4(v128);

/// The result of a lane-wise comparison: all ones in a set lane.
#[derive(Clone, Copy, Debug)]
pub struct Mask4(v128);

impl F32x4 {
    pub const ZERO: F32x4 = F32x4(f32x4(0.0, 0.0, 0.0, 0.0));

    #[inline]
    pub fn splat(v: f32) -> F32x4 {
        F32x4(f32x4_splat(v))
    }

    /// Lanes 0–2 are x, y and z; lane 3 is whatever the vector holds there.
    #[inline]
    pub fn from_vec3a(v: glam::Vec3A) -> F32x4 {
        F32x4(v.into())
    }

    /// Four vectors' lanes swapped with their positions: lane j of output i is lane i of input j.
    #[inline]
    pub fn transpose4([a, b, c, d]: [F32x4; 4]) -> [F32x4; 4] {
        let (ab_low, cd_low) = (
            i32x4_shuffle::<0, 4, 1, 5>(a.0, b.0),
            i32x4_shuffle::<0, 4, 1, 5>(c.0, d.0),
        );
        let (ab_high, cd_high) = (
            i32x4_shuffle::<2, 6, 3, 7>(a.0, b.0),
            i32x4_shuffle::<2, 6, 3, 7>(c.0, d.0),
        );
        [
            F32x4(i32x4_shuffle::<0, 1, 4, 5>(ab_low, cd_low)),
            F32x4(i32x4_shuffle::<2, 3, 6, 7>(ab_low, cd_low)),
            F32x4(i32x4_shuffle::<0, 1, 4, 5>(ab_high, cd_high)),
            F32x4(i32x4_shuffle::<2, 3, 6, 7>(ab_high, cd_high)),
        ]
    }

    #[inline]
    pub fn from_vec4(v: glam::Vec4) -> F32x4 {
        F32x4(v.into())
    }

    /// The lanes' bit patterns.
    #[inline]
    pub fn to_bits(self) -> I32x4 {
        I32x4(self.0)
    }

    /// Lanes with the given bit patterns.
    #[inline]
    pub fn from_bits(bits: I32x4) -> F32x4 {
        F32x4(bits.0)
    }

    #[inline]
    pub fn ge(self, rhs: F32x4) -> Mask4 {
        Mask4(f32x4_ge(self.0, rhs.0))
    }

    #[inline]
    pub fn from_array(a: [f32; 4]) -> F32x4 {
        F32x4(f32x4(a[0], a[1], a[2], a[3]))
    }

    #[inline]
    pub fn to_array(self) -> [f32; 4] {
        [
            f32x4_extract_lane::<0>(self.0),
            f32x4_extract_lane::<1>(self.0),
            f32x4_extract_lane::<2>(self.0),
            f32x4_extract_lane::<3>(self.0),
        ]
    }

    /// Every lane set to lane `lane` (0..4); a constant `lane` folds to one shuffle.
    #[inline]
    pub fn broadcast(self, lane: usize) -> F32x4 {
        F32x4(match lane & 3 {
            0 => i32x4_shuffle::<0, 0, 0, 0>(self.0, self.0),
            1 => i32x4_shuffle::<1, 1, 1, 1>(self.0, self.0),
            2 => i32x4_shuffle::<2, 2, 2, 2>(self.0, self.0),
            _ => i32x4_shuffle::<3, 3, 3, 3>(self.0, self.0),
        })
    }

    /// Each lane truncated toward zero; only for lanes well within the i32 range.
    #[inline]
    pub fn truncate(self) -> I32x4 {
        I32x4(i32x4_trunc_sat_f32x4(self.0))
    }

    #[inline]
    pub fn sqrt(self) -> F32x4 {
        F32x4(f32x4_sqrt(self.0))
    }

    #[inline]
    pub fn gt(self, rhs: F32x4) -> Mask4 {
        Mask4(f32x4_gt(self.0, rhs.0))
    }
}

impl Mask4 {
    /// Lane i set where bit i of `bits` is: the inverse of [`Mask4::bitmask`] (bits above the
    /// fourth are ignored).
    #[inline]
    pub fn from_bitmask(bits: u32) -> Mask4 {
        let lanes = i32x4(1, 2, 4, 8);
        Mask4(i32x4_eq(v128_and(i32x4_splat(bits as i32), lanes), lanes))
    }

    #[inline]
    pub fn select(self, if_true: F32x4, if_false: F32x4) -> F32x4 {
        F32x4(v128_bitselect(if_true.0, if_false.0, self.0))
    }

    #[inline]
    pub fn and(self, rhs: Mask4) -> Mask4 {
        Mask4(v128_and(self.0, rhs.0))
    }

    #[inline]
    pub fn bitmask(self) -> u32 {
        i32x4_bitmask(self.0) as u32
    }
}

impl I32x4 {
    #[inline]
    pub fn from_array(a: [i32; 4]) -> I32x4 {
        I32x4(i32x4(a[0], a[1], a[2], a[3]))
    }

    #[inline]
    pub fn to_array(self) -> [i32; 4] {
        [
            i32x4_extract_lane::<0>(self.0),
            i32x4_extract_lane::<1>(self.0),
            i32x4_extract_lane::<2>(self.0),
            i32x4_extract_lane::<3>(self.0),
        ]
    }

    /// Bit i is set when lane i is negative.
    #[inline]
    pub fn sign_mask(self) -> u32 {
        i32x4_bitmask(self.0) as u32
    }

    /// Each lane converted to the nearest f32.
    #[inline]
    pub fn to_f32(self) -> F32x4 {
        F32x4(f32x4_convert_i32x4(self.0))
    }
}

impl Add for I32x4 {
    type Output = I32x4;
    #[inline]
    fn add(self, rhs: I32x4) -> I32x4 {
        I32x4(i32x4_add(self.0, rhs.0))
    }
}

macro_rules! binary {
    ($type:ident, $trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for $type {
            type Output = $type;
            #[inline]
            fn $method(self, rhs: $type) -> $type {
                $type($intrinsic(self.0, rhs.0))
            }
        }
    };
}

binary!(F32x4, Add, add, f32x4_add);
binary!(F32x4, Sub, sub, f32x4_sub);
binary!(F32x4, Mul, mul, f32x4_mul);
binary!(F32x4, Div, div, f32x4_div);

/// Bit k set where pixel k of the four RGBA8 pixels `a` and `b` hold differs in red, green or
/// blue by more than `levels`.
#[inline]
pub fn far_pixels(a: &[u8; 16], b: &[u8; 16], levels: u8) -> u32 {
    let (a, b) = (unsafe { v128_load(a.as_ptr().cast()) }, unsafe {
        v128_load(b.as_ptr().cast())
    });
    let apart = v128_or(u8x16_sub_sat(a, b), u8x16_sub_sat(b, a));
    pixel_bits(u8x16_bitmask(u8x16_gt(apart, u8x16_splat(levels))) as u32)
}
