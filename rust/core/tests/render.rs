//! Properties of whole frames: depth determinism, clipping, culling, buffer reuse, and the
//! belly's silhouette and lighting against their analytic values.

mod common;

use glam::{Mat4, Vec3};
use myomorph_core::BellyShape;
use myomorph_core::Mesh;
use myomorph_core::{Camera, Projection};
use myomorph_core::{Drawable, GeometryKey, RenderSettings, Renderer, SelfOverlap};
use myomorph_core::{Light, Material, Shading};

const BACKGROUND: [u8; 4] = [0, 0, 0, 255];

/// The default muscle's relaxed belly.
const BELLY: BellyShape = BellyShape {
    a: 0.015,
    b: 0.010,
    c: 0.050,
};

/// That belly lying along world x (length), with its width along y and thickness along z, as
/// the default view sees it side-on.
fn belly_mesh(depth: u32) -> Mesh {
    Mesh::ellipsoid(depth, BELLY.c as f32, BELLY.a as f32, BELLY.b as f32)
}

fn settings(shading: Shading) -> RenderSettings {
    RenderSettings {
        shading,
        background: BACKGROUND,
        ..RenderSettings::default()
    }
}

fn covered(renderer: &Renderer) -> usize {
    renderer
        .framebuffer()
        .color()
        .chunks(4)
        .filter(|p| *p != BACKGROUND)
        .count()
}

#[test]
fn drawing_the_same_mesh_twice_gives_identical_depth_and_the_later_colour() {
    let mesh = Mesh::ellipsoid(4, 0.03, 0.02, 0.06);
    let red = Drawable::from_mesh(&mesh, Vec3::new(1.0, 0.0, 0.0));
    let blue = Drawable::from_mesh(&mesh, Vec3::new(0.0, 0.0, 1.0));
    let camera = Camera {
        yaw: 0.4,
        pitch: -0.3,
        ..Camera::default()
    };
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let mut once = Renderer::new(96, 96);
        once.render([blue], &camera, &settings(shading));
        let mut twice = Renderer::new(96, 96);
        twice.render([red, blue], &camera, &settings(shading));
        let (d1, d2) = (
            common::reached_depth(once.framebuffer()),
            common::reached_depth(twice.framebuffer()),
        );
        let depth_diffs = d1
            .iter()
            .zip(d2)
            .filter(|(a, b)| a.to_bits() != b.to_bits())
            .count();
        assert_eq!(
            depth_diffs, 0,
            "{shading:?}: {depth_diffs} depth values differ between one and two draws"
        );
        let colour_diffs = once
            .framebuffer()
            .color()
            .chunks(4)
            .zip(twice.framebuffer().color().chunks(4))
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            colour_diffs, 0,
            "{shading:?}: {colour_diffs} pixels kept the first draw's colour"
        );
        assert!(
            covered(&once) > 500,
            "{shading:?}: only {} pixels drawn",
            covered(&once)
        );
    }
}

#[test]
fn after_the_first_frame_rendering_allocates_nothing() {
    let belly = belly_mesh(4);
    let tendon = Mesh::ellipsoid(3, 0.02, 0.0025, 0.0025);
    let drawables = [
        Drawable {
            fibre_axis: Some(Vec3::X),
            ..Drawable::from_mesh(&belly, Vec3::new(0.58, 0.08, 0.07))
        },
        Drawable::from_mesh(&tendon, Vec3::new(0.82, 0.78, 0.68)),
    ];
    let mut renderer = Renderer::new(120, 90);
    let all_on = RenderSettings {
        antialias: true,
        wireframe: true,
        striation: true,
        show_lights: true,
        ..settings(Shading::Gouraud)
    };
    renderer.render(drawables.iter().copied(), &Camera::default(), &all_on);
    let (bytes, colour_ptr) = (
        renderer.allocated_bytes(),
        renderer.framebuffer().color().as_ptr(),
    );
    for (i, shading) in [
        Shading::Phong,
        Shading::Flat,
        Shading::Gouraud,
        Shading::Phong,
    ]
    .into_iter()
    .enumerate()
    {
        let camera = Camera {
            yaw: i as f32 * 0.7,
            distance: 0.05 + 0.1 * i as f32,
            ..Camera::default()
        };
        renderer.render(
            drawables.iter().copied(),
            &camera,
            &RenderSettings {
                shading,
                ..all_on.clone()
            },
        );
        assert_eq!(
            renderer.allocated_bytes(),
            bytes,
            "frame {i} ({shading:?}) changed the buffers' capacity"
        );
        assert_eq!(
            renderer.framebuffer().color().as_ptr(),
            colour_ptr,
            "frame {i} moved the colour buffer"
        );
    }
}

#[test]
fn nothing_behind_the_camera_is_drawn() {
    let mesh = Mesh::ellipsoid(3, 0.02, 0.02, 0.02);
    let mut renderer = Renderer::new(64, 64);
    // The default eye is at z = 0.3 looking along −z; the mesh sits behind it.
    let behind = RenderSettings {
        model: Mat4::from_translation(Vec3::new(0.0, 0.0, 0.5)),
        ..settings(Shading::Flat)
    };
    renderer.render(
        [Drawable {
            closed: false,
            ..Drawable::from_mesh(&mesh, Vec3::ONE)
        }],
        &Camera::default(),
        &behind,
    );
    assert_eq!(
        covered(&renderer),
        0,
        "{} pixels drawn from behind the eye",
        covered(&renderer)
    );
    assert_eq!(renderer.stats().triangles_drawn, 0);
}

#[test]
fn a_mesh_through_the_near_plane_is_clipped_not_dropped() {
    // A sphere of radius 0.05 around an eye 0.02 from its centre: the near plane (0.01) cuts it.
    let mesh = Mesh::ellipsoid(3, 0.05, 0.05, 0.05);
    let camera = Camera {
        distance: 0.02,
        ..Camera::default()
    };
    let mut renderer = Renderer::new(64, 64);
    renderer.render(
        [Drawable {
            closed: false,
            ..Drawable::from_mesh(&mesh, Vec3::ONE)
        }],
        &camera,
        &settings(Shading::Flat),
    );
    let stats = renderer.stats();
    assert!(
        stats.triangles_clipped > 0,
        "no triangle was clipped: {stats:?}"
    );
    // From inside an open sphere the whole view is covered.
    assert_eq!(
        covered(&renderer),
        64 * 64,
        "the inside of the sphere has holes: {stats:?}"
    );
}

#[test]
fn closed_meshes_lose_their_back_faces_and_open_ones_keep_them() {
    let mesh = Mesh::ellipsoid(4, 0.03, 0.03, 0.03);
    let mut renderer = Renderer::new(64, 64);
    renderer.render(
        [Drawable::from_mesh(&mesh, Vec3::ONE)],
        &Camera::default(),
        &settings(Shading::Flat),
    );
    let closed = renderer.stats();
    renderer.render(
        [Drawable {
            closed: false,
            ..Drawable::from_mesh(&mesh, Vec3::ONE)
        }],
        &Camera::default(),
        &settings(Shading::Flat),
    );
    let open = renderer.stats();
    let fraction = closed.triangles_drawn as f64 / closed.triangles_in as f64;
    assert!(
        (0.4..0.6).contains(&fraction),
        "closed sphere drew {fraction:.3} of its triangles"
    );
    // Every triangle of an open mesh in view is drawn, but for the few snapped to zero area.
    assert!(
        open.triangles_drawn * 100 >= open.triangles_in * 97,
        "open {open:?} vs closed {closed:?}"
    );
}

/// Issue 2: the belly seen side-on covers the area of its outline ellipse, π·c·a, and is
/// brightest where its normal faces the light.
#[test]
fn side_on_belly_covers_its_ellipse_and_is_brightest_facing_the_light() {
    let shape = BELLY;
    let belly = belly_mesh(6);
    let centre = {
        let (lo, hi) = belly.bounds();
        (lo + hi) * 0.5
    };
    let (size, height) = (256u32, 0.12f32);
    let camera = Camera {
        target: centre,
        projection: Projection::Orthographic { height },
        ..Camera::default()
    };
    let to_light = Vec3::new(0.3, 0.8, 0.52).normalize();
    let lit = RenderSettings {
        ambient: 0.0,
        lights: vec![Light::white(centre + to_light * 100.0, 1.0)],
        ..settings(Shading::Phong)
    };
    let drawable = Drawable {
        material: Material {
            ka: 0.0,
            kd: 1.0,
            ks: 0.0,
            shininess: 1.0,
        },
        ..Drawable::from_mesh(&belly, Vec3::new(0.58, 0.08, 0.07))
    };
    let mut renderer = Renderer::new(size, size);
    renderer.render([drawable], &camera, &lit);
    let fb = renderer.framebuffer();

    let px_per_m = size as f64 / height as f64;
    let expected = std::f64::consts::PI * shape.c * px_per_m * shape.a * px_per_m;
    let count = common::reached_depth(fb)
        .iter()
        .filter(|&&d| d < 1.0)
        .count() as f64;
    let error = (count - expected) / expected;
    assert!(
        error.abs() < 0.02,
        "covered {count} pixels, ellipse area {expected:.1}: {:+.2}%",
        error * 100.0
    );

    // World x → column, world y (the belly's width a) → row; the view looks along −z, so the
    // surface point whose normal is `to_light` sits at k·(c²·lx, a²·ly) from the centre.
    let l = to_light.as_dvec3();
    let (c2, a2, b2) = (shape.c * shape.c, shape.a * shape.a, shape.b * shape.b);
    let k = 1.0 / (c2 * l.x * l.x + a2 * l.y * l.y + b2 * l.z * l.z).sqrt();
    let (ex, ey) = (
        size as f64 / 2.0 + k * c2 * l.x * px_per_m,
        size as f64 / 2.0 - k * a2 * l.y * px_per_m,
    );
    let brightness = |x: u32, y: u32| fb.pixel(x, y)[0];
    // The analytic cosine between the ellipsoid's normal and the light at a pixel's centre.
    let cosine = |x: u32, y: u32| {
        let (wx, wy) = (
            (x as f64 + 0.5 - size as f64 / 2.0) / px_per_m,
            (size as f64 / 2.0 - y as f64 - 0.5) / px_per_m,
        );
        let inside = 1.0 - wx * wx / c2 - wy * wy / a2;
        let wz = shape.b * inside.max(0.0).sqrt();
        let n = glam::DVec3::new(wx / c2, wy / a2, wz / b2).normalize();
        n.dot(l)
    };
    let pixels = || (0..size).flat_map(|y| (0..size).map(move |x| (x, y)));
    let peak = pixels().map(|(x, y)| brightness(x, y)).max().unwrap();
    let worst = pixels()
        .filter(|&(x, y)| brightness(x, y) == peak)
        .map(|(x, y)| cosine(x, y))
        .fold(1.0, f64::min);
    assert!(
        worst > 0.98,
        "a pixel at the peak brightness {peak} has n·l = {worst:.4}"
    );
    let at_normal = brightness(ex as u32, ey as u32);
    assert!(
        at_normal + 1 >= peak,
        "where the normal faces the light ({ex:.1},{ey:.1}) brightness is {at_normal}, peak {peak}"
    );
    let (top, bottom) = (
        brightness(
            size / 2,
            (size as f64 / 2.0 - 0.8 * shape.a * px_per_m) as u32,
        ),
        brightness(
            size / 2,
            (size as f64 / 2.0 + 0.8 * shape.a * px_per_m) as u32,
        ),
    );
    assert!(
        top > bottom + 50,
        "lit top {top} should be far brighter than the bottom {bottom}"
    );
}

/// The renderer clears only what the previous frame drew; nothing of that frame may survive.
#[test]
fn a_frame_shows_no_trace_of_the_frame_before() {
    let (big, small) = (
        Mesh::ellipsoid(3, 0.06, 0.05, 0.04),
        Mesh::ellipsoid(3, 0.01, 0.01, 0.01),
    );
    let lights_on = RenderSettings {
        show_lights: true,
        lights: vec![Light::white(Vec3::new(0.05, 0.05, 0.1), 1.0)],
        ..settings(Shading::Gouraud)
    };
    let mut fresh = Renderer::new(80, 60);
    fresh.render(
        [Drawable::from_mesh(&small, Vec3::ONE)],
        &Camera::default(),
        &settings(Shading::Gouraud),
    );
    let mut reused = Renderer::new(80, 60);
    for previous in [
        lights_on.clone(),
        RenderSettings {
            antialias: true,
            ..lights_on.clone()
        },
        lights_on,
    ] {
        reused.render(
            [Drawable::from_mesh(&big, Vec3::ONE)],
            &Camera {
                yaw: 0.5,
                ..Camera::default()
            },
            &previous,
        );
        reused.render(
            [Drawable::from_mesh(&small, Vec3::ONE)],
            &Camera::default(),
            &settings(Shading::Gouraud),
        );
        let stale = fresh
            .framebuffer()
            .color()
            .chunks(4)
            .zip(reused.framebuffer().color().chunks(4))
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            stale, 0,
            "{stale} pixels differ from a fresh render after a frame with {previous:?}"
        );
        assert_eq!(
            common::reached_depth(fresh.framebuffer()),
            common::reached_depth(reused.framebuffer())
        );
    }
}

/// Clearing ahead between frames (`Renderer::settle`, which the page does while it waits for
/// input) changes no frame: a sequence of antialiased frames and previews, each frame a little
/// further round, gives the same pixels, parts and depths whether the renderer settles after
/// every frame or never; and once settled, there is nothing left to settle.
#[test]
fn settling_between_frames_changes_no_frame() {
    let belly = belly_mesh(3);
    let frames = [true, true, false, true, false, false, true];
    let draw = |settle: bool| {
        let mut renderer = Renderer::new(96, 72);
        assert!(
            !renderer.settle(usize::MAX),
            "nothing to settle before a frame"
        );
        let mut out = Vec::new();
        for (k, &antialias) in frames.iter().enumerate() {
            let camera = Camera {
                yaw: 0.3 * k as f32,
                ..Camera::default()
            };
            let settings = RenderSettings {
                antialias,
                ..settings(Shading::Phong)
            };
            renderer.render([Drawable::from_mesh(&belly, Vec3::ONE)], &camera, &settings);
            let fb = renderer.framebuffer();
            out.push((
                fb.color().to_vec(),
                common::reached_parts(&renderer),
                common::reached_depth(fb),
            ));
            if settle {
                let mut slices = 0;
                while renderer.settle(1) {
                    slices += 1;
                }
                assert!(slices < 100, "settling ends");
                assert!(!renderer.settle(usize::MAX));
            }
        }
        out
    };
    let (never, always) = (draw(false), draw(true));
    for (k, (a, b)) in never.iter().zip(&always).enumerate() {
        assert!(
            a == b,
            "frame {k} differs when the renderer settles between frames"
        );
    }
}

/// A broken vertex (NaN or infinite) drops its triangles instead of reaching the rasterizer,
/// whose fixed-point conversion would reject it.
/// Drawables that name their geometry have their vertex normals computed once for all the
/// frames that draw it: every frame of a sequence (the view orbiting, the model turned, the
/// geometry moved under a new key, an old key again, a key reused for a coarser mesh, as a
/// caller might by mistake; and throughout a part numbered beyond what the cache keeps) is the
/// frame a fresh renderer draws from the same drawables unnamed.
#[test]
fn frames_of_named_geometry_are_those_of_unnamed() {
    let belly = belly_mesh(4);
    let mut bent = belly_mesh(4);
    for p in &mut bent.positions {
        p.y += 0.3 * p.x * p.x / 0.01;
    }
    let coarse = belly_mesh(2);
    let tendon = Mesh::ellipsoid(3, 0.02, 0.006, 0.006);
    fn named(mesh: &Mesh, key: GeometryKey) -> Drawable<'_> {
        Drawable {
            geometry: Some(key),
            ..Drawable::from_mesh(mesh, Vec3::new(0.58, 0.08, 0.07))
        }
    }
    let mut renderer = Renderer::new(96, 72);
    let steps: [(&Mesh, u64, f32, f32, Shading, bool); 7] = [
        (&belly, 1, 0.0, 0.0, Shading::Phong, false),
        (&belly, 1, 0.6, 0.0, Shading::Phong, true),
        (&belly, 1, 0.6, 0.4, Shading::Gouraud, false),
        (&bent, 2, 0.6, 0.4, Shading::Phong, false),
        (&belly, 1, 1.2, 0.0, Shading::Phong, true),
        (&coarse, 1, 1.2, 0.0, Shading::Phong, false),
        (&bent, 2, 0.3, 0.0, Shading::Gouraud, true),
    ];
    for (i, &(mesh, pose, yaw, turn, shading, antialias)) in steps.iter().enumerate() {
        let camera = Camera {
            yaw,
            distance: 0.12,
            ..Camera::default()
        };
        let settings = RenderSettings {
            model: glam::Mat4::from_rotation_z(turn),
            antialias,
            ..settings(shading)
        };
        // A part numbered beyond what the cache keeps has its normals computed every frame.
        let tendon_drawable = named(&tendon, (pose, u32::MAX, 3));
        renderer.render(
            [named(mesh, (pose, 0, 4)), tendon_drawable],
            &camera,
            &settings,
        );
        let mut fresh = Renderer::new(96, 72);
        let unnamed = [mesh, &tendon].map(|m| Drawable::from_mesh(m, Vec3::new(0.58, 0.08, 0.07)));
        fresh.render(unnamed, &camera, &settings);
        assert!(
            covered(&fresh) > 100,
            "step {i}: only {} pixels drawn",
            covered(&fresh)
        );
        assert!(
            renderer.framebuffer().color() == fresh.framebuffer().color(),
            "step {i}: the named geometry's frame differs"
        );
    }
}

#[test]
fn triangles_with_non_finite_vertices_are_dropped() {
    let mut mesh = Mesh::ellipsoid(2, 0.03, 0.03, 0.03);
    mesh.positions[0] = Vec3::new(f32::NAN, 0.0, 0.0);
    mesh.positions[1] = Vec3::new(0.0, f32::INFINITY, 0.0);
    let using_broken = mesh
        .triangles
        .iter()
        .filter(|t| t.contains(&0) || t.contains(&1))
        .count();
    let mut renderer = Renderer::new(64, 64);
    let drawable = Drawable {
        closed: false,
        ..Drawable::from_mesh(&mesh, Vec3::ONE)
    };
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        renderer.render([drawable], &Camera::default(), &settings(shading));
        let stats = renderer.stats();
        assert!(
            stats.triangles_drawn + using_broken <= stats.triangles_in,
            "{shading:?}: {stats:?}, {using_broken} broken"
        );
        assert!(
            covered(&renderer) > 100,
            "{shading:?}: the intact triangles vanished too"
        );
    }
}

/// A belly seen three-quarter on, perspective, filling much of a `width` × `height` frame.
fn three_quarter_frame(
    renderer: &mut Renderer,
    mesh: &Mesh,
    shading: Shading,
    antialias: bool,
) -> Vec<u8> {
    let camera = Camera {
        yaw: 0.6,
        pitch: -0.4,
        distance: 0.16,
        ..Camera::default()
    };
    let settings = RenderSettings {
        antialias,
        model: Mat4::from_rotation_z(0.3),
        ..settings(shading)
    };
    let drawable = Drawable::from_mesh(mesh, Vec3::new(0.58, 0.08, 0.07));
    renderer.render([drawable], &camera, &settings);
    renderer.framebuffer().color().to_vec()
}

/// Each pixel of a frame twice as large averaged 2×2 in linear light, as supersampling does.
fn averaged(large: &[u8], width: usize, height: usize) -> Vec<u8> {
    let linear = |s: u8| {
        let s = s as f64 / 255.0;
        if s <= 0.040_45 {
            s / 12.92
        } else {
            ((s + 0.055) / 1.055).powf(2.4)
        }
    };
    let mut out = vec![0; width * height * 4];
    for y in 0..height {
        for x in 0..width {
            for c in 0..4 {
                let mut sum = 0.0;
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let s = large[((2 * y + dy) * width * 2 + 2 * x + dx) * 4 + c];
                    sum += if c == 3 { s as f64 / 255.0 } else { linear(s) };
                }
                let mean = sum / 4.0;
                let encoded = if c == 3 {
                    mean
                } else {
                    if mean <= 0.003_130_8 {
                        12.92 * mean
                    } else {
                        1.055 * mean.powf(1.0 / 2.4) - 0.055
                    }
                };
                out[(y * width + x) * 4 + c] = (encoded * 255.0).round() as u8;
            }
        }
    }
    out
}

/// Multisampling decides coverage and depth at the samples supersampling would shade, so an
/// antialiased frame stays close to the 2×2 average of the same frame drawn twice as large. It
/// multisamples only where the preview shows an edge: where two facets of a flat-shaded surface
/// meet within a pixel and differ by no more than `EDGE_LEVELS` (8), the pixel keeps the one at
/// its centre. Phong shading is evaluated once a pixel instead of once a sample.
#[test]
fn multisampled_frames_resolve_what_supersampling_would() {
    let mesh = belly_mesh(4);
    let (width, height) = (160usize, 120usize);
    let mut small = Renderer::new(width as u32, height as u32);
    let mut large = Renderer::new(2 * width as u32, 2 * height as u32);
    // A channel in a hundred is off by more than a level: flat, by at most `EDGE_LEVELS`
    // (between facets); Phong, by at most a sixteenth (at the highlight and the silhouette,
    // where the light changes fastest within a pixel).
    for (shading, tolerance, share) in [(Shading::Flat, 8, 100), (Shading::Phong, 16, 100)] {
        let multisampled = three_quarter_frame(&mut small, &mesh, shading, true);
        let supersampled = averaged(
            &three_quarter_frame(&mut large, &mesh, shading, false),
            width,
            height,
        );
        let (mut worst, mut differing) = (0, 0);
        for (a, b) in multisampled.iter().zip(&supersampled) {
            let d = a.abs_diff(*b);
            worst = worst.max(d);
            differing += (d > 1) as usize;
        }
        assert!(
            worst <= tolerance,
            "{shading:?}: a channel differs by {worst} from the supersampled frame"
        );
        assert!(
            differing * 10_000 <= multisampled.len() * share,
            "{shading:?}: {differing} channels differ by more than a level"
        );
    }
}

/// Inside a convex surface smoothly shaded, colour changes with the shading alone, so an
/// antialiased frame multisamples it at its silhouette only and keeps the preview elsewhere;
/// where two convex surfaces of one part meet (a tendon through its belly), their edge is
/// smoothed as supersampling smooths it.
#[test]
fn convex_surfaces_are_multisampled_at_their_silhouettes_and_where_they_meet() {
    let (width, height) = (160usize, 120usize);
    let belly = belly_mesh(4);
    // A band across the belly, long along y, poking out of both its faces.
    let band = Mesh::ellipsoid(4, 0.006, 0.03, 0.014);
    let camera = Camera {
        yaw: 0.6,
        pitch: -0.4,
        distance: 0.16,
        ..Camera::default()
    };
    let frame = |renderer: &mut Renderer, overlap, with_band: bool, antialias: bool| {
        let settings = RenderSettings {
            antialias,
            model: Mat4::from_rotation_z(0.3),
            ..settings(Shading::Phong)
        };
        let surface = |mesh, colour| Drawable {
            part: 3,
            self_overlap: overlap,
            ..Drawable::from_mesh(mesh, colour)
        };
        let belly = surface(&belly, Vec3::new(0.58, 0.08, 0.07));
        let band = surface(&band, Vec3::new(0.9, 0.88, 0.8));
        let drawables = if with_band {
            vec![belly, band]
        } else {
            vec![belly]
        };
        renderer.render(drawables, &camera, &settings);
        renderer.framebuffer().color().to_vec()
    };
    let mut small = Renderer::new(width as u32, height as u32);
    let mut large = Renderer::new(2 * width as u32, 2 * height as u32);

    // Where the band and the belly meet, as where either meets the background: close to the
    // supersampled frame, as `multisampled_frames_resolve_what_supersampling_would` asks.
    let multisampled = frame(&mut small, SelfOverlap::Never, true, true);
    let supersampled = averaged(
        &frame(&mut large, SelfOverlap::Never, true, false),
        width,
        height,
    );
    let (mut worst, mut differing) = (0, 0);
    for (a, b) in multisampled.iter().zip(&supersampled) {
        worst = worst.max(a.abs_diff(*b));
        differing += (a.abs_diff(*b) > 1) as usize;
    }
    assert!(
        worst <= 16,
        "a channel differs by {worst} from supersampling"
    );
    assert!(
        differing * 100 <= multisampled.len(),
        "{differing} channels differ by more than a level"
    );
    assert_eq!(
        small.part_at(80, 60),
        Some(3),
        "the band and belly pick as their part"
    );

    // The belly alone: as convex, or as a surface that records where it folds (it has no
    // fold), its still differs from its preview only beside the background; as one that may
    // pass through itself, inside too (its shading's fast changes are then multisampled, at
    // other points of the pixels).
    for overlap in [
        SelfOverlap::Never,
        SelfOverlap::AtFolds,
        SelfOverlap::Anywhere,
    ] {
        let preview = frame(&mut small, overlap, false, false);
        let still = frame(&mut small, overlap, false, true);
        let background = |x: usize, y: usize| preview[(y * width + x) * 4..][..4] == BACKGROUND;
        let inside_changed = (1..height - 1)
            .flat_map(|y| (1..width - 1).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let beside_background =
                    [(0, 0), (-1, 0), (1, 0), (0, -1), (0, 1)]
                        .iter()
                        .any(|&(dx, dy)| {
                            background((x as i32 + dx) as usize, (y as i32 + dy) as usize)
                        });
                let p = (y * width + x) * 4;
                !beside_background && preview[p..p + 4] != still[p..p + 4]
            })
            .count();
        match overlap {
            SelfOverlap::Anywhere => assert!(
                inside_changed > 20,
                "only {inside_changed} inside pixels change"
            ),
            _ => assert_eq!(
                inside_changed, 0,
                "the belly's inside was multisampled, {overlap:?}"
            ),
        }
    }
}

/// A surface that folds over itself: two spheres of one closed mesh, the nearer hiding part of
/// the farther, each rim dark against the other's lit face (the light is at the eye). Claimed
/// to fold ([`SelfOverlap::AtFolds`]), the preview records where the surface covers itself,
/// whichever sphere is drawn first, so the still smooths the nearer rim over the farther
/// sphere as supersampling does; claimed convex, that rim stays as jagged as the preview's.
#[test]
fn a_surface_folding_over_itself_is_multisampled_at_the_fold() {
    let (width, height) = (160usize, 120usize);
    let sphere = |at: Vec3| {
        let mut mesh = Mesh::ellipsoid(4, 0.02, 0.02, 0.02);
        mesh.positions.iter_mut().for_each(|p| *p += at);
        mesh
    };
    let (near, far) = (
        sphere(Vec3::new(-0.008, 0.002, 0.025)),
        sphere(Vec3::new(0.012, -0.003, -0.025)),
    );
    let joined = |first: &Mesh, second: &Mesh| {
        let n = first.positions.len() as u32;
        let mut mesh = first.clone();
        mesh.positions.extend(&second.positions);
        let shifted = second.triangles.iter().map(|t| t.map(|i| i + n));
        mesh.triangles.extend(shifted);
        mesh
    };
    let camera = Camera {
        distance: 0.2,
        ..Camera::default()
    };
    let frame = |renderer: &mut Renderer, mesh: &Mesh, overlap, antialias: bool| {
        let settings = RenderSettings {
            antialias,
            lights: vec![Light::white(Vec3::new(0.0, 0.0, 0.2), 1.0)],
            ..settings(Shading::Phong)
        };
        let drawable = Drawable {
            part: 2,
            self_overlap: overlap,
            ..Drawable::from_mesh(mesh, Vec3::new(0.7, 0.68, 0.6))
        };
        renderer.render([drawable], &camera, &settings);
        renderer.framebuffer().color().to_vec()
    };
    let mut small = Renderer::new(width as u32, height as u32);
    let mut large = Renderer::new(2 * width as u32, 2 * height as u32);
    let near_first = joined(&near, &far);
    let supersampled = averaged(
        &frame(&mut large, &near_first, SelfOverlap::Anywhere, false),
        width,
        height,
    );
    // How far a still is from supersampling: its worst channel, and how many differ by more
    // than a level.
    let apart = |still: &[u8]| {
        let worst = still.iter().zip(&supersampled).map(|(a, b)| a.abs_diff(*b));
        let differing = worst.clone().filter(|&d| d > 1).count();
        (worst.max().unwrap_or(0), differing)
    };
    for mesh in [&near_first, &joined(&far, &near)] {
        let (worst, differing) = apart(&frame(&mut small, mesh, SelfOverlap::AtFolds, true));
        assert!(
            worst <= 16,
            "a channel differs by {worst} from supersampling"
        );
        assert!(
            differing * 100 <= width * height * 4,
            "{differing} channels differ by more than a level"
        );
    }
    // Where the nearer sphere hides the farther, the pick finds their part.
    assert_eq!(
        small.part_at(82, 60),
        Some(2),
        "a pick where the surface covers itself"
    );
    let (worst, _) = apart(&frame(&mut small, &near_first, SelfOverlap::Never, true));
    assert!(
        worst > 48,
        "claimed convex, the fold is within {worst} of supersampling: no fold in view"
    );
}

/// A light's marker picks as nothing, and its rim is smoothed in an antialiased frame as a
/// surface's silhouette is.
#[test]
fn a_lights_marker_is_no_part_and_its_rim_is_antialiased() {
    let (width, height) = (96u32, 72u32);
    let mut renderer = Renderer::new(width, height);
    let camera = Camera {
        distance: 0.3,
        ..Camera::default()
    };
    let frame = |renderer: &mut Renderer, antialias: bool| {
        let settings = RenderSettings {
            antialias,
            show_lights: true,
            lights: vec![Light::white(Vec3::new(0.0, 0.0, 0.05), 1.0)],
            ..settings(Shading::Phong)
        };
        renderer.render(std::iter::empty(), &camera, &settings);
        renderer.framebuffer().color().to_vec()
    };
    let preview = frame(&mut renderer, false);
    let marker: Vec<usize> = (0..preview.len() / 4)
        .filter(|&i| preview[i * 4..i * 4 + 4] != BACKGROUND)
        .collect();
    assert!(
        marker.len() > 20,
        "the marker covers {} pixels",
        marker.len()
    );
    let at = |i: usize| (i as u32 % width, i as u32 / width);
    assert!(marker
        .iter()
        .all(|&i| renderer.part_at(at(i).0, at(i).1).is_none()));
    let still = frame(&mut renderer, true);
    let smoothed = (0..still.len() / 4)
        .filter(|&i| still[i * 4..i * 4 + 4] != preview[i * 4..i * 4 + 4])
        .count();
    assert!(
        smoothed > 8,
        "only {smoothed} pixels of the marker's rim are smoothed"
    );
}
