//! Lighting: point lights, materials, the three shading modes and the fibre striation texture.
//!
//! The lighting model is the report's, in linear RGB:
//!
//! I = I_a·k_a·C + Σ_l I_l·L_l·att_l·(k_d·s·C·max(0, n·l) + k_s·max(0, n·h)^m)
//!
//! with C the drawable's colour, L_l the light's colour, s the striation factor (1 without
//! striation), h the Blinn half-vector, and att_l = 1 / (1 + d²/d0²) with d0 =
//! [`FALLOFF_DISTANCE`] when the light has falloff, 1 otherwise. The exponent m is rounded to
//! an integer and raised by repeated squaring: `powf` per light per pixel measured as the
//! single largest cost of Phong shading, and integer exponents are what the model uses anyway.
//!
//! Everything here is plain IEEE f32 arithmetic (no `sin`, `cos`, `powf` per pixel; lane-wise
//! where it runs in [`crate::simd`]), so native and wasm builds shade the same.

use glam::{Vec3, Vec3A};

use crate::limits::MAX_LIGHTS;
use crate::simd::F32x4;

/// Distance at which a light with falloff has half its intensity, metres: about the length of
/// the default muscle, so a light placed beside it lights it evenly end to end.
pub const FALLOFF_DISTANCE: f32 = 0.2;

/// Distance between the centres of two neighbouring fibre stripes, metres (fascicles are a few
/// millimetres across).
pub const STRIATION_PERIOD: f32 = 0.0025;

/// How much of the diffuse term the darkest part of a stripe loses.
pub const STRIATION_DEPTH: f32 = 0.35;

/// A point light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// World position, metres.
    pub position: Vec3,
    /// Linear RGB.
    pub colour: Vec3,
    /// I_l, which scales `colour`.
    pub intensity: f32,
    /// Whether the light dims with distance by att = 1 / (1 + d²/d0²).
    pub falloff: bool,
}

impl Light {
    /// A white light at `position` without falloff.
    pub fn white(position: Vec3, intensity: f32) -> Light {
        Light {
            position,
            colour: Vec3::ONE,
            intensity,
            falloff: false,
        }
    }
}

/// Where lighting is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shading {
    /// One colour per triangle, lit with its face normal at its centroid.
    Flat,
    /// Lighting evaluated at the vertices and interpolated.
    Gouraud,
    /// Normals interpolated and lighting evaluated per sample.
    Phong,
}

/// A surface's coefficients in the lighting model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// k_a, the ambient coefficient.
    pub ka: f32,
    /// k_d, the diffuse coefficient.
    pub kd: f32,
    /// 0 turns the Blinn-Phong highlight off.
    pub ks: f32,
    /// The highlight exponent m, rounded to an integer in [1, 1024] when shading.
    pub shininess: f32,
}

impl Default for Material {
    /// Moist muscle: mostly diffuse with a soft highlight.
    fn default() -> Self {
        Material {
            ka: 1.0,
            kd: 0.9,
            ks: 0.25,
            shininess: 24.0,
        }
    }
}

/// Up to four lights side by side in SIMD lanes, what the per-sample loop reads.
#[derive(Clone, Copy, Debug)]
struct LightGroup {
    x: F32x4,
    y: F32x4,
    z: F32x4,
    /// 1/d0² per light, or 0 for no falloff.
    falloff: F32x4,
    /// 1 in the lanes that hold a light, 0 in the others.
    present: F32x4,
    /// colour × intensity of each light, red, green, blue in lanes 0–2.
    radiance: [F32x4; 4],
    len: usize,
}

impl LightGroup {
    const EMPTY: LightGroup = LightGroup {
        x: F32x4::ZERO,
        y: F32x4::ZERO,
        z: F32x4::ZERO,
        falloff: F32x4::ZERO,
        present: F32x4::ZERO,
        radiance: [F32x4::ZERO; 4],
        len: 0,
    };
}

/// The lights of a frame, prepared once and read for every sample, vertex or face lit.
#[derive(Clone, Copy, Debug)]
pub struct PreparedLights {
    groups: [LightGroup; MAX_LIGHTS / 4],
    group_count: usize,
    /// The same lights one by one, for [`SurfaceModel::phong4`], which puts samples in the lanes.
    singles: [SingleLight; MAX_LIGHTS],
    count: usize,
}

#[derive(Clone, Copy, Debug, Default)]
struct SingleLight {
    position: Vec3,
    /// colour × intensity.
    radiance: Vec3,
    /// 1/d0², or 0 for no falloff.
    falloff: f32,
}

impl Default for PreparedLights {
    fn default() -> Self {
        PreparedLights::new(&[])
    }
}

impl PreparedLights {
    /// The first [`MAX_LIGHTS`] of `lights`.
    pub fn new(lights: &[Light]) -> PreparedLights {
        let lights = &lights[..lights.len().min(MAX_LIGHTS)];
        let mut groups = [LightGroup::EMPTY; MAX_LIGHTS / 4];
        for (group, chunk) in groups.iter_mut().zip(lights.chunks(4)) {
            let lane = |f: &dyn Fn(&Light) -> f32| {
                F32x4::from_array([0, 1, 2, 3].map(|i| chunk.get(i).map_or(0.0, f)))
            };
            *group = LightGroup {
                x: lane(&|l| l.position.x),
                y: lane(&|l| l.position.y),
                z: lane(&|l| l.position.z),
                falloff: lane(&|l| {
                    if l.falloff {
                        1.0 / (FALLOFF_DISTANCE * FALLOFF_DISTANCE)
                    } else {
                        0.0
                    }
                }),
                present: lane(&|_| 1.0),
                radiance: [0, 1, 2, 3].map(|i| {
                    chunk
                        .get(i)
                        .map_or(F32x4::ZERO, |l| F32x4::from_vec3(l.colour * l.intensity))
                }),
                len: chunk.len(),
            };
        }
        let mut singles = [SingleLight::default(); MAX_LIGHTS];
        for (single, l) in singles.iter_mut().zip(lights) {
            *single = SingleLight {
                position: l.position,
                radiance: l.colour * l.intensity,
                falloff: if l.falloff {
                    1.0 / (FALLOFF_DISTANCE * FALLOFF_DISTANCE)
                } else {
                    0.0
                },
            };
        }
        PreparedLights {
            groups,
            group_count: lights.len().div_ceil(4),
            singles,
            count: lights.len(),
        }
    }
}

/// Where the viewer is, for the specular term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eye {
    /// A perspective eye at this world position.
    At(Vec3),
    /// An orthographic view; the unit vector points from the scene towards the viewer.
    Direction(Vec3),
}

impl Eye {
    #[inline]
    pub fn towards(&self, p: Vec3) -> Vec3 {
        match *self {
            Eye::At(eye) => (eye - p).normalize_or_zero(),
            Eye::Direction(d) => d,
        }
    }
}

/// Light arriving at a point, before the surface colour is applied.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Irradiance {
    /// Σ I_l·L_l·att_l·max(0, n·l).
    pub diffuse: Vec3,
    /// Σ I_l·L_l·att_l·max(0, n·h)^m.
    pub specular: Vec3,
}

/// The per-drawable constants of the lighting model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceModel {
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub ks: f32,
    pub exponent: u32,
    /// Squared cosine below which (n·h)^m is under 2⁻¹², finer than the sRGB table resolves;
    /// the highlight is skipped there, which spares its square root, division and power over
    /// most of a surface.
    highlight_cutoff2: f32,
}

impl SurfaceModel {
    pub fn new(colour: Vec3, material: &Material, ambient: f32) -> SurfaceModel {
        let exponent = material.shininess.round().clamp(1.0, 1024.0) as u32;
        // Bisection with `powi` itself rather than a `powf` formula, so every platform finds
        // the same cut-off.
        let (mut lo, mut hi) = (0.0f32, 1.0f32);
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            if powi(mid, exponent) < 1.0 / 4096.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let cutoff = lo;
        SurfaceModel {
            ambient: colour * (ambient * material.ka),
            diffuse: colour * material.kd,
            ks: material.ks,
            exponent,
            highlight_cutoff2: cutoff * cutoff,
        }
    }

    /// Light arriving at `p` with unit normal `n`: one face for flat shading, one vertex for
    /// Gouraud ([`SurfaceModel::phong4`] lights Phong's samples). Always inlined: as a call from
    /// a shading loop it measured 1.3% more instructions on the arm scenario (callgrind).
    ///
    /// Four lights are lit at once, one per SIMD lane: the square roots and divisions of the
    /// light direction and the half-vector are most of the cost, and one lane-wise instruction
    /// does them for four lights. Each lane does exactly the arithmetic of the
    /// one-light-at-a-time formula, and the lights' terms are summed in light order, so the
    /// result is bit for bit the formula's (`lanes_light_like_the_formula` holds it to that).
    #[inline(always)]
    pub fn irradiance(
        &self,
        lights: &PreparedLights,
        viewer: &Eye,
        p: Vec3,
        n: Vec3,
    ) -> Irradiance {
        let v = if self.ks > 0.0 {
            viewer.towards(p)
        } else {
            Vec3::ZERO
        };
        let zero = F32x4::ZERO;
        let one = F32x4::splat(1.0);
        let highlights = self.ks > 0.0;
        let (px, py, pz) = (F32x4::splat(p.x), F32x4::splat(p.y), F32x4::splat(p.z));
        let (nx, ny, nz) = (F32x4::splat(n.x), F32x4::splat(n.y), F32x4::splat(n.z));
        let mut diffuse = zero;
        let mut specular = zero;
        for g in &lights.groups[..lights.group_count] {
            let (tx, ty, tz) = (g.x - px, g.y - py, g.z - pz);
            let cos_times_d = nx * tx + ny * ty + nz * tz;
            let lit = cos_times_d.gt(zero).and(g.present.gt(zero));
            if lit.bitmask() == 0 {
                continue;
            }
            let d2 = tx * tx + ty * ty + tz * tz;
            let inv_d = one / d2.sqrt();
            let attenuation = g.falloff.gt(zero).select(one / (one + d2 * g.falloff), one);
            let facing = lit.select(cos_times_d * inv_d, zero);
            let mut shine = zero;
            if highlights {
                let (vx, vy, vz) = (F32x4::splat(v.x), F32x4::splat(v.y), F32x4::splat(v.z));
                let (hx, hy, hz) = (tx * inv_d + vx, ty * inv_d + vy, tz * inv_d + vz);
                let h2 = hx * hx + hy * hy + hz * hz;
                let cos_h = nx * hx + ny * hy + nz * hz;
                // cos_h / |h| against the cut-off, squared to test before the square root.
                let bright = lit
                    .and(cos_h.gt(zero))
                    .and((cos_h * cos_h).gt(F32x4::splat(self.highlight_cutoff2) * h2));
                if bright.bitmask() != 0 {
                    shine = bright.select(powi4(cos_h / h2.sqrt(), self.exponent), zero);
                }
            }
            for (l, radiance) in g.radiance[..g.len].iter().enumerate() {
                let radiance = *radiance * attenuation.broadcast(l);
                diffuse = diffuse + radiance * facing.broadcast(l);
                specular = specular + radiance * shine.broadcast(l);
            }
        }
        Irradiance {
            diffuse: diffuse.to_vec3(),
            specular: specular.to_vec3(),
        }
    }

    /// The Phong colour of four samples at once, one per lane: for each, the interpolated
    /// (unnormalised) normal `n`, the position `p`, whether it is seen from behind (`flip`, which
    /// turns the normal round) and its striation factor. Lane for lane it does the arithmetic of
    /// glam's `normalize_or_zero` for the normal and the view vector, [`SurfaceModel::irradiance`]
    /// and [`SurfaceModel::colour`], so it returns their colours bit for bit
    /// (`four_samples_shade_like_one`); doing four at a time shares the long chain of square
    /// roots and divisions per sample, which is what bounds Phong's speed. The colours come
    /// back in lanes: red, green and blue of the four samples.
    #[inline]
    pub fn phong4(
        &self,
        lights: &PreparedLights,
        viewer: &Eye,
        n: [Vec3A; 4],
        p: [Vec3A; 4],
        flip: [bool; 4],
        stripe: [f32; 4],
    ) -> [F32x4; 3] {
        let zero = F32x4::ZERO;
        let one = F32x4::splat(1.0);
        let [px, py, pz] = F32x4::transpose3(p);
        let normalize = |x: F32x4, y: F32x4, z: F32x4| {
            let r = one / (x * x + y * y + z * z).sqrt();
            let ok = r.gt(zero).and(F32x4::splat(f32::INFINITY).gt(r));
            (
                ok.select(x * r, zero),
                ok.select(y * r, zero),
                ok.select(z * r, zero),
            )
        };
        let [nx, ny, nz] = F32x4::transpose3(n);
        let (nx, ny, nz) = normalize(nx, ny, nz);
        let sign = F32x4::from_array(flip.map(|f| if f { -1.0 } else { 1.0 }));
        let (nx, ny, nz) = (nx * sign, ny * sign, nz * sign);
        let highlights = self.ks > 0.0;
        let (vx, vy, vz) = match *viewer {
            Eye::At(eye) if highlights => normalize(
                F32x4::splat(eye.x) - px,
                F32x4::splat(eye.y) - py,
                F32x4::splat(eye.z) - pz,
            ),
            Eye::Direction(d) if highlights => {
                (F32x4::splat(d.x), F32x4::splat(d.y), F32x4::splat(d.z))
            }
            _ => (zero, zero, zero),
        };
        let mut diffuse = [zero; 3];
        let mut specular = [zero; 3];
        let cutoff2 = F32x4::splat(self.highlight_cutoff2);
        for light in &lights.singles[..lights.count] {
            let tx = F32x4::splat(light.position.x) - px;
            let ty = F32x4::splat(light.position.y) - py;
            let tz = F32x4::splat(light.position.z) - pz;
            let cos_times_d = nx * tx + ny * ty + nz * tz;
            let lit = cos_times_d.gt(zero);
            if lit.bitmask() == 0 {
                continue;
            }
            let d2 = tx * tx + ty * ty + tz * tz;
            let inv_d = one / d2.sqrt();
            let radiance = light.radiance.to_array().map(F32x4::splat);
            let radiance = if light.falloff > 0.0 {
                let attenuation = one / (one + d2 * F32x4::splat(light.falloff));
                radiance.map(|r| r * attenuation)
            } else {
                radiance
            };
            let facing = lit.select(cos_times_d * inv_d, zero);
            for c in 0..3 {
                diffuse[c] = diffuse[c] + radiance[c] * facing;
            }
            if highlights {
                let (hx, hy, hz) = (tx * inv_d + vx, ty * inv_d + vy, tz * inv_d + vz);
                let h2 = hx * hx + hy * hy + hz * hz;
                let cos_h = nx * hx + ny * hy + nz * hz;
                let bright = lit
                    .and(cos_h.gt(zero))
                    .and((cos_h * cos_h).gt(cutoff2 * h2));
                if bright.bitmask() != 0 {
                    let shine = bright.select(powi4(cos_h / h2.sqrt(), self.exponent), zero);
                    for c in 0..3 {
                        specular[c] = specular[c] + radiance[c] * shine;
                    }
                }
            }
        }
        let stripe = F32x4::from_array(stripe);
        let ks = F32x4::splat(self.ks);
        let channel = |c: usize| {
            F32x4::splat(self.ambient[c])
                + F32x4::splat(self.diffuse[c]) * diffuse[c] * stripe
                + specular[c] * ks
        };
        [channel(0), channel(1), channel(2)]
    }

    /// The linear colour for irradiance `e` and striation factor `s`.
    #[inline]
    pub fn colour(&self, e: &Irradiance, s: f32) -> Vec3 {
        self.ambient + self.diffuse * e.diffuse * s + e.specular * self.ks
    }
}

/// [`powi`] in four lanes, with the same multiplications in the same order.
#[inline]
fn powi4(mut x: F32x4, mut n: u32) -> F32x4 {
    let mut r = F32x4::splat(1.0);
    while n > 0 {
        if n & 1 == 1 {
            r = r * x;
        }
        x = x * x;
        n >>= 1;
    }
    r
}

/// x^n by repeated squaring.
#[inline]
pub fn powi(mut x: f32, mut n: u32) -> f32 {
    let mut r = 1.0;
    while n > 0 {
        if n & 1 == 1 {
            r *= x;
        }
        x *= x;
        n >>= 1;
    }
    r
}

/// Stripes that run along the fibres: a smooth band profile of the object-space coordinate
/// across the fibre axis, so the stripes stay on the muscle as it moves and deforms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Striation {
    /// Unit vector across the fibres, scaled by 1 / period.
    across: Vec3,
}

impl Striation {
    /// Stripes along `fibre_axis` (object space). The coordinate across them is measured along
    /// the object's y axis made perpendicular to the fibres (z if the fibres run along y), so a
    /// muscle lying along x seen side-on shows stripes parallel to its length.
    pub fn new(fibre_axis: Vec3) -> Option<Striation> {
        let axis = fibre_axis.try_normalize()?;
        let reference = if axis.y.abs() > 0.9 { Vec3::Z } else { Vec3::Y };
        let across = (reference - axis * reference.dot(axis)).normalize();
        Some(Striation {
            across: across / STRIATION_PERIOD,
        })
    }

    /// The diffuse factor at object-space point `p`, in [1 − STRIATION_DEPTH, 1].
    #[inline]
    pub fn factor(&self, p: Vec3) -> f32 {
        let t = self.across.dot(p);
        let tri = (2.0 * (t - t.floor()) - 1.0).abs();
        let band = tri * tri * (3.0 - 2.0 * tri);
        1.0 - STRIATION_DEPTH * band
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diffuse_follows_the_cosine_of_the_light_angle() {
        let surface = SurfaceModel::new(
            Vec3::ONE,
            &Material {
                ka: 0.0,
                kd: 1.0,
                ks: 0.0,
                shininess: 1.0,
            },
            0.0,
        );
        let lights = PreparedLights::new(&[Light::white(Vec3::new(0.0, 0.0, 10.0), 1.0)]);
        let viewer = Eye::Direction(Vec3::Z);
        let head_on = surface
            .irradiance(&lights, &viewer, Vec3::ZERO, Vec3::Z)
            .diffuse
            .x;
        let tilted = surface
            .irradiance(&lights, &viewer, Vec3::ZERO, Vec3::new(0.0, 0.6, 0.8))
            .diffuse
            .x;
        let away = surface
            .irradiance(&lights, &viewer, Vec3::ZERO, -Vec3::Z)
            .diffuse
            .x;
        assert!(
            (head_on - 1.0).abs() < 1e-6 && (tilted - 0.8).abs() < 1e-6 && away == 0.0,
            "{head_on} {tilted} {away}"
        );
    }

    #[test]
    fn falloff_halves_intensity_at_the_reference_distance() {
        let surface = SurfaceModel::new(Vec3::ONE, &Material::default(), 0.0);
        let light = Light {
            falloff: true,
            ..Light::white(Vec3::new(0.0, 0.0, FALLOFF_DISTANCE), 1.0)
        };
        let e = surface.irradiance(
            &PreparedLights::new(&[light]),
            &Eye::Direction(Vec3::Z),
            Vec3::ZERO,
            Vec3::Z,
        );
        assert!((e.diffuse.x - 0.5).abs() < 1e-6, "diffuse {}", e.diffuse.x);
    }

    #[test]
    fn highlight_peaks_at_the_mirror_direction() {
        let surface = SurfaceModel::new(
            Vec3::ONE,
            &Material {
                ka: 0.0,
                kd: 0.0,
                ks: 1.0,
                shininess: 16.0,
            },
            0.0,
        );
        let lights = PreparedLights::new(&[Light::white(Vec3::new(1.0, 0.0, 1.0) * 100.0, 1.0)]);
        let mirror = surface.irradiance(
            &lights,
            &Eye::Direction(Vec3::new(-1.0, 0.0, 1.0).normalize()),
            Vec3::ZERO,
            Vec3::Z,
        );
        let off = surface.irradiance(&lights, &Eye::Direction(Vec3::Z), Vec3::ZERO, Vec3::Z);
        assert!(
            mirror.specular.x > 0.99 && off.specular.x < 0.5,
            "mirror {} off {}",
            mirror.specular.x,
            off.specular.x
        );
    }

    /// The lighting formula one light at a time, as the module's doc states it: what the
    /// four-lane [`SurfaceModel::irradiance`] must reproduce bit for bit.
    fn formula(m: &SurfaceModel, lights: &[Light], viewer: &Eye, p: Vec3, n: Vec3) -> Irradiance {
        let mut out = Irradiance::default();
        let v = if m.ks > 0.0 {
            viewer.towards(p)
        } else {
            Vec3::ZERO
        };
        for light in lights.iter().take(MAX_LIGHTS) {
            let to_light = light.position - p;
            let cos_times_d = n.dot(to_light);
            if cos_times_d <= 0.0 {
                continue;
            }
            let d2 = to_light.length_squared();
            let inv_d = 1.0 / d2.sqrt();
            let mut radiance = light.colour * light.intensity;
            if light.falloff {
                radiance *= 1.0 / (1.0 + d2 * (1.0 / (FALLOFF_DISTANCE * FALLOFF_DISTANCE)));
            }
            out.diffuse += radiance * (cos_times_d * inv_d);
            if m.ks > 0.0 {
                let h = to_light * inv_d + v;
                let h2 = h.length_squared();
                let cos_h = n.dot(h);
                if cos_h > 0.0 && cos_h * cos_h > m.highlight_cutoff2 * h2 {
                    out.specular += radiance * powi(cos_h / h2.sqrt(), m.exponent);
                }
            }
        }
        out
    }

    /// Numbers in [-1, 1) from a fixed xorshift sequence.
    fn xorshift(seed: u32) -> impl FnMut() -> f32 {
        let mut state = seed;
        move || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state as f32 / u32::MAX as f32 * 2.0 - 1.0
        }
    }

    /// Case `case` of a random lighting test: `case % light_counts` lights of random position,
    /// colour, intensity and falloff; a surface of `colour` whose highlight is off in every third
    /// case; a perspective viewer in even cases and an orthographic one in odd.
    fn random_lighting(
        next: &mut impl FnMut() -> f32,
        case: usize,
        light_counts: usize,
        colour: Vec3,
    ) -> (Vec<Light>, SurfaceModel, Eye) {
        let lights = (0..case % light_counts)
            .map(|_| Light {
                position: Vec3::new(next(), next(), next()) * 0.4,
                colour: Vec3::new(next().abs(), next().abs(), next().abs()),
                intensity: next().abs() * 2.0,
                falloff: next() > 0.0,
            })
            .collect();
        let material = Material {
            ks: if case % 3 == 0 { 0.0 } else { next().abs() },
            shininess: 1.0 + next().abs() * 60.0,
            ..Material::default()
        };
        let viewer = if case % 2 == 0 {
            Eye::At(Vec3::new(next(), next(), 1.0))
        } else {
            Eye::Direction(Vec3::new(next(), next(), 1.0).normalize())
        };
        (lights, SurfaceModel::new(colour, &material, 0.1), viewer)
    }

    #[test]
    fn lanes_light_like_the_formula() {
        let mut next = xorshift(0x9e37_79b9);
        let mut compared = 0;
        for case in 0..2000 {
            let (lights, m, viewer) = random_lighting(&mut next, case, MAX_LIGHTS + 2, Vec3::ONE);
            let count = lights.len();
            let p = Vec3::new(next(), next(), next()) * 0.05;
            let n = Vec3::new(next(), next(), next()).normalize_or(Vec3::Z);
            let lanes = m.irradiance(&PreparedLights::new(&lights), &viewer, p, n);
            let expected = formula(&m, &lights, &viewer, p, n);
            let bits = |v: Vec3| v.to_array().map(f32::to_bits);
            assert_eq!(
                (bits(lanes.diffuse), bits(lanes.specular)),
                (bits(expected.diffuse), bits(expected.specular)),
                "case {case}, {count} lights: {lanes:?} vs the formula's {expected:?}"
            );
            compared += (expected.specular != Vec3::ZERO) as usize;
        }
        assert!(compared > 200, "only {compared} cases had a highlight");
    }

    #[test]
    fn four_samples_shade_like_one() {
        let mut next = xorshift(0x1234_5677);
        for case in 0..1500 {
            let colour = Vec3::new(0.6, 0.1, 0.08);
            let (lights, m, viewer) = random_lighting(&mut next, case, MAX_LIGHTS + 1, colour);
            let prepared = PreparedLights::new(&lights);
            let n = [0; 4]
                .map(|_| Vec3::new(next(), next(), next()) * if case % 7 == 0 { 0.0 } else { 3.0 });
            let p = [0; 4].map(|_| Vec3::new(next(), next(), next()) * 0.05);
            let flip = [0; 4].map(|_| next() > 0.3);
            let stripe = [0; 4].map(|_| 0.65 + next().abs() * 0.35);
            let [r, g, b] = m
                .phong4(
                    &prepared,
                    &viewer,
                    n.map(Vec3A::from),
                    p.map(Vec3A::from),
                    flip,
                    stripe,
                )
                .map(F32x4::to_array);
            let four = [0, 1, 2, 3].map(|i| Vec3::new(r[i], g[i], b[i]));
            for i in 0..4 {
                let mut normal = n[i].normalize_or_zero();
                if flip[i] {
                    normal = -normal;
                }
                let one = m.colour(&m.irradiance(&prepared, &viewer, p[i], normal), stripe[i]);
                let bits = |v: Vec3| v.to_array().map(f32::to_bits);
                assert_eq!(
                    bits(four[i]),
                    bits(one),
                    "case {case}, lane {i}: {} vs {}",
                    four[i],
                    one
                );
            }
        }
    }

    #[test]
    fn skipped_highlights_are_below_the_table_resolution() {
        for shininess in [1.0, 8.0, 24.0, 100.0, 1000.0] {
            let m = SurfaceModel::new(
                Vec3::ONE,
                &Material {
                    shininess,
                    ..Material::default()
                },
                0.0,
            );
            let cutoff = m.highlight_cutoff2.sqrt();
            let below = powi(cutoff * 0.9999, m.exponent);
            let above = powi(cutoff * 1.0001 + 1e-6, m.exponent);
            assert!(
                below < 1.0 / 4096.0 && above > 0.9 / 4096.0,
                "m = {}: cut-off {cutoff}, {below} .. {above}",
                m.exponent
            );
        }
    }

    #[test]
    fn powi_matches_repeated_multiplication() {
        for n in 0..40 {
            let expected = (0..n).fold(1.0f64, |r, _| r * 0.93);
            assert!(
                (powi(0.93, n) as f64 - expected).abs() < 1e-5,
                "0.93^{n} = {}",
                powi(0.93, n)
            );
        }
    }

    #[test]
    fn stripes_run_along_the_fibres() {
        let s = Striation::new(Vec3::X).unwrap();
        let p = Vec3::new(0.0, 0.3 * STRIATION_PERIOD, 0.01);
        assert_eq!(
            s.factor(p),
            s.factor(p + Vec3::X * 0.05),
            "moving along the fibres changed the stripe"
        );
        let values: Vec<f32> = (0..8)
            .map(|i| s.factor(Vec3::Y * (i as f32 * STRIATION_PERIOD / 8.0)))
            .collect();
        let (lo, hi) = values
            .iter()
            .fold((1f32, 0f32), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        assert!(
            hi - lo > 0.8 * STRIATION_DEPTH,
            "one period across the fibres spans only {lo}..{hi}"
        );
    }
}
