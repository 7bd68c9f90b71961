//! Four-lane vectors: f32 for the lighting's inner loops, i32 for the rasterizer's edge values.
//!
//! Three back-ends with one meaning: SSE2 on x86-64 (always present there), `simd128` on wasm32
//! when the build enables it, and plain arrays everywhere else — the wasm build for browsers
//! without wasm SIMD among them. Every operation is a lane-wise IEEE operation (no fused
//! multiply-add, no approximate reciprocal), so all three compute bit-identical results, and
//! native and browser frames stay equal whichever build the page loads. The `scalar` back-end is
//! compiled for the tests on every target, so that they can hold the others to it.
//!
//! glam's `Vec4` is SIMD too, but it has no lane-wise square root, which every lighting step
//! needs.

#[cfg(target_arch = "x86_64")]
mod sse2;
#[cfg(target_arch = "x86_64")]
pub use sse2::{far_pixels, F32x4, I32x4, Mask4};

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod wasm;
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
pub use wasm::{far_pixels, F32x4, I32x4, Mask4};

#[cfg(any(
    test,
    not(any(
        target_arch = "x86_64",
        all(target_arch = "wasm32", target_feature = "simd128")
    ))
))]
pub mod scalar;
#[cfg(not(any(
    target_arch = "x86_64",
    all(target_arch = "wasm32", target_feature = "simd128")
)))]
pub use scalar::{far_pixels, F32x4, I32x4, Mask4};

/// Four pixels' bits from the bits of their sixteen bytes (bit i for byte i, RGBA by RGBA):
/// pixel k's is set where any of its red, green and blue bytes' is.
#[inline(always)]
fn pixel_bits(bytes: u32) -> u32 {
    let rgb = bytes & 0x7777;
    let any = rgb | rgb >> 1 | rgb >> 2;
    (any & 1) | (any >> 3 & 2) | (any >> 6 & 4) | (any >> 9 & 8)
}

/// Operations built from the back-ends' own, for the back-end in use and for the scalar one
/// the tests hold it to.
macro_rules! derived {
    ($f32x4:ty) => {
        impl $f32x4 {
            /// The x, y and z components of four vectors, each in the lanes of one vector.
            #[inline]
            pub fn transpose3(v: [glam::Vec3A; 4]) -> [$f32x4; 3] {
                let [x, y, z, _] = <$f32x4>::transpose4(v.map(<$f32x4>::from_vec3a));
                [x, y, z]
            }
        }
    };
}

derived!(F32x4);
#[cfg(all(
    test,
    any(
        target_arch = "x86_64",
        all(target_arch = "wasm32", target_feature = "simd128")
    )
))]
derived!(scalar::F32x4);

impl F32x4 {
    /// x, y, z in lanes 0–2, zero in lane 3.
    #[inline]
    pub fn from_vec3(v: glam::Vec3) -> F32x4 {
        F32x4::from_array([v.x, v.y, v.z, 0.0])
    }

    /// Lanes 0–2.
    #[inline]
    pub fn to_vec3(self) -> glam::Vec3 {
        let [x, y, z, _] = self.to_array();
        glam::Vec3::new(x, y, z)
    }
}

#[cfg(test)]
mod tests {
    use super::scalar;
    use super::{F32x4, I32x4, Mask4};

    /// A fixed pseudo-random sequence of awkward f32 values: tiny, huge, negative, zero.
    fn values() -> Vec<f32> {
        let mut state = 0x2545_f491_u32;
        let mut out = vec![0.0, -0.0, 1.0, -1.0, 1e-30, 3.4e38, 0.1, 7.0];
        for _ in 0..400 {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            let magnitude = (state % 1000) as f32 / 37.0 - 13.0;
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            out.push(sign * 2f32.powf(magnitude) * (1.0 + (state >> 8) as f32 / 16_777_216.0));
        }
        out
    }

    fn quads(v: &[f32]) -> impl Iterator<Item = [f32; 4]> + '_ {
        v.windows(4).map(|w| [w[0], w[1], w[2], w[3]])
    }

    fn same(a: [f32; 4], b: [f32; 4]) -> bool {
        a.iter()
            .zip(&b)
            .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
    }

    #[test]
    fn float_lanes_match_the_scalar_back_end_bit_for_bit() {
        let v = values();
        for (a, b) in quads(&v).zip(quads(&v).skip(5)) {
            let (fa, fb) = (F32x4::from_array(a), F32x4::from_array(b));
            let (sa, sb) = (scalar::F32x4::from_array(a), scalar::F32x4::from_array(b));
            let cases = [
                ("add", (fa + fb).to_array(), (sa + sb).to_array()),
                ("sub", (fa - fb).to_array(), (sa - sb).to_array()),
                ("mul", (fa * fb).to_array(), (sa * sb).to_array()),
                ("div", (fa / fb).to_array(), (sa / sb).to_array()),
                (
                    "sqrt",
                    (fa * fa).sqrt().to_array(),
                    (sa * sa).sqrt().to_array(),
                ),
                (
                    "broadcast",
                    fa.broadcast(2).to_array(),
                    sa.broadcast(2).to_array(),
                ),
                (
                    "select",
                    fa.gt(fb).select(fa, fb).to_array(),
                    sa.gt(sb).select(sa, sb).to_array(),
                ),
            ];
            for (name, simd, reference) in cases {
                assert!(
                    same(simd, reference),
                    "{name}({a:?}, {b:?}): {simd:?} vs {reference:?}"
                );
            }
            assert_eq!(fa.gt(fb).bitmask(), sa.gt(sb).bitmask(), "gt({a:?}, {b:?})");
            assert_eq!(
                fa.gt(fb).and(fa.gt(F32x4::ZERO)).bitmask(),
                sa.gt(sb).and(sa.gt(scalar::F32x4::ZERO)).bitmask(),
                "and({a:?}, {b:?})"
            );
        }
    }

    #[test]
    fn transposes_match_the_scalar_back_end() {
        let v = values();
        for w in v.windows(12).step_by(5) {
            let vecs = [0, 1, 2, 3].map(|i| glam::Vec3A::new(w[3 * i], w[3 * i + 1], w[3 * i + 2]));
            let simd = F32x4::transpose3(vecs).map(F32x4::to_array);
            let reference = scalar::F32x4::transpose3(vecs).map(scalar::F32x4::to_array);
            assert_eq!(
                simd.map(|l| l.map(f32::to_bits)),
                reference.map(|l| l.map(f32::to_bits))
            );
            assert_eq!(reference[1], vecs.map(|p| p.y));
        }
    }

    #[test]
    fn four_by_four_transposes_bit_casts_and_ge_match_the_scalar_back_end() {
        let v = values();
        for w in v.windows(16).step_by(3) {
            let quad = |i: usize| [w[4 * i], w[4 * i + 1], w[4 * i + 2], w[4 * i + 3]];
            let simd = F32x4::transpose4([0, 1, 2, 3].map(|i| F32x4::from_array(quad(i))));
            let reference =
                scalar::F32x4::transpose4([0, 1, 2, 3].map(|i| scalar::F32x4::from_array(quad(i))));
            assert!(
                (0..4).all(|i| same(simd[i].to_array(), reference[i].to_array())),
                "{w:?}"
            );
            assert_eq!(reference[2].to_array()[1].to_bits(), quad(1)[2].to_bits());
            let (a, b) = (F32x4::from_array(quad(0)), F32x4::from_array(quad(1)));
            let (sa, sb) = (
                scalar::F32x4::from_array(quad(0)),
                scalar::F32x4::from_array(quad(1)),
            );
            assert_eq!(a.ge(b).bitmask(), sa.ge(sb).bitmask(), "ge({w:?})");
            let bits = w[0].to_bits() & 0b1_1111;
            let (mask, reference) = (Mask4::from_bitmask(bits), scalar::Mask4::from_bitmask(bits));
            assert_eq!(mask.bitmask(), bits & 0b1111, "from_bitmask({bits:#b})");
            assert!(same(
                mask.select(a, b).to_array(),
                reference.select(sa, sb).to_array()
            ));
            assert_eq!(a.to_bits().to_array(), quad(0).map(|x| x.to_bits() as i32));
            assert_eq!(a.to_bits().to_array(), sa.to_bits().to_array());
            assert!(same(F32x4::from_bits(a.to_bits()).to_array(), quad(0)));
        }
        let v4 = glam::Vec4::new(1.0, -2.0, 3.5, f32::NAN);
        assert!(same(F32x4::from_vec4(v4).to_array(), v4.to_array()));
        assert!(same(scalar::F32x4::from_vec4(v4).to_array(), v4.to_array()));
    }

    #[test]
    fn integer_lanes_match_the_scalar_back_end() {
        let v = values();
        let ints: Vec<i32> = v
            .iter()
            .map(|x| (x.to_bits() as i32) >> (x.to_bits() % 7))
            .chain([i32::MIN, i32::MAX, -1, 0, 1, 1 << 29, -(1 << 29) + 1])
            .collect();
        for w in ints.windows(8) {
            let (a, b) = ([w[0], w[1], w[2], w[3]], [w[4], w[5], w[6], w[7]]);
            let (ia, ib) = (I32x4::from_array(a), I32x4::from_array(b));
            let (sa, sb) = (scalar::I32x4::from_array(a), scalar::I32x4::from_array(b));
            assert_eq!((ia + ib).to_array(), (sa + sb).to_array(), "{a:?} + {b:?}");
            assert_eq!(ia.sign_mask(), sa.sign_mask(), "sign_mask({a:?})");
            assert!(
                same(ia.to_f32().to_array(), sa.to_f32().to_array()),
                "to_f32({a:?})"
            );
            assert_eq!(sa.to_f32().to_array(), a.map(|x| x as f32));
            // Truncation, on lanes within ±2^30.
            let f = a.map(|x| (x >> 2) as f32 * 0.75);
            assert_eq!(
                F32x4::from_array(f).truncate().to_array(),
                scalar::F32x4::from_array(f).truncate().to_array(),
                "truncate({f:?})"
            );
        }
    }

    #[test]
    fn far_pixels_match_the_scalar_back_end_and_read_colour_alone() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut byte = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state as u8
        };
        let mut seen = [0usize; 16];
        for round in 0..4000 {
            let a: [u8; 16] = std::array::from_fn(|_| byte());
            // Near `a` in most channels, so that the threshold is crossed both ways.
            let b: [u8; 16] =
                std::array::from_fn(|i| a[i].wrapping_add(byte() % 21).wrapping_sub(10));
            let levels = [0, 8, 9, 255][round % 4];
            let far = super::far_pixels(&a, &b, levels);
            assert_eq!(far, scalar::far_pixels(&a, &b, levels), "{a:?} {b:?}");
            let want = (0..4).fold(0, |m, k| {
                let differs = (0..3).any(|c| a[k * 4 + c].abs_diff(b[k * 4 + c]) > levels);
                m | (differs as u32) << k
            });
            assert_eq!(far, want, "{a:?} {b:?} beyond {levels}");
            seen[far as usize] += 1;
        }
        assert!(seen.iter().all(|&n| n > 0), "every mask met: {seen:?}");
        // Alpha is not looked at.
        let (mut a, b) = ([7u8; 16], [7u8; 16]);
        a[3] = 200;
        assert_eq!(super::far_pixels(&a, &b, 8), 0);
    }
}
