//! The portable back-end: four plain lanes. Used where no SIMD instruction set is available,
//! and in tests as the definition the other back-ends must match.

// Where a SIMD back-end runs, this one exists for the tests, which need not call every
// operation of it.
#![cfg_attr(
    any(
        target_arch = "x86_64",
        all(target_arch = "wasm32", target_feature = "simd128")
    ),
    allow(dead_code)
)]

use std::ops::{Add, Div, Mul, Sub};

use super::pixel_bits;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct F32x4([f32; 4]);

/// Four i32 lanes; additions wrap, as SIMD integer additions do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct I32x4([i32; 4]);

/// The result of a lane-wise comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mask4([bool; 4]);

impl F32x4 {
    pub const ZERO: F32x4 = F32x4([0.0; 4]);

    #[inline]
    pub fn splat(v: f32) -> F32x4 {
        F32x4([v; 4])
    }

    /// Lanes 0–2 are x, y and z; lane 3 is zero.
    #[inline]
    pub fn from_vec3a(v: glam::Vec3A) -> F32x4 {
        F32x4([v.x, v.y, v.z, 0.0])
    }

    /// Four vectors' lanes swapped with their positions: lane j of output i is lane i of input j.
    #[inline]
    pub fn transpose4(v: [F32x4; 4]) -> [F32x4; 4] {
        [0, 1, 2, 3].map(|i| F32x4(v.map(|l| l.0[i])))
    }

    #[inline]
    pub fn from_vec4(v: glam::Vec4) -> F32x4 {
        F32x4(v.to_array())
    }

    /// The lanes' bit patterns.
    #[inline]
    pub fn to_bits(self) -> I32x4 {
        I32x4(self.0.map(|v| v.to_bits() as i32))
    }

    /// Lanes with the given bit patterns.
    #[inline]
    pub fn from_bits(bits: I32x4) -> F32x4 {
        F32x4(bits.0.map(|b| f32::from_bits(b as u32)))
    }

    #[inline]
    pub fn ge(self, rhs: F32x4) -> Mask4 {
        Mask4([0, 1, 2, 3].map(|i| self.0[i] >= rhs.0[i]))
    }

    #[inline]
    pub fn from_array(a: [f32; 4]) -> F32x4 {
        F32x4(a)
    }

    #[inline]
    pub fn to_array(self) -> [f32; 4] {
        self.0
    }

    /// Every lane set to lane `lane` (0..4).
    #[inline]
    pub fn broadcast(self, lane: usize) -> F32x4 {
        F32x4([self.0[lane & 3]; 4])
    }

    /// Each lane truncated toward zero; only for lanes well within the i32 range.
    #[inline]
    pub fn truncate(self) -> I32x4 {
        I32x4(self.0.map(|v| v as i32))
    }

    #[inline]
    pub fn sqrt(self) -> F32x4 {
        F32x4(self.0.map(f32::sqrt))
    }

    #[inline]
    pub fn gt(self, rhs: F32x4) -> Mask4 {
        Mask4([0, 1, 2, 3].map(|i| self.0[i] > rhs.0[i]))
    }
}

impl Mask4 {
    /// Lane i set where bit i of `bits` is: the inverse of [`Mask4::bitmask`] (bits above the
    /// fourth are ignored).
    #[inline]
    pub fn from_bitmask(bits: u32) -> Mask4 {
        Mask4([0, 1, 2, 3].map(|i| bits >> i & 1 != 0))
    }

    /// Lanes of `if_true` where the mask is set, of `if_false` elsewhere.
    #[inline]
    pub fn select(self, if_true: F32x4, if_false: F32x4) -> F32x4 {
        F32x4([0, 1, 2, 3].map(|i| {
            if self.0[i] {
                if_true.0[i]
            } else {
                if_false.0[i]
            }
        }))
    }

    #[inline]
    pub fn and(self, rhs: Mask4) -> Mask4 {
        Mask4([0, 1, 2, 3].map(|i| self.0[i] && rhs.0[i]))
    }

    /// Bit i is set when lane i is.
    #[inline]
    pub fn bitmask(self) -> u32 {
        (0..4).fold(0, |m, i| m | (self.0[i] as u32) << i)
    }
}

impl I32x4 {
    #[inline]
    pub fn from_array(a: [i32; 4]) -> I32x4 {
        I32x4(a)
    }

    #[inline]
    pub fn to_array(self) -> [i32; 4] {
        self.0
    }

    /// Bit i is set when lane i is negative.
    #[inline]
    pub fn sign_mask(self) -> u32 {
        (0..4).fold(0, |m, i| m | ((self.0[i] < 0) as u32) << i)
    }

    /// Each lane converted to the nearest f32.
    #[inline]
    pub fn to_f32(self) -> F32x4 {
        F32x4(self.0.map(|v| v as f32))
    }
}

impl Add for I32x4 {
    type Output = I32x4;
    #[inline]
    fn add(self, rhs: I32x4) -> I32x4 {
        I32x4([0, 1, 2, 3].map(|i| self.0[i].wrapping_add(rhs.0[i])))
    }
}

macro_rules! lanewise {
    ($type:ident, $trait:ident, $method:ident, $op:tt) => {
        impl $trait for $type {
            type Output = $type;
            #[inline]
            fn $method(self, rhs: $type) -> $type {
                $type([0, 1, 2, 3].map(|i| self.0[i] $op rhs.0[i]))
            }
        }
    };
}

lanewise!(F32x4, Add, add, +);
lanewise!(F32x4, Sub, sub, -);
lanewise!(F32x4, Mul, mul, *);
lanewise!(F32x4, Div, div, /);

/// Bit k set where pixel k of the four RGBA8 pixels `a` and `b` hold differs in red, green or
/// blue by more than `levels`.
#[inline]
pub fn far_pixels(a: &[u8; 16], b: &[u8; 16], levels: u8) -> u32 {
    let mut bytes = 0;
    for i in 0..16 {
        bytes |= ((a[i].abs_diff(b[i]) > levels) as u32) << i;
    }
    pixel_bits(bytes)
}
