//! A frame drawn in bands (several renderers, each holding some of its rows, as the page's
//! workers do) is the frame drawn whole, pixel for pixel: every reference scene and the arm, in
//! uneven bands, with antialiasing, clipping, wireframe and light markers among them.

mod common;

use myomorph_core::{
    bench_scenario, reference_scene, reference_scene_names, Camera, Drawable, RenderSettings,
    Renderer, Rows, Session, ViewParams,
};

/// The frame `draw` makes at `width` × `height`, whole and stitched from bands that start at
/// `cuts`: (whole, stitched) RGBA and the part each pixel picks.
fn whole_and_banded<'a>(
    width: u32,
    height: u32,
    cuts: &[u32],
    drawables: impl Fn() -> Vec<Drawable<'a>>,
    camera: &Camera,
    settings: &RenderSettings,
) -> [(Vec<u8>, Vec<u16>); 2] {
    let mut whole = Renderer::new(width, height);
    whole.render(drawables(), camera, settings);
    let mut colour = Vec::new();
    let mut parts = Vec::new();
    let starts: Vec<u32> = std::iter::once(0).chain(cuts.iter().copied()).collect();
    let ends: Vec<u32> = cuts
        .iter()
        .copied()
        .chain(std::iter::once(height))
        .collect();
    for (&first, &end) in starts.iter().zip(&ends) {
        let mut band = Renderer::new(width, end - first);
        let rows = Rows { first, of: height };
        band.render_rows(drawables(), camera, settings, rows);
        colour.extend_from_slice(band.framebuffer().color());
        parts.extend(common::reached_parts(&band));
    }
    let fb = whole.framebuffer();
    [
        (fb.color().to_vec(), common::reached_parts(&whole)),
        (colour, parts),
    ]
}

fn assert_same(name: &str, width: u32, [whole, banded]: [(Vec<u8>, Vec<u16>); 2]) {
    let differing: Vec<(usize, usize)> = whole
        .0
        .chunks(4)
        .zip(banded.0.chunks(4))
        .enumerate()
        .filter(|(_, (a, b))| a != b)
        .map(|(i, _)| (i % width as usize, i / width as usize))
        .collect();
    assert!(
        differing.is_empty(),
        "{name}: {} pixels differ between the whole frame and its bands, first at {:?}",
        differing.len(),
        &differing[..differing.len().min(5)]
    );
    assert!(whole.1 == banded.1, "{name}: the parts picked differ");
}

#[test]
fn every_reference_scene_drawn_in_bands_is_the_scene_drawn_whole() {
    for name in reference_scene_names() {
        let scene = reference_scene(name).unwrap();
        let h = scene.height;
        let cuts = [h / 3, h / 3 + 1, h - 7];
        let frames = whole_and_banded(
            scene.width,
            h,
            &cuts,
            || scene.drawables().collect(),
            &scene.camera,
            &scene.settings,
        );
        assert_same(name, scene.width, frames);
    }
}

#[test]
fn the_arm_drawn_in_bands_with_antialiasing_is_the_arm_drawn_whole() {
    let scene = bench_scenario("arm").unwrap();
    let (w, h) = (scene.width / 4, scene.height / 4);
    for antialias in [false, true] {
        let settings = RenderSettings {
            antialias,
            wireframe: antialias,
            show_lights: true,
            ..scene.settings.clone()
        };
        let frames = whole_and_banded(
            w,
            h,
            &[h / 2 - 1, h / 2 + 17],
            || scene.drawables().collect(),
            &scene.camera,
            &settings,
        );
        assert_same(&format!("arm, antialias {antialias}"), w, frames);
    }
}

/// Sessions given bands of the image draw, together, the image one session draws whole: the
/// arm antialiased, its pixels and parts, and each band picks the parts of its own rows in the
/// image's coordinates.
#[test]
fn sessions_in_bands_draw_the_whole_session_image() {
    let (width, height) = (96, 70);
    let params = ViewParams {
        aa: true,
        cam: [0.35, -0.3, 0.75, 0.0, 0.0, 0.0],
        ..common::view_params(3, 3)
    };
    let session = |band: Option<(u32, u32)>| {
        let mut s = Session::new(width, height);
        s.use_preset("arm").expect("the arm opens");
        s.set_params(params.clone())
            .expect("the parameters are valid");
        if let Some((first, rows)) = band {
            s.set_band(first, rows);
        }
        s.render();
        s
    };
    let whole = session(None);
    let fb = whole.renderer().framebuffer();
    assert_eq!(whole.band(), (0, height));
    let cuts = [(0, 23), (23, 24), (47, 23)];
    let bands: Vec<Session> = cuts.iter().map(|&c| session(Some(c))).collect();
    let mut colour = Vec::new();
    for (band, &(first, rows)) in bands.iter().zip(&cuts) {
        assert_eq!(band.band(), (first, rows));
        assert_eq!(band.image_size(), (width, height));
        colour.extend_from_slice(band.renderer().framebuffer().color());
        for y in 0..height {
            for x in 0..width {
                let mine = (first..first + rows).contains(&y);
                let expected = if mine { whole.pick(x, y) } else { None };
                assert_eq!(
                    band.pick(x, y),
                    expected,
                    "({x}, {y}) in band {first}+{rows}"
                );
            }
        }
        // The anchors are the image's, whichever rows a session draws.
        assert_eq!(
            band.label_anchors()
                .iter()
                .map(|a| a.to_bits())
                .collect::<Vec<_>>(),
            whole
                .label_anchors()
                .iter()
                .map(|a| a.to_bits())
                .collect::<Vec<_>>()
        );
    }
    assert!(
        colour == fb.color(),
        "the bands' pixels differ from the whole image's"
    );
    assert!(
        common::reached_parts(whole.renderer())
            .iter()
            .filter(|&&p| p != myomorph_core::NO_PART)
            .count()
            > 500,
        "the arm hardly shows: the test would prove little"
    );
    // A band past the image is clamped to its last row.
    let mut last = session(None);
    last.set_band(500, 9);
    assert_eq!(last.band(), (height - 1, 1));
}

/// An antialiased frame drawn right after its preview refines the preview: the image is the
/// one drawn from scratch, whole or in bands. A change between the two (the camera, the band,
/// the model) is drawn anew, never refined from the preview of what came before.
#[test]
fn a_still_after_its_preview_is_the_still_drawn_from_scratch() {
    let (width, height) = (96, 70);
    let params = |yaw: f32| ViewParams {
        aa: true,
        cam: [yaw, -0.3, 0.75, 0.0, 0.0, 0.0],
        ..common::view_params(3, 3)
    };
    let session = |band: Option<(u32, u32)>| {
        let mut s = Session::new(width, height);
        s.use_preset("arm").expect("the arm opens");
        s.set_params(params(0.35))
            .expect("the parameters are valid");
        if let Some((first, rows)) = band {
            s.set_band(first, rows);
        }
        s
    };
    let image = |s: &Session| s.renderer().framebuffer().color().to_vec();
    for band in [None, Some((0, 23)), Some((23, 24)), Some((47, 23))] {
        let mut scratch = session(band);
        scratch.render();
        let mut refined = session(band);
        refined.render_preview();
        let preview = image(&refined);
        refined.render();
        if band.is_none() {
            assert!(image(&refined) != preview, "the still is its preview");
        }
        assert!(
            image(&refined) == image(&scratch),
            "{band:?}: the refined still differs"
        );
        assert_eq!(
            common::reached_parts(refined.renderer()),
            common::reached_parts(scratch.renderer()),
            "{band:?}: parts"
        );
        // Another view between the preview and the still.
        let mut moved = session(band);
        moved.render_preview();
        moved
            .set_params(params(0.5))
            .expect("the parameters are valid");
        moved.render();
        let mut other = session(band);
        other
            .set_params(params(0.5))
            .expect("the parameters are valid");
        other.render();
        assert!(
            image(&moved) == image(&other),
            "{band:?}: a still of a moved view"
        );
        // Another model, and back to the arm.
        moved.render_preview();
        moved.use_preset("fusiform").expect("the fusiform opens");
        moved.use_preset("arm").expect("the arm opens");
        moved.render();
        assert!(
            image(&moved) == image(&other),
            "{band:?}: a still after a model change"
        );
    }
    // Another band between them: the rows of the preview are not the still's.
    let mut rebanded = session(Some((0, 23)));
    rebanded.render_preview();
    rebanded.set_band(23, 24);
    rebanded.render();
    let mut scratch = session(Some((23, 24)));
    scratch.render();
    assert!(
        image(&rebanded) == image(&scratch),
        "a still in a band moved since its preview"
    );
}

/// The estimate of where a frame's work lies, which the page cuts its bands by: every band
/// reports the whole image's, the same as one renderer drawing it whole; it counts every
/// triangle once, and no row it calls empty has anything drawn in it.
#[test]
fn every_band_estimates_the_whole_images_triangles_row_by_row() {
    let scene = bench_scenario("arm").unwrap();
    let (w, h) = (scene.width / 4, scene.height / 4);
    for antialias in [false, true] {
        let settings = RenderSettings {
            antialias,
            ..scene.settings.clone()
        };
        let mut whole = Renderer::new(w, h);
        whole.render(scene.drawables(), &scene.camera, &settings);
        let rows = whole.row_triangles();
        assert_eq!(rows.len(), h as usize);
        let total: f32 = rows.iter().sum();
        let submitted = whole.stats().triangles_in as f32;
        assert!(
            (total - submitted).abs() <= submitted * 1e-4,
            "antialias {antialias}: the rows hold {total} triangles of {submitted}"
        );
        let parts = common::reached_parts(&whole);
        let empty = (0..h as usize)
            .filter(|&y| rows[y] == 0.0)
            .collect::<Vec<_>>();
        assert!(
            !empty.is_empty(),
            "the arm fills every row: the test would prove little"
        );
        for &y in &empty {
            let row = &parts[y * w as usize..(y + 1) * w as usize];
            assert!(
                row.iter().all(|&p| p == myomorph_core::NO_PART),
                "antialias {antialias}: row {y} is estimated empty but has parts drawn"
            );
        }
        for (first, end) in [(0, h / 3), (h / 3, h)] {
            let mut band = Renderer::new(w, end - first);
            band.render_rows(
                scene.drawables(),
                &scene.camera,
                &settings,
                Rows { first, of: h },
            );
            assert_eq!(
                band.row_triangles()
                    .iter()
                    .map(|r| r.to_bits())
                    .collect::<Vec<_>>(),
                rows.iter().map(|r| r.to_bits()).collect::<Vec<_>>(),
                "antialias {antialias}: band {first}..{end} estimates another image"
            );
        }
    }
}
