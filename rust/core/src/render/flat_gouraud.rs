//! Flat and Gouraud shading: samples shaded as they come. Flat lights each triangle once, at
//! its centroid; Gouraud lights each vertex once and interpolates the light perspective-correct.
//! Both lay the wireframe over a sample as they shade it.

use glam::{Vec3, Vec3A};

use crate::clip::{ClipVertex, MAX_VARYINGS};
use crate::raster::{colour_samples, Fragment, ScreenVertex, Target};
use crate::shade::Irradiance;

use super::overlay::wire_over;
use super::triangles::{
    interpolate, put, triangles, Geometry, SampleSink, Stage, Varyings, Weights,
};
use super::RenderStats;

/// Shades each sample as it comes with `shade`, from the triangle's `n` varyings (written per
/// vertex by `vary`) and its data from `face`; with `WIRE`, lays the wireframe of half-width
/// `half` over it. The overlay is a type parameter so that frames without it pay nothing per
/// sample (a run-time test there measured 7% of a flat frame).
struct Immediate<'v, V, F, S, const WIRE: bool> {
    n: usize,
    vary: &'v V,
    face: F,
    shade: S,
    half: f32,
}

impl<V, F, FaceData, S, const WIRE: bool> SampleSink for Immediate<'_, V, F, S, WIRE>
where
    V: Fn(usize, &mut [f32; MAX_VARYINGS]),
    F: Fn([usize; 3], bool) -> FaceData,
    FaceData: Copy,
    S: Fn(&FaceData, &Varyings, Weights) -> [u8; 4],
{
    type Face = (Varyings, FaceData);

    #[inline]
    fn mesh_face(&mut self, t: [usize; 3], swapped: bool, back: bool) -> Self::Face {
        let mut vs: Varyings = [[0.0; MAX_VARYINGS]; 3];
        let order = if swapped { [t[0], t[2], t[1]] } else { t };
        for k in 0..3 {
            (self.vary)(order[k], &mut vs[k]);
        }
        (vs, (self.face)(t, back))
    }

    #[inline]
    fn clipped_face(&mut self, t: [usize; 3], fan: [&ClipVertex; 3], back: bool) -> Self::Face {
        (fan.map(|v| v.varyings), (self.face)(t, back))
    }

    #[inline]
    fn sample(
        &mut self,
        (v, face): &Self::Face,
        f: &Fragment,
        sv: &[ScreenVertex; 3],
        color: &mut [u8],
    ) {
        let weights = if self.n > 0 {
            f.perspective(sv)
        } else {
            (0.0, 0.0)
        };
        let mut c = (self.shade)(face, v, weights);
        if WIRE {
            c = wire_over(c, f.edge_distance, self.half);
        }
        color.copy_from_slice(&c);
    }

    #[inline]
    fn pixel(
        &mut self,
        face: &Self::Face,
        f: &Fragment,
        sv: &[ScreenVertex; 3],
        first: usize,
        mask: u8,
        color: &mut [u8],
    ) {
        let mut c = [0; 4];
        self.sample(face, f, sv, &mut c);
        colour_samples(color, first, mask, c);
    }
}

/// The triangle loop with samples shaded as they come ([`Immediate`]).
#[allow(clippy::too_many_arguments)]
fn immediate<V, F, FaceData, S>(
    stage: Stage,
    g: Geometry,
    target: &mut Target,
    n: usize,
    vary: V,
    face: F,
    shade: S,
    stats: &mut RenderStats,
) where
    V: Fn(usize, &mut [f32; MAX_VARYINGS]),
    F: Fn([usize; 3], bool) -> FaceData,
    FaceData: Copy,
    S: Fn(&FaceData, &Varyings, Weights) -> [u8; 4],
{
    let (frame, d) = (stage.frame, stage.drawable);
    match frame.wire_half_width {
        None => {
            let mut sink = Immediate::<V, F, S, false> {
                n,
                vary: &vary,
                face,
                shade,
                half: 0.0,
            };
            triangles(g, target, frame, d, n, &vary, &mut sink, stats);
        }
        Some(half) => {
            let mut sink = Immediate::<V, F, S, true> {
                n,
                vary: &vary,
                face,
                shade,
                half,
            };
            triangles(g, target, frame, d, n, &vary, &mut sink, stats);
        }
    }
}

/// Flat shading: each triangle lit once, at its centroid, by its own normal; with striation
/// the stripes modulate that light per sample.
pub(super) fn draw_flat(stage: Stage, g: Geometry, target: &mut Target, stats: &mut RenderStats) {
    let Stage {
        frame,
        tables,
        drawable: d,
        world,
        surface,
        striation,
    } = stage;
    let face = |t: [usize; 3], flip: bool| {
        let [a, b, c] = t.map(|i| world[i]);
        let mut normal = (b - a).cross(c - a).normalize_or_zero();
        if flip {
            normal = -normal;
        }
        let e = surface.irradiance(frame.lights(), &frame.eye, (a + b + c) / 3.0, normal);
        (e, tables.encode_opaque(surface.colour(&e, 1.0)))
    };
    match striation {
        Some(stripes) => {
            // The object-space position is the one varying: the stripes are fixed to the muscle.
            let positions = d.positions;
            let vary = |i: usize, out: &mut [f32; MAX_VARYINGS]| put(out, 0, positions[i]);
            let shade = |face: &(Irradiance, [u8; 4]), v: &Varyings, b: Weights| {
                let stripe = stripes.factor(interpolate(v, 0, b));
                tables.encode_opaque(surface.colour(&face.0, stripe))
            };
            immediate(stage, g, target, 3, vary, face, shade, stats);
        }
        None => {
            // One colour per triangle: the sample loop only tests depth and stores it.
            let shade = |face: &(Irradiance, [u8; 4]), _: &Varyings, _: Weights| face.1;
            immediate(stage, g, target, 0, |_, _| {}, face, shade, stats);
        }
    }
}

/// Gouraud shading: each vertex lit once into `light`, the diffuse and specular light
/// interpolated per sample (and the object position too, for stripes).
pub(super) fn draw_gouraud(
    stage: Stage,
    g: Geometry,
    normals: &[Vec3A],
    light: &mut Vec<Irradiance>,
    target: &mut Target,
    stats: &mut RenderStats,
) {
    let Stage {
        frame,
        tables,
        drawable: d,
        world,
        surface,
        striation,
    } = stage;
    light.clear();
    for (&p, &normal) in world.iter().zip(normals) {
        let normal = Vec3::from(normal);
        let towards = frame.eye.towards(p);
        // Open surfaces are lit on whichever side faces the viewer.
        let normal = if !d.closed && normal.dot(towards) < 0.0 {
            -normal
        } else {
            normal
        };
        light.push(surface.irradiance(frame.lights(), &frame.eye, p, normal));
    }
    let n = if striation.is_some() { 9 } else { 6 };
    let light = &*light;
    let positions = d.positions;
    let vary = |i: usize, out: &mut [f32; MAX_VARYINGS]| {
        put(out, 0, light[i].diffuse);
        put(out, 3, light[i].specular);
        if n == 9 {
            put(out, 6, positions[i]);
        }
    };
    let shade = |_: &(), v: &Varyings, b: Weights| {
        let e = Irradiance {
            diffuse: interpolate(v, 0, b),
            specular: interpolate(v, 3, b),
        };
        let stripe = match &striation {
            Some(s) => s.factor(interpolate(v, 6, b)),
            None => 1.0,
        };
        tables.encode_opaque(surface.colour(&e, stripe))
    };
    immediate(stage, g, target, n, vary, |_, _| (), shade, stats);
}
