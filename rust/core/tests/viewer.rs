//! The viewer session as the page drives it: parameters in, frames out, files opened or refused
//! without losing what was shown.

use myomorph_core::MeshUnits;
use myomorph_core::{ContractionKindParam, Session, ViewParams};

mod common;

use common::{fixture, view_params};

fn params() -> ViewParams {
    view_params(10, 3)
}

fn viewer() -> Session {
    let mut viewer = Session::new(128, 96);
    viewer.set_params(params()).unwrap();
    viewer.use_preset("fusiform").unwrap();
    viewer
}

fn assert_same_frame(fresh: &Session, travelled: &Session) {
    let pixels = |v: &Session| {
        v.renderer()
            .framebuffer()
            .color()
            .chunks(4)
            .map(|p| p.to_vec())
            .collect::<Vec<_>>()
    };
    let differing = pixels(fresh)
        .iter()
        .zip(pixels(travelled))
        .filter(|(a, b)| **a != *b)
        .count();
    assert_eq!(
        differing, 0,
        "{differing} pixels differ between the fresh and the travelled viewer"
    );
}

/// [`assert_same_frame`], and the same part under every pixel, after `what` changed.
fn assert_same_frame_and_parts(fresh: &Session, travelled: &Session, what: &str) {
    assert_same_frame(fresh, travelled);
    assert_eq!(
        common::reached_parts(fresh.renderer()),
        common::reached_parts(travelled.renderer()),
        "parts differ with {what}"
    );
}

fn drawn_pixels(viewer: &mut Session) -> usize {
    viewer.render();
    let fb = viewer.renderer().framebuffer();
    let background = fb.pixel(0, 0);
    fb.color().chunks(4).filter(|p| *p != background).count()
}

#[test]
fn every_preset_opens_and_renders() {
    let mut viewer = viewer();
    for id in myomorph_core::PRESET_IDS {
        let summary = viewer
            .use_preset(id)
            .unwrap_or_else(|e| panic!("{id}: {e}"));
        assert!(summary.triangles > 0, "{id}: no triangles");
        let [_, _, distance, ..] = summary.view;
        viewer
            .set_params(ViewParams {
                cam: summary.view,
                ..params()
            })
            .unwrap();
        assert!(distance > 0.0, "{id}: view {:?}", summary.view);
        assert!(
            drawn_pixels(&mut viewer) > 100,
            "{id}: almost nothing drawn"
        );
        assert!(!viewer.readouts().is_empty(), "{id}: no readouts");
    }
}

#[test]
fn valid_obj_fixtures_open_and_render() {
    for file in [
        "cube.obj",
        "cornell_box.obj",
        "catmark_torus_creases0.obj",
        "cube-vertex-w-component.obj",
        "cube-vertexcol.obj",
        "smoothing-group-two-squares.obj",
        "issue-161-inconsistent-f.obj",
        "issue-235-usemtl-then-o.obj",
        "issue-295-trianguation-failure.obj",
        "leading-decimal-dot-issue-201.obj",
    ] {
        let mut viewer = viewer();
        let summary = viewer
            // In metres, as written: the test's lights sit around the model then.
            .load_file(file, &fixture(&format!("obj/{file}")), MeshUnits::Metres)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(summary.triangles > 0, "{file}: {summary:?}");
        viewer
            .set_params(ViewParams {
                cam: summary.view,
                ..params()
            })
            .unwrap();
        assert!(
            drawn_pixels(&mut viewer) > 20,
            "{file}: nothing drawn with {summary:?}"
        );
    }
}

#[test]
fn a_cube_written_as_six_groups_becomes_one_closed_muscle() {
    let mut viewer = viewer();
    let summary = viewer
        .load_file("cube.obj", &fixture("obj/cube.obj"), MeshUnits::Auto)
        .unwrap();
    assert_eq!((summary.muscles, summary.surfaces), (1, 0), "{summary:?}");
    let volume = viewer.readouts()[0].relaxed_volume;
    assert!((volume - 8.0).abs() < 1e-6, "cube volume {volume}");
}

#[test]
fn invalid_files_are_refused_with_their_line_and_keep_the_current_model() {
    let mut viewer = viewer();
    let before = viewer.summary();
    for (file, expected) in [
        ("obj/issue-140-zero-face-idx.obj", "line"),
        ("obj/invalid-relative-vertex-index.obj", "line"),
        ("obj/invalid-relative-texture-index.obj", "line"),
        ("obj/test-nan.obj", "line"),
    ] {
        let error = viewer
            .load_file(
                file.rsplit('/').next().unwrap(),
                &fixture(file),
                MeshUnits::Auto,
            )
            .unwrap_err()
            .to_string();
        assert!(
            error.contains(expected) && error.contains(".obj"),
            "{file}: {error}"
        );
        assert_eq!(viewer.summary(), before, "{file} changed the model");
    }
    let error = viewer
        .load_file(
            "notes.txt",
            b"hello there, this is not a model",
            MeshUnits::Auto,
        )
        .unwrap_err()
        .to_string();
    assert!(error.starts_with("notes.txt"), "{error}");
    let error = viewer
        .load_file(
            "bad.json",
            br#"{"format": "myomorph", "version": 1, "muscles": [{"kind": "ellipsoid"}]}"#,
            MeshUnits::Auto,
        )
        .unwrap_err()
        .to_string();
    assert!(error.contains("muscles[0]"), "{error}");
    assert_eq!(viewer.summary(), before);
}

#[test]
fn gltf_morph_targets_become_the_contracted_shape() {
    let mut viewer = viewer();
    let summary = viewer
        .load_file(
            "morph-cube.gltf",
            &fixture("gltf/morph-cube.gltf"),
            MeshUnits::Auto,
        )
        .unwrap();
    assert_eq!(summary.muscles, 1, "{summary:?}");
    viewer
        .set_params(ViewParams {
            frame: 0,
            ..params()
        })
        .unwrap();
    let relaxed = viewer.readouts()[0].length;
    viewer.set_params(params()).unwrap();
    let contracted = viewer.readouts()[0].length;
    assert!(
        contracted != relaxed,
        "the morph target did not change the muscle: {relaxed} → {contracted}"
    );
}

#[test]
fn a_second_obj_gives_the_contracted_shape() {
    let mut viewer = self::viewer();
    viewer
        .load_file(
            "torus.obj",
            &fixture("obj/catmark_torus_creases0.obj"),
            MeshUnits::Auto,
        )
        .unwrap();
    let torus = viewer.readouts()[0].relaxed_volume;
    viewer
        .load_contracted(
            "torus-contracted.obj",
            &fixture("obj/catmark_torus_creases0.obj"),
        )
        .unwrap();
    assert_eq!(viewer.summary().muscles, 1);
    let volume = viewer.readouts()[0].volume;
    assert!(
        (volume - torus).abs() < 1e-9 * torus,
        "morphing a torus to itself changed its volume: {torus} → {volume}"
    );
    let mut fusiform = self::viewer();
    let error = fusiform
        .load_contracted("torus.obj", &fixture("obj/catmark_torus_creases0.obj"))
        .unwrap_err();
    assert!(error.to_string().contains("one closed mesh"), "{error}");
}

#[test]
fn bad_parameters_are_refused_and_the_previous_ones_stay() {
    let mut viewer = viewer();
    let before = viewer.readouts().to_vec();
    for bad in [
        ViewParams {
            degree: 1.5,
            ..params()
        },
        ViewParams {
            frames: 1,
            frame: 0,
            ..params()
        },
        ViewParams {
            frame: 10,
            ..params()
        },
        ViewParams {
            depth: 8,
            ..params()
        },
        ViewParams {
            cam: [0.0, 0.0, f32::NAN, 0.0, 0.0, 0.0],
            ..params()
        },
    ] {
        let error = viewer.set_params(bad.clone()).unwrap_err();
        assert!(!error.to_string().is_empty());
        assert_eq!(viewer.readouts(), before, "{bad:?} changed the pose");
    }
}

/// The parameters as the page sent them before contractions had a duration.
const PAGE_JSON_WITHOUT_DURATION: &str = r#"{"type": "isotonic", "degree": 1, "k": 1.5,
    "frames": 10, "frame": 9, "mode": "exact", "shading": "phong", "depth": 3, "aa": false,
    "striation": false, "wire": false, "cam": [0, 0, 0.3, 0, 0, 0], "pos": [0, 0, 0],
    "rot": [0, 0, 0], "ambient": 0.15,
    "lights": [{"position": [0.1, 0.2, 0.3], "intensity": 1, "colour": 16777215}]}"#;

#[test]
fn parameters_from_before_the_duration_existed_open_with_its_default() {
    let old = ViewParams::from_json(PAGE_JSON_WITHOUT_DURATION).unwrap();
    assert_eq!(old.duration, myomorph_core::DEFAULT_DURATION);
    assert_eq!(
        old,
        params(),
        "the old parameters read as the current ones with duration 1 s"
    );
    let with = PAGE_JSON_WITHOUT_DURATION.replace(r#""depth": 3"#, r#""depth": 3, "duration": 0"#);
    assert_eq!(ViewParams::from_json(&with).unwrap().duration, 0.0);
    let too_long =
        PAGE_JSON_WITHOUT_DURATION.replace(r#""depth": 3"#, r#""depth": 3, "duration": 11"#);
    let error = ViewParams::from_json(&too_long).unwrap_err().to_string();
    assert_eq!(error, "duration: must be in [0, 10], got 11");
}

#[test]
fn json_params_name_unknown_fields() {
    let error = ViewParams::from_json(r#"{"degree": 0.5}"#)
        .unwrap_err()
        .to_string();
    assert!(error.contains("params"), "{error}");
}

#[test]
fn a_frame_depends_only_on_its_parameters_not_on_the_path_to_them() {
    let target = ViewParams {
        kind: ContractionKindParam::Isometric,
        degree: 0.8,
        k: 2.5,
        frames: 12,
        frame: 7,
        depth: 4,
        ..params()
    };
    let mut fresh = Session::new(96, 64);
    fresh.set_params(target.clone()).unwrap();
    fresh.use_preset("fusiform").unwrap();
    fresh.render();
    let mut travelled = viewer();
    for step in [
        ViewParams {
            kind: ContractionKindParam::Isometric,
            ..params()
        },
        ViewParams {
            kind: ContractionKindParam::Isometric,
            degree: 0.8,
            ..params()
        },
        ViewParams {
            kind: ContractionKindParam::Isometric,
            degree: 0.8,
            k: 2.5,
            ..params()
        },
        ViewParams {
            kind: ContractionKindParam::Isometric,
            degree: 0.8,
            k: 2.5,
            frames: 12,
            frame: 11,
            ..params()
        },
        ViewParams {
            depth: 4,
            ..target.clone()
        },
    ] {
        travelled.set_params(step).unwrap();
    }
    travelled.resize(96, 64);
    travelled.render();
    assert_eq!(fresh.readouts(), travelled.readouts());
    assert_same_frame(&fresh, &travelled);
}

#[test]
fn arm_readouts_depend_only_on_the_parameters_not_on_the_frames_shown_before() {
    // Velocities compare a frame with its neighbour and activation is integrated from the
    // contraction's start: neither may remember the frames the viewer showed before.
    for kind in [
        ContractionKindParam::Isotonic,
        ContractionKindParam::Isometric,
    ] {
        let target = ViewParams {
            kind,
            frames: 12,
            frame: 7,
            depth: 2,
            duration: 0.8,
            ..params()
        };
        let mut fresh = Session::new(96, 64);
        fresh.set_params(target.clone()).unwrap();
        fresh.use_preset("arm").unwrap();
        let mut travelled = Session::new(96, 64);
        travelled.set_params(params()).unwrap();
        travelled.use_preset("arm").unwrap();
        for step in [
            ViewParams {
                frame: 11,
                ..target.clone()
            },
            ViewParams {
                frame: 0,
                ..target.clone()
            },
            ViewParams {
                duration: 3.0,
                ..target.clone()
            },
            ViewParams {
                frames: 40,
                frame: 30,
                ..target.clone()
            },
            target.clone(),
        ] {
            travelled.set_params(step).unwrap();
        }
        assert_eq!(fresh.readouts(), travelled.readouts(), "{kind:?}");
        assert_eq!(fresh.joints(), travelled.joints(), "{kind:?}");
        assert_eq!(fresh.net_moment(), travelled.net_moment(), "{kind:?}");
        let elbow = &fresh.joints()[0];
        assert_eq!(elbow.name, "elbow");
    }
}

#[test]
fn wireframe_frames_do_not_depend_on_earlier_frames() {
    let target = ViewParams {
        wire: true,
        cam: [-94.4, 16.0, 0.21, 0.0, 0.0, 0.0],
        ..params()
    };
    let mut fresh = viewer();
    fresh.set_params(target.clone()).unwrap();
    fresh.render();
    let mut travelled = viewer();
    for yaw in [0.0, -20.0, -50.0, -80.0] {
        travelled
            .set_params(ViewParams {
                wire: true,
                cam: [yaw, 5.0, 0.21, 0.0, 0.0, 0.0],
                ..params()
            })
            .unwrap();
        travelled.render();
    }
    travelled.set_params(target).unwrap();
    travelled.render();
    assert_same_frame(&fresh, &travelled);
}

#[test]
fn mesh_files_are_read_in_the_chosen_or_guessed_unit() {
    let mut viewer = viewer();
    // The cube is 2 units on a side: read in metres when guessed, 8 m³.
    let summary = viewer
        .load_file("cube.obj", &fixture("obj/cube.obj"), MeshUnits::Auto)
        .unwrap();
    assert_eq!(summary.units, Some("m"));
    let metres = viewer.readouts()[0].relaxed_volume;
    let distance = summary.view[2];
    for (units, name, factor) in [
        (MeshUnits::Centimetres, "cm", 1e-2),
        (MeshUnits::Millimetres, "mm", 1e-3),
    ] {
        let summary = viewer
            .load_file("cube.obj", &fixture("obj/cube.obj"), units)
            .unwrap();
        assert_eq!(summary.units, Some(name));
        let volume = viewer.readouts()[0].relaxed_volume;
        let want = metres * factor * factor * factor;
        assert!(
            (volume - want).abs() < 1e-6 * want,
            "{name}: {volume} m³, want {want}"
        );
        // The camera frames the smaller model as it framed the larger: distance scales too.
        let scaled = summary.view[2] / (distance * factor as f32);
        assert!(
            (scaled - 1.0).abs() < 0.05,
            "{name}: distance {}",
            summary.view[2]
        );
    }
    // A 200-unit cube is guessed to be millimetres: 0.2 m on a side.
    let big = String::from_utf8(fixture("obj/cube.obj"))
        .unwrap()
        .lines()
        .map(|line| match line.strip_prefix("v ") {
            Some(v) => {
                let scaled: Vec<String> = v
                    .split_whitespace()
                    .map(|c| (c.parse::<f64>().unwrap() * 100.0).to_string())
                    .collect();
                format!("v {}", scaled.join(" "))
            }
            None => line.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    let summary = viewer
        .load_file("big-cube.obj", big.as_bytes(), MeshUnits::Auto)
        .unwrap();
    assert_eq!(summary.units, Some("mm"));
    let volume = viewer.readouts()[0].relaxed_volume;
    assert!((volume - 0.008).abs() < 1e-9, "200 mm cube: {volume} m³");
    // Myomorph models and presets carry their own units.
    assert_eq!(viewer.use_preset("fusiform").unwrap().units, None);
}

#[test]
fn a_contracted_shape_is_read_in_the_relaxed_shape_unit() {
    let mut viewer = viewer();
    viewer
        .load_file(
            "torus.obj",
            &fixture("obj/catmark_torus_creases0.obj"),
            MeshUnits::Millimetres,
        )
        .unwrap();
    let relaxed = viewer.readouts()[0].relaxed_volume;
    let summary = viewer
        .load_contracted(
            "torus-contracted.obj",
            &fixture("obj/catmark_torus_creases0.obj"),
        )
        .unwrap();
    assert_eq!(summary.units, Some("mm"));
    let volume = viewer.readouts()[0].volume;
    assert!(
        (volume - relaxed).abs() < 1e-9 * relaxed,
        "{relaxed} → {volume}"
    );
}

#[test]
fn the_view_frames_open_surfaces_with_the_muscles() {
    // A closed 1 m cube at the origin and an open 1 m square 9 m along x.
    let obj = "o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
o sheet
v 9 0 0.5
v 10 0 0.5
v 10 1 0.5
v 9 1 0.5
f 9 10 11 12
";
    let mut viewer = viewer();
    let summary = viewer
        .load_file("cube-and-sheet.obj", obj.as_bytes(), MeshUnits::Metres)
        .unwrap();
    assert_eq!((summary.muscles, summary.surfaces), (1, 1), "{summary:?}");
    let [_, _, distance, x, y, _] = summary.view;
    assert!(
        (x - 5.0).abs() < 0.1 && (y - 0.5).abs() < 0.1,
        "target {:?}",
        summary.view
    );
    assert!(distance > 10.0, "distance {distance}");
    viewer
        .set_params(ViewParams {
            cam: summary.view,
            ..params()
        })
        .unwrap();
    viewer.render();
    let fb = viewer.renderer().framebuffer();
    let background = fb.pixel(0, 0);
    let (width, height) = (fb.width(), fb.height());
    let drawn_in = |from: u32, to: u32| {
        (from..to)
            .flat_map(|x| (0..height).map(move |y| (x, y)))
            .filter(|&(x, y)| fb.pixel(x, y) != background)
            .count()
    };
    assert!(drawn_in(0, width / 3) > 20, "the cube, on the left");
    assert!(
        drawn_in(2 * width / 3, width) > 20,
        "the sheet, on the right"
    );
}

#[test]
fn objects_stored_with_seams_are_each_a_muscle() {
    // Two unit cubes, each face with its own four vertices, as exporters write meshes split
    // along UV or normal seams. Each is closed once welded, so each is a muscle of its own.
    let corners = |i: u32| [(i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32];
    let quads = CUBE_QUADS;
    let mut obj = String::new();
    for (name, offset) in [("first", 0.0), ("second", 3.0)] {
        obj += &format!("o {name}\n");
        for quad in quads {
            for corner in quad {
                let [x, y, z] = corners(corner);
                obj += &format!("v {} {y} {z}\n", x + offset);
            }
            obj += "f -4 -3 -2 -1\n";
        }
    }
    let mut viewer = viewer();
    let summary = viewer
        .load_file("seams.obj", obj.as_bytes(), MeshUnits::Metres)
        .unwrap();
    assert_eq!((summary.muscles, summary.surfaces), (2, 0), "{summary:?}");
    for readout in viewer.readouts() {
        assert!((readout.relaxed_volume - 1.0).abs() < 1e-6, "{readout:?}");
    }
}

#[test]
fn a_viewer_that_turned_antialiasing_on_and_off_while_the_view_moved_draws_a_fresh_ones_frames() {
    // Each frame clears and resolves only what it and the last one drew: nothing stale may
    // stay behind, in colour, depth or parts.
    let mut travelled = viewer();
    let views = [
        (false, 0.0, 1.0),
        (true, 0.0, 1.0),
        (true, 0.6, 0.7),
        (false, 0.6, 0.7),
        (true, -0.4, 1.6),
        (false, 1.2, 0.5),
        (true, 1.2, 0.5),
        // Close, far and antialiased (a smaller rectangle drawn), close again from elsewhere.
        (false, 0.0, 0.5),
        (true, 0.0, 1.6),
        (false, 0.8, 0.5),
        (false, 2.5, 0.6),
    ];
    for (aa, yaw, zoom) in views {
        let mut p = params();
        p.aa = aa;
        p.cam[0] = yaw;
        p.cam[2] *= zoom;
        travelled.set_params(p.clone()).unwrap();
        travelled.render();
        let mut fresh = viewer();
        fresh.set_params(p).unwrap();
        fresh.render();
        let what = format!("aa {aa}, yaw {yaw}, zoom {zoom}");
        assert_same_frame_and_parts(&fresh, &travelled, &what);
    }
}

#[test]
fn a_band_that_moved_while_the_frame_changed_draws_a_fresh_bands_pixels() {
    // The page's workers keep their sessions and move their bands as they balance, frame to
    // frame: what a band clears and resolves must leave nothing of an earlier frame or band.
    let (width, height) = (201, 141);
    let params = |frame: u32, aa: bool| ViewParams {
        frame,
        aa,
        ..view_params(6, 3)
    };
    let session = |frame: u32, aa: bool, band: (u32, u32)| {
        let mut s = Session::new(width, height);
        s.use_preset("arm").unwrap();
        s.set_params(params(frame, aa)).unwrap();
        s.set_band(band.0, band.1);
        s
    };
    let steps = [
        (5, false, (0, 141)),
        (0, false, (0, 70)),
        (5, false, (0, 70)),
        (5, false, (0, 100)),
        (0, true, (40, 101)),
        (5, true, (40, 101)),
        (5, false, (40, 101)),
        (0, true, (0, 141)),
        (5, false, (0, 141)),
        (2, true, (60, 81)),
    ];
    let mut travelled = session(0, false, (0, 141));
    travelled.render();
    for (frame, aa, band) in steps {
        travelled.set_params(params(frame, aa)).unwrap();
        travelled.set_band(band.0, band.1);
        travelled.render();
        let mut fresh = session(frame, aa, band);
        fresh.render();
        let what = format!("frame {frame}, aa {aa}, band {band:?}");
        assert_same_frame_and_parts(&fresh, &travelled, &what);
    }
}

#[test]
fn every_pixel_a_frame_changes_lies_in_the_rectangle_it_reports() {
    // The page puts only the reported rectangle on its canvas, which keeps the rest: a pixel
    // changed outside it would stay stale on screen.
    let mut viewer = viewer();
    let (width, height) = (128usize, 96usize);
    let whole = |r: myomorph_core::Rect| (r.x0, r.y0, r.x1, r.y1) == (0, 0, 127, 95);
    draws_it_all(&mut viewer, (128, 96), "a new viewer's first frame");
    let views = [
        (false, 0.0, 2.5, 0.0),
        (false, 0.3, 2.5, 0.0),
        (true, 0.3, 2.5, 0.0),
        (true, 0.3, 2.5, 0.05),
        (false, -0.5, 2.0, -0.05),
        (true, 1.2, 3.0, 0.0),
        (false, 1.2, 3.0, 0.0),
        (false, 0.0, 1.0, 0.0),
        (true, 0.4, 2.5, 0.04),
    ];
    let mut small = 0;
    for (aa, yaw, zoom, pan) in views {
        let before = viewer.renderer().framebuffer().color().to_vec();
        let mut p = params();
        p.aa = aa;
        p.cam[0] = yaw;
        p.cam[2] *= zoom;
        p.cam[3] = pan;
        viewer.set_params(p).unwrap();
        viewer.render();
        let changed = viewer.take_changed();
        let after = viewer.renderer().framebuffer().color().to_vec();
        for (i, (a, b)) in before.chunks(4).zip(after.chunks(4)).enumerate() {
            let (x, y) = ((i % width) as i32, (i / width) as i32);
            let inside = x >= changed.x0 && x <= changed.x1 && y >= changed.y0 && y <= changed.y1;
            assert!(
                a == b || inside,
                "pixel ({x}, {y}) changed outside {changed:?} (aa {aa}, yaw {yaw}, zoom {zoom})"
            );
        }
        let area = (changed.x1 - changed.x0 + 1).max(0) * (changed.y1 - changed.y0 + 1).max(0);
        small += usize::from((area as usize) < width * height / 2);
        // Drawn again unchanged, nothing changes outside what it draws.
        viewer.render();
        let again = viewer.take_changed();
        assert_eq!(viewer.renderer().framebuffer().color(), after);
        assert!(
            !whole(again) || zoom <= 1.0,
            "an unchanged far frame changed all of it"
        );
    }
    assert!(
        small >= 6,
        "only {small} of the far frames changed less than half the image"
    );
    viewer.resize(100, 80);
    draws_it_all(&mut viewer, (100, 80), "a resized frame");
    assert!(
        viewer.take_changed().is_empty(),
        "asked again, nothing has changed"
    );
    // A band holds other rows of the image once it moves, though its size stays.
    viewer.set_band(0, 40);
    viewer.render();
    viewer.take_changed();
    viewer.set_band(20, 40);
    draws_it_all(&mut viewer, (100, 40), "a band that moved");
}

/// Renders and checks that the frame, `width` × `height` pixels, changed all of itself since it
/// was last asked, as `what` should.
fn draws_it_all(viewer: &mut Session, (width, height): (i32, i32), what: &str) {
    viewer.render();
    let r = viewer.take_changed();
    assert_eq!(
        (r.x0, r.y0, r.x1, r.y1),
        (0, 0, width - 1, height - 1),
        "{what} changes it all"
    );
}

/// A 160×120 session of the arm (its biceps two-bellied, whose union volume is measured) that
/// measures the bellies' volumes or not, and the camera that frames it.
fn arm_measuring(volumes: bool) -> (Session, [f32; 6]) {
    let mut viewer = Session::new(160, 120);
    viewer.set_volumes(volumes);
    let summary = viewer.use_preset("arm").unwrap();
    (viewer, summary.view)
}

#[test]
fn a_session_without_volumes_draws_the_same_frames_and_reads_all_but_the_volumes() {
    // A band worker's session: the arm (two-bellied biceps, whose union volume is measured)
    // over several frames and after a change of depth.
    let ((mut with, cam), (mut without, _)) = (arm_measuring(true), arm_measuring(false));
    for (frame, depth) in [(0, 3), (4, 3), (9, 3), (9, 4)] {
        let params = ViewParams {
            cam,
            frame,
            depth,
            ..params()
        };
        for v in [&mut with, &mut without] {
            v.set_params(params.clone()).unwrap();
            v.render();
        }
        let what = format!("frame {frame} at depth {depth}");
        assert_same_frame_and_parts(&with, &without, &what);
        for (a, b) in with.readouts().iter().zip(without.readouts()) {
            assert!(
                a.volume > 0.0 && a.relaxed_volume > 0.0,
                "{what}: {} measures",
                a.name
            );
            assert!(
                b.volume.is_nan() && b.relaxed_volume.is_nan(),
                "{what}: {} is NaN",
                b.name
            );
            let unmeasured = myomorph_core::MuscleReadout {
                volume: a.volume,
                relaxed_volume: a.relaxed_volume,
                ..b.clone()
            };
            assert_eq!(*a, unmeasured, "{what}: {}'s other readouts", a.name);
        }
        assert_eq!(with.readouts().len(), without.readouts().len());
    }
    // Turned on again, the next parameters measure, even the same ones.
    without.set_volumes(true);
    let same = ViewParams {
        cam,
        frame: 9,
        depth: 4,
        ..params()
    };
    without.set_params(same).unwrap();
    assert_eq!(with.readouts(), without.readouts());
}

#[test]
fn frames_that_leave_their_volumes_read_once_measured_as_though_posed_with_them() {
    // The page's render worker: every frame of the contraction is drawn before its volumes are
    // measured; the camera alone poses nothing, so nothing is due after an orbit.
    let ((mut with, cam), (mut later, _)) = (arm_measuring(true), arm_measuring(true));
    later.set_volumes_later(true);
    let at = |frame, depth, cam| ViewParams {
        cam,
        frame,
        depth,
        ..params()
    };
    let mut orbited = cam;
    orbited[0] += 0.4;
    for (frame, depth, cam) in [
        (6, 3, cam),
        (2, 3, cam),
        (2, 3, orbited),
        (9, 5, orbited),
        (0, 4, cam),
    ] {
        for v in [&mut with, &mut later] {
            v.set_params(at(frame, depth, cam)).unwrap();
            v.render();
        }
        let what = format!("frame {frame} at depth {depth}");
        // Only the orbit (the same frame and depth as the step before) poses nothing.
        assert_eq!(
            later.volumes_due(),
            !(cam == orbited && depth == 3),
            "{what}: due"
        );
        if later.volumes_due() {
            assert!(
                later.readouts().iter().all(|r| r.volume.is_nan()),
                "{what}: volumes before measuring"
            );
            assert!(
                later.readouts().iter().all(|r| r.relaxed_volume > 0.0),
                "{what}: relaxed volumes"
            );
            later.measure_volumes().unwrap();
        }
        assert!(!later.volumes_due(), "{what}: still due");
        assert!(with.readouts().iter().all(|r| r.volume > 0.0), "{what}");
        assert_eq!(
            with.readouts(),
            later.readouts(),
            "{what}: measured after the frame"
        );
        assert_same_frame_and_parts(&with, &later, &what);
        // Measuring again changes nothing.
        later.measure_volumes().unwrap();
        assert_eq!(with.readouts(), later.readouts(), "{what}: measured twice");
    }
    // A session that measures as it poses never has volumes due.
    assert!(!with.volumes_due());
}

#[test]
fn volumes_measured_after_the_frame_read_as_though_measured_with_it() {
    // The page's first frame: posed and drawn without volumes, measured once it is on screen,
    // without posing again; the next frames measure as a session that always did.
    let ((mut with, cam), (mut later, _)) = (arm_measuring(true), arm_measuring(false));
    let at = |frame, depth| ViewParams {
        cam,
        frame,
        depth,
        ..params()
    };
    for v in [&mut with, &mut later] {
        v.set_params(at(6, 3)).unwrap();
        v.render();
    }
    assert!(later.readouts().iter().all(|r| r.volume.is_nan()));
    later.measure_volumes().unwrap();
    assert!(with.readouts().iter().all(|r| r.volume > 0.0));
    assert_eq!(
        with.readouts(),
        later.readouts(),
        "measured after the frame"
    );
    assert_same_frame_and_parts(&with, &later, "the frame measured after");
    // Measuring again changes nothing; later frames and depths measure.
    later.measure_volumes().unwrap();
    assert_eq!(with.readouts(), later.readouts(), "measured twice");
    for (frame, depth) in [(2, 3), (9, 5)] {
        for v in [&mut with, &mut later] {
            v.set_params(at(frame, depth)).unwrap();
        }
        assert_eq!(
            with.readouts(),
            later.readouts(),
            "frame {frame} at depth {depth}"
        );
    }
    // A session with nothing posed yet only turns them on.
    let mut fresh = Session::new(16, 12);
    fresh.set_volumes(false);
    fresh.measure_volumes().unwrap();
    fresh.use_preset("arm").unwrap();
    fresh.set_params(at(2, 3)).unwrap();
    assert!(fresh.readouts().iter().all(|r| r.volume > 0.0));
}

/// Images of at most a million pixels are drafted whole; larger ones are divided by the smallest
/// factor that brings them there.
#[test]
fn the_draft_factor_brings_an_image_to_a_million_pixels() {
    use myomorph_core::draft_factor;
    assert_eq!(draft_factor(1, 1), 1);
    assert_eq!(draft_factor(1024, 1024), 1);
    assert_eq!(draft_factor(1280, 800), 1);
    assert_eq!(draft_factor(1025, 1024), 2);
    assert_eq!(draft_factor(1920, 1080), 2);
    assert_eq!(draft_factor(4096, 4096), 4);
    assert_eq!(draft_factor(4097, 4096), 5);
    assert_eq!(draft_factor(4096, 1), 1);
}

/// The faces of a cube whose corner `i` has x, y and z from bits 0, 1 and 2 of `i`, wound outwards.
const CUBE_QUADS: [[u32; 4]; 6] = [
    [0, 4, 6, 2],
    [1, 3, 7, 5],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 2, 3, 1],
    [4, 5, 7, 6],
];

/// A cube `side` file units on a side about the origin, as OBJ.
fn cube_obj(side: f64) -> String {
    let h = side / 2.0;
    let mut obj = String::new();
    for i in 0..8 {
        let c = |bit: u32| if i & bit == 0 { -h } else { h };
        obj += &format!("v {} {} {}\n", c(1), c(2), c(4));
    }
    for [a, b, c, d] in CUBE_QUADS.map(|q| q.map(|i| i + 1)) {
        obj += &format!("f {a} {b} {c} {d}\n");
    }
    obj
}

#[test]
fn a_model_too_large_to_frame_is_refused_and_the_shown_one_kept() {
    let huge = cube_obj(1e6);
    for mut viewer in [viewer(), Session::new(64, 48)] {
        let before = viewer.summary();
        let error = viewer
            .load_file("survey.obj", huge.as_bytes(), MeshUnits::Metres)
            .unwrap_err()
            .to_string();
        assert!(
            error
                .starts_with("survey.obj: the model is about 1.7e6 m across, more than the 6618 m")
                && error.contains("read in metres")
                && error.contains("millimetres, choose that unit"),
            "{error}"
        );
        assert_eq!(
            viewer.summary(),
            before,
            "the refused model replaced the shown one"
        );
        // Its coordinates in millimetres: a kilometre on a side, which the camera frames.
        let summary = viewer
            .load_file("survey.obj", huge.as_bytes(), MeshUnits::Millimetres)
            .unwrap();
        assert_eq!(summary.name, "survey");
    }
    let mut viewer = viewer();
    let error = viewer
        .load_file("survey.obj", cube_obj(1e8).as_bytes(), MeshUnits::Auto)
        .unwrap_err()
        .to_string();
    assert!(
        error.ends_with("can frame even read in millimetres"),
        "{error}"
    );
    assert!(
        drawn_pixels(&mut viewer) > 0,
        "the fusiform is no longer drawn"
    );
}

#[test]
fn a_myomorph_model_without_a_name_is_named_after_its_file() {
    let model = |name: &str| {
        format!(
            r#"{{"format": "myomorph", "version": 1, {name}"muscles": [{{"name": "a", "kind": "ellipsoid",
                "origin": [0, 0, 0], "insertion": [0.1, 0, 0], "belly": {{"width": 0.02, "thickness": 0.01}}}}]}}"#
        )
    };
    let mut viewer = viewer();
    let summary = viewer
        .load_file(
            "lessons/forearm.json",
            model("").as_bytes(),
            MeshUnits::Auto,
        )
        .unwrap();
    assert_eq!(summary.name, "forearm");
    let summary = viewer
        .load_file(
            "forearm.json",
            model(r#""name": "Flexor", "#).as_bytes(),
            MeshUnits::Auto,
        )
        .unwrap();
    assert_eq!(summary.name, "Flexor");
}

/// A session lets go of what its renderer kept of a model's parts (their vertex normals) when
/// it opens another, and draws the new one as a session that never opened the old one does.
#[test]
fn opening_another_model_lets_go_of_the_old_ones_normals() {
    let params = ViewParams {
        detail: myomorph_core::Detail::Fixed,
        ..view_params(10, 5)
    };
    let mut travelled = Session::new(128, 96);
    travelled.set_params(params.clone()).unwrap();
    travelled.use_preset("arm").unwrap();
    travelled.render();
    let with_arm = travelled.renderer().allocated_bytes();
    travelled.use_preset("fusiform").unwrap();
    travelled.render();
    let after = travelled.renderer().allocated_bytes();
    let mut fresh = Session::new(128, 96);
    fresh.set_params(params).unwrap();
    fresh.use_preset("fusiform").unwrap();
    fresh.render();
    // Buffers sized by the largest part drawn may stay; the normals of all the arm's may not.
    let own = fresh.renderer().allocated_bytes();
    assert!(
        after <= own + own / 4,
        "after the arm the fusiform's renderer holds {after} bytes (with the arm {with_arm}), \
         against {own} for a session that opened only the fusiform"
    );
    assert_same_frame(&fresh, &travelled);
}

#[test]
fn a_model_too_small_to_frame_opens_and_says_how_small_it_is() {
    let mut viewer = viewer();
    // Drawn from the view its summary gives, as the page draws a model it opens.
    let drawn_framed = |viewer: &mut Session, summary: &myomorph_core::ModelSummary| {
        let mut framed = params();
        framed.cam = summary.view;
        viewer.set_params(framed).unwrap();
        drawn_pixels(viewer)
    };
    // A tenth of a millimetre on a side, read in metres: its bounding sphere is 0.17 mm across.
    let grain = viewer
        .load_file("grain.obj", cube_obj(1e-4).as_bytes(), MeshUnits::Metres)
        .unwrap();
    let small = grain
        .small
        .expect("a model under 2 mm across is reported small");
    assert!(
        (small - 1e-4 * 3f64.sqrt()).abs() < 1e-9,
        "reported {small} m across"
    );
    let speck = drawn_framed(&mut viewer, &grain);
    // Framed from no nearer than a model 2 mm across is: a model of 1.9 mm is framed from as far,
    // and fills the view.
    let across = |mm: f64| cube_obj(mm * 1e-3 / 3f64.sqrt());
    let nearly = viewer
        .load_file("grain.obj", across(1.9).as_bytes(), MeshUnits::Metres)
        .unwrap();
    assert_eq!(nearly.view[2], grain.view[2]);
    assert!(nearly.small.is_some());
    let filled = drawn_framed(&mut viewer, &nearly);
    assert!(
        speck > 0 && speck * 50 < filled,
        "the small model covers {speck} pixels, the framed one {filled}"
    );
    let framed = viewer
        .load_file("grain.obj", across(2.5).as_bytes(), MeshUnits::Metres)
        .unwrap();
    assert_eq!(framed.small, None, "a model 2.5 mm across is framed whole");
    // The same file read in millimetres (a tenth of a metre) fills the view: nothing to say.
    let read_in_mm = viewer
        .load_file(
            "grain.obj",
            cube_obj(100.0).as_bytes(),
            MeshUnits::Millimetres,
        )
        .unwrap();
    assert_eq!(read_in_mm.small, None);
    assert_eq!(
        viewer.use_preset("arm").unwrap().small,
        None,
        "a preset is not small"
    );
}

/// The arm, as the page's render worker holds it (`later`: volumes measured after the frame) or
/// a band worker's (`volumes` off), and the camera that frames it.
fn arm_session((volumes, later): (bool, bool)) -> (Session, [f32; 6]) {
    let (mut viewer, cam) = arm_measuring(volumes);
    viewer.set_volumes_later(later);
    (viewer, cam)
}

/// Frame `frame` of twelve of the arm contracted to `degree`, at depth 3, seen from `cam`.
fn arm_frame(cam: [f32; 6], frame: u32, degree: f64) -> ViewParams {
    ViewParams {
        cam,
        frame,
        degree,
        frames: 12,
        depth: 3,
        ..params()
    }
}

/// The frame, parts, readouts, joints and moment of `travelled`, at `params`, are those of a
/// session asked for them straight away; after the volumes were measured where they were due.
fn assert_same_as_fresh(travelled: &mut Session, flags: (bool, bool), params: &ViewParams) {
    let what = format!("frame {} at degree {}", params.frame, params.degree);
    let (mut fresh, _) = arm_session(flags);
    fresh.set_params(params.clone()).unwrap();
    for v in [&mut fresh, &mut *travelled] {
        v.render();
        if v.volumes_due() {
            v.measure_volumes().unwrap();
        }
    }
    assert_same_frame_and_parts(&fresh, travelled, &what);
    // As printed: without volumes, both read NaN.
    let readouts = |v: &Session| format!("{:?}", v.readouts());
    assert_eq!(readouts(&fresh), readouts(travelled), "{what}: readouts");
    assert_eq!(fresh.joints(), travelled.joints(), "{what}: joints");
    assert_eq!(fresh.net_moment(), travelled.net_moment(), "{what}: moment");
}

#[test]
fn a_frame_posed_ahead_is_the_frame_posed_when_asked_for() {
    // The render worker's session, whose volumes wait for the frame, and a band worker's.
    for flags in [(true, true), (false, false), (true, false)] {
        let (mut viewer, cam) = arm_session(flags);
        assert!(
            !viewer.pose_ahead(3),
            "{flags:?}: no parameters yet, nothing to pose"
        );
        viewer.set_params(arm_frame(cam, 3, 1.0)).unwrap();
        assert!(!viewer.pose_ahead(3), "{flags:?}: the frame shown");
        assert!(!viewer.pose_ahead(12), "{flags:?}: one past the last of 12");
        viewer.set_params(arm_frame(cam, 5, 1.0)).unwrap();
        // Two frames on: frame 7 posed, once, then its volumes measured where they wait for
        // the frame, once.
        assert!(viewer.pose_ahead(7), "{flags:?}: posed");
        assert!(!viewer.pose_ahead(7), "{flags:?}: posed again");
        assert_eq!(
            viewer.measure_ahead(),
            flags == (true, true),
            "{flags:?}: measured"
        );
        assert!(!viewer.measure_ahead(), "{flags:?}: measured again");
        viewer.set_params(arm_frame(cam, 7, 1.0)).unwrap();
        assert!(viewer.took_pose_ahead(), "{flags:?}: frame 7 taken");
        // Taken, not posed again: posed now, its volumes would be due.
        assert!(!viewer.volumes_due(), "{flags:?}: volumes measured ahead");
        assert_same_as_fresh(&mut viewer, flags, &arm_frame(cam, 7, 1.0));
        // Past the last frame, the step goes on from the first where playback loops: 7 + 2 + 2 + 2
        // is 13, frame 1 of 12.
        for frame in [9, 11] {
            viewer.set_params(arm_frame(cam, frame, 1.0)).unwrap();
        }
        assert!(
            viewer.pose_ahead(1),
            "{flags:?}: the first frame after the last"
        );
        viewer.measure_ahead();
        viewer.set_params(arm_frame(cam, 1, 1.0)).unwrap();
        assert!(
            viewer.took_pose_ahead(),
            "{flags:?}: the frame after the last taken"
        );
        assert!(
            !viewer.volumes_due(),
            "{flags:?}: its volumes measured ahead"
        );
        assert_same_as_fresh(&mut viewer, flags, &arm_frame(cam, 1, 1.0));
    }
}

#[test]
fn any_frame_named_is_posed_ahead_before_or_after_the_one_shown() {
    let flags = (true, true);
    // At frame 11, the last of 12: back to 9 (playback turning in ping-pong), round to 1 (in a
    // loop), or a scrub's jump back to 4.
    for next in [9, 1, 4] {
        let (mut viewer, cam) = arm_session(flags);
        for frame in [9, 11] {
            viewer.set_params(arm_frame(cam, frame, 1.0)).unwrap();
        }
        assert!(viewer.pose_ahead(next), "frame {next}: posed");
        viewer.measure_ahead();
        viewer.set_params(arm_frame(cam, next, 1.0)).unwrap();
        assert!(viewer.took_pose_ahead(), "frame {next} taken");
        assert_same_as_fresh(&mut viewer, flags, &arm_frame(cam, next, 1.0));
    }
}

#[test]
fn a_step_other_than_the_one_guessed_poses_its_own_frame() {
    let flags = (true, true);
    let (mut viewer, cam) = arm_session(flags);
    for frame in [2, 3] {
        viewer.set_params(arm_frame(cam, frame, 1.0)).unwrap();
    }
    // Frame 4 posed ahead, and another frame asked for; then frame 9 posed ahead (the step was
    // 3) and asked for with another degree; then frame 0 (9 + 3 is 12, frame 0 of 12) asked for
    // from elsewhere, which takes the frame posed ahead.
    let mut orbited = cam;
    orbited[0] += 30.0;
    for (ahead, params, taken) in [
        (4, arm_frame(cam, 6, 1.0), false),
        (9, arm_frame(cam, 9, 0.4), false),
        (0, arm_frame(orbited, 0, 0.4), true),
    ] {
        assert!(viewer.pose_ahead(ahead), "frame {ahead}: posed");
        viewer.measure_ahead();
        viewer.set_params(params.clone()).unwrap();
        assert_eq!(
            viewer.took_pose_ahead(),
            taken,
            "frame {}: taken",
            params.frame
        );
        assert_eq!(
            !viewer.volumes_due(),
            taken,
            "frame {}: measured",
            params.frame
        );
        assert_same_as_fresh(&mut viewer, flags, &params);
    }
    // A model opened meanwhile poses its own frames: nothing of the arm's is taken.
    assert!(viewer.pose_ahead(1), "the arm's frame 1: posed");
    viewer.use_preset("fusiform").unwrap();
    viewer.set_params(arm_frame(cam, 1, 0.4)).unwrap();
    assert!(
        !viewer.took_pose_ahead(),
        "the fusiform's frame 1 is its own"
    );
    viewer.render();
    let mut fusiform = Session::new(160, 120);
    fusiform.set_volumes_later(true);
    fusiform.set_params(arm_frame(cam, 1, 0.4)).unwrap();
    fusiform.use_preset("fusiform").unwrap();
    fusiform.render();
    assert_same_frame(&fusiform, &viewer);
}

#[test]
fn a_scene_too_large_to_hold_twice_is_posed_only_when_asked_for() {
    // The arm at depth 6 is over the bound, at depth 5 under it.
    for (depth, ahead) in [(6, false), (5, true)] {
        let (mut viewer, cam) = arm_session((false, false));
        let at = |frame| ViewParams {
            depth,
            ..arm_frame(cam, frame, 1.0)
        };
        for frame in [3, 5] {
            viewer.set_params(at(frame)).unwrap();
        }
        let triangles = viewer.triangle_count();
        assert_eq!(
            triangles <= myomorph_core::POSE_AHEAD_MAX_TRIANGLES,
            ahead,
            "depth {depth}: {triangles} triangles"
        );
        assert_eq!(viewer.pose_ahead(7), ahead, "depth {depth}: posed ahead");
        viewer.set_params(at(7)).unwrap();
        assert_eq!(viewer.took_pose_ahead(), ahead, "depth {depth}: taken");
    }
}
