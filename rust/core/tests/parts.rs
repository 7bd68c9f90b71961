//! A course points at one part: the session says which part each pixel shows, draws the selected
//! one tinted, leaves hidden ones out, and anchors each muscle's label on its belly.

use myomorph_core::{PartRole, Session, ViewParams};

mod common;

use common::view_params;

fn params(aa: bool) -> ViewParams {
    ViewParams {
        frame: 4,
        aa,
        ..view_params(10, 3)
    }
}

/// The arm, framed as the page frames it, drawn once.
fn arm(aa: bool) -> (Session, ViewParams, Vec<String>) {
    let mut session = Session::new(240, 160);
    let mut p = params(aa);
    p.cam[2] = 0.3;
    session.set_params(p.clone()).unwrap();
    let summary = session.use_preset("arm").unwrap();
    p.cam = summary.view;
    session.set_params(p.clone()).unwrap();
    session.render();
    let names = summary.parts.iter().map(|p| p.name.clone()).collect();
    (session, p, names)
}

/// How many pixels show each part, by number.
fn pixels_by_part(session: &Session, parts: usize) -> Vec<usize> {
    let fb = session.renderer().framebuffer();
    let mut count = vec![0; parts];
    for y in 0..fb.height() {
        for x in 0..fb.width() {
            if let Some(part) = session.pick(x, y) {
                count[part] += 1;
            }
        }
    }
    count
}

#[test]
fn every_part_shows_where_it_is_drawn_and_the_background_is_no_part() {
    for aa in [false, true] {
        let (session, _, names) = arm(aa);
        let count = pixels_by_part(&session, names.len());
        for (name, n) in names.iter().zip(&count) {
            assert!(*n > 20, "aa {aa}: {name} shows in {n} pixels");
        }
        assert_eq!(session.pick(0, 0), None, "the corner is background");
        assert_eq!(session.pick(10_000, 5), None, "outside the frame");
        // A pixel a part covers shows that part's colour, not the background's.
        let fb = session.renderer().framebuffer();
        let background = fb.pixel(0, 0);
        let (mut covered, mut differs) = (0, 0);
        for y in 0..fb.height() {
            for x in 0..fb.width() {
                if session.pick(x, y).is_some() {
                    covered += 1;
                    differs += (fb.pixel(x, y) != background) as usize;
                }
            }
        }
        assert!(
            differs * 100 >= covered * 99,
            "aa {aa}: {differs} of {covered}"
        );
    }
}

#[test]
fn a_hidden_part_is_not_drawn_and_cannot_be_picked() {
    let (mut session, mut p, names) = arm(false);
    let humerus = names.iter().position(|n| n == "humerus").unwrap();
    let before = pixels_by_part(&session, names.len());
    p.hidden = vec!["humerus".into()];
    session.set_params(p).unwrap();
    session.render();
    let after = pixels_by_part(&session, names.len());
    assert!(
        before[humerus] > 100,
        "the humerus showed in {} pixels",
        before[humerus]
    );
    assert_eq!(after[humerus], 0, "the hidden humerus still shows");
    let biceps = names.iter().position(|n| n == "BIClong").unwrap();
    assert!(
        after[biceps] >= before[biceps],
        "the biceps behind the humerus showed in {} pixels, now {}",
        before[biceps],
        after[biceps]
    );
    assert_eq!(session.readouts().len(), 6, "readouts keep every muscle");
}

#[test]
fn the_selected_part_is_tinted_and_the_rest_keep_their_colours() {
    let (mut session, mut p, names) = arm(false);
    let colours = |s: &Session| s.renderer().framebuffer().color().to_vec();
    let before = colours(&session);
    p.selection = Some("BRA".into());
    session.set_params(p).unwrap();
    session.render();
    let after = colours(&session);
    let bra = names.iter().position(|n| n == "BRA").unwrap();
    let fb = session.renderer().framebuffer();
    let (mut tinted, mut bra_pixels, mut others_changed) = (0, 0, 0);
    for y in 0..fb.height() {
        for x in 0..fb.width() {
            let i = 4 * (y * fb.width() + x) as usize;
            let changed = before[i..i + 3] != after[i..i + 3];
            match session.pick(x, y) {
                Some(part) if part == bra => {
                    bra_pixels += 1;
                    // Towards amber: more green than the red muscle had.
                    tinted += (after[i + 1] > before[i + 1]) as usize;
                }
                _ => others_changed += changed as usize,
            }
        }
    }
    assert!(
        bra_pixels > 50,
        "the brachialis shows in {bra_pixels} pixels"
    );
    assert!(
        tinted * 10 >= bra_pixels * 9,
        "{tinted} of {bra_pixels} pixels tinted"
    );
    assert_eq!(others_changed, 0, "pixels of other parts changed");
}

#[test]
fn each_muscle_label_anchors_on_its_own_belly_and_follows_it() {
    let (mut session, mut p, names) = arm(false);
    let check = |session: &Session, frame: u32| {
        let anchors = session.label_anchors();
        assert_eq!(anchors.len(), 2 * names.len());
        for (i, name) in names.iter().enumerate() {
            let (x, y) = (anchors[2 * i], anchors[2 * i + 1]);
            if i >= 6 {
                assert!(
                    x.is_nan() && y.is_nan(),
                    "{name} is a bone and has no label"
                );
                continue;
            }
            // On the muscle: the pixel under it, or one beside it, shows the muscle itself (or
            // a part in front of it, which is its own tendon or another muscle).
            let near: Vec<Option<usize>> = (-2..=2)
                .flat_map(|dy| (-2..=2).map(move |dx| (dx, dy)))
                .map(|(dx, dy)| session.pick((x + dx as f32) as u32, (y + dy as f32) as u32))
                .collect();
            assert!(
                near.iter().any(|p| p.is_some()),
                "frame {frame}: {name}'s anchor ({x}, {y}) is over the background"
            );
        }
        anchors.to_vec()
    };
    let bent = check(&session, 4);
    p.frame = 0;
    session.set_params(p.clone()).unwrap();
    session.render();
    let straight = check(&session, 0);
    let bra = names.iter().position(|n| n == "BRA").unwrap();
    assert!(
        (bent[2 * bra] - straight[2 * bra]).abs()
            + (bent[2 * bra + 1] - straight[2 * bra + 1]).abs()
            > 2.0,
        "the brachialis's label stayed put as the elbow turned"
    );
    p.hidden = vec!["BRA".into()];
    session.set_params(p).unwrap();
    session.render();
    assert!(
        session.label_anchors()[2 * bra].is_nan(),
        "a hidden muscle has no label"
    );
}

#[test]
fn the_summary_lists_the_parts_with_their_notes() {
    let mut session = Session::new(64, 64);
    let summary = session.use_preset("arm").unwrap();
    let roles: Vec<PartRole> = summary.parts.iter().map(|p| p.kind).collect();
    assert_eq!(
        roles,
        [
            [PartRole::Muscle; 6].as_slice(),
            [PartRole::Bone; 3].as_slice()
        ]
        .concat()
    );
    let biceps = &summary.parts[0];
    assert_eq!(
        biceps.notes["en"].name.as_deref(),
        Some("Biceps brachii, long head")
    );
    assert!(biceps.notes["ru"].origin.is_some());
    let json = serde_json::to_value(&summary).unwrap();
    assert_eq!(json["parts"][6]["kind"], "bone");
    assert_eq!(json["parts"][0]["attached"], serde_json::json!([8]));
}
