//! Shared helpers of the integration tests: fixtures and their import, and the reference-image
//! comparison. Each test crate uses only some of them.
#![allow(dead_code)]

use std::path::PathBuf;

use myomorph_core::{
    preset_json, Animation, ContractionKind, ContractionKindParam, Detail, FrameMode, Framebuffer,
    LightParam, ModeParam, Model, Renderer, Settings, ShadingParam, ViewParams,
};

fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A file under `tests/fixtures/`, e.g. `obj/cube.obj`.
pub fn fixture(path: &str) -> Vec<u8> {
    let full = repo_root().join("tests/fixtures").join(path);
    std::fs::read(&full).unwrap_or_else(|e| panic!("{}: {e}", full.display()))
}

/// The objects of a fixture that must import.
pub fn import_fixture(path: &str) -> Vec<myomorph_core::ImportedObject> {
    let name = path.rsplit('/').next().unwrap_or(path);
    myomorph_core::import_meshes(name, &fixture(path))
        .unwrap_or_else(|e| panic!("{e}"))
        .objects
}

/// The message and kind of an import that must fail.
pub fn import_error(name: &str, bytes: &[u8]) -> (String, myomorph_core::ImportErrorKind) {
    match myomorph_core::import_meshes(name, bytes) {
        Ok(imported) => panic!(
            "{name} loaded {} objects but should fail",
            imported.objects.len()
        ),
        Err(e) => (e.to_string(), e.kind),
    }
}

pub fn write_png(path: &std::path::Path, width: u32, height: u32, rgba: &[u8]) {
    let file = std::fs::File::create(path)
        .unwrap_or_else(|e| panic!("cannot create {}: {e}", path.display()));
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(rgba).unwrap();
}

fn read_png(path: &std::path::Path) -> Option<(u32, u32, Vec<u8>)> {
    let decoder = png::Decoder::new(std::fs::File::open(path).ok()?);
    let mut reader = decoder.read_info().ok()?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).ok()?;
    assert_eq!(
        info.color_type,
        png::ColorType::Rgba,
        "{} is not RGBA",
        path.display()
    );
    buf.truncate(info.buffer_size());
    Some((info.width, info.height, buf))
}

/// File stems of every PNG in `tests/reference/`, sorted.
pub fn reference_pngs() -> Vec<String> {
    let folder = repo_root().join("tests/reference");
    let entries = std::fs::read_dir(&folder)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", folder.display()));
    let mut stems: Vec<String> = entries
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "png"))
        .map(|path| path.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    stems.sort();
    stems
}

/// Compares a frame with `tests/reference/<name>.png` exactly. With
/// `MYOMORPH_UPDATE_REFERENCES=1` it rewrites the reference instead. On a mismatch it writes the
/// frame and a diff image (differing pixels red, others a faint grey copy) to `tests/output/`
/// and returns the count, bounding box and first differing pixels.
pub fn compare_with_reference(name: &str, fb: &Framebuffer) -> Result<(), String> {
    let reference = repo_root()
        .join("tests/reference")
        .join(format!("{name}.png"));
    let (w, h, actual) = (fb.width(), fb.height(), fb.color());
    if std::env::var("MYOMORPH_UPDATE_REFERENCES").is_ok_and(|v| v == "1") {
        write_png(&reference, w, h, actual);
        return Ok(());
    }
    let Some((rw, rh, expected)) = read_png(&reference) else {
        return Err(format!(
            "{} is missing; run with MYOMORPH_UPDATE_REFERENCES=1, then review it",
            reference.display()
        ));
    };
    if (rw, rh) != (w, h) {
        return Err(format!("{name}: reference is {rw}×{rh}, frame is {w}×{h}"));
    }
    let mut differing = Vec::new();
    let mut diff = vec![0u8; actual.len()];
    for (i, (a, e)) in actual.chunks(4).zip(expected.chunks(4)).enumerate() {
        let d = &mut diff[i * 4..i * 4 + 4];
        if a == e {
            let g = (a[0] as u32 + a[1] as u32 + a[2] as u32) / 12;
            d.copy_from_slice(&[g as u8, g as u8, g as u8, 255]);
        } else {
            d.copy_from_slice(&[255, 0, 0, 255]);
            differing.push(((i as u32 % w, i as u32 / w), a.to_vec(), e.to_vec()));
        }
    }
    if differing.is_empty() {
        return Ok(());
    }
    let out = repo_root().join("tests/output");
    std::fs::create_dir_all(&out).unwrap();
    write_png(&out.join(format!("{name}.png")), w, h, actual);
    write_png(&out.join(format!("{name}.diff.png")), w, h, &diff);
    let (min, max) = differing.iter().fold(
        ((u32::MAX, u32::MAX), (0, 0)),
        |(lo, hi), ((x, y), _, _)| ((lo.0.min(*x), lo.1.min(*y)), (hi.0.max(*x), hi.1.max(*y))),
    );
    let first: Vec<String> = differing
        .iter()
        .take(5)
        .map(|((x, y), a, e)| format!("({x},{y}) got {a:?} expected {e:?}"))
        .collect();
    Err(format!(
        "{name}: {} of {} pixels differ, within x {}..={} y {}..={}; first: {}; see tests/output/{name}.diff.png",
        differing.len(),
        w * h,
        min.0,
        max.0,
        min.1,
        max.1,
        first.join(", ")
    ))
}

/// View parameters as the page sends them: an isotonic contraction to degree 1 over `frames`
/// frames at `depth`, Phong-shaded and seen from 0.3 m, one white light; tests change what they
/// are about.
pub fn view_params(frames: u32, depth: u32) -> ViewParams {
    ViewParams {
        kind: ContractionKindParam::Isotonic,
        degree: 1.0,
        k: 1.5,
        frames,
        frame: frames - 1,
        mode: ModeParam::Exact,
        shading: ShadingParam::Phong,
        depth,
        detail: Detail::Auto,
        aa: false,
        striation: false,
        wire: false,
        cam: [0.0, 0.0, 0.3, 0.0, 0.0, 0.0],
        pos: [0.0; 3],
        rot: [0.0; 3],
        ambient: 0.15,
        lights: vec![LightParam {
            position: [0.1, 0.2, 0.3],
            intensity: 1.0,
            colour: 0xffffff,
        }],
        selection: None,
        hidden: Vec::new(),
        duration: 1.0,
    }
}

/// The `arm` preset's animation: a contraction of kind `kind` to full degree or tension over
/// `frames` frames of a contraction lasting `duration` seconds, at `depth`.
pub fn arm_animation(kind: ContractionKind, frames: usize, depth: u32, duration: f64) -> Animation {
    let model = Model::from_json(preset_json("arm").unwrap()).unwrap();
    let settings = Settings {
        contraction: kind,
        amount: 1.0,
        bulge: None,
        frames,
        mode: FrameMode::Exact,
        depth,
        duration,
    };
    Animation::new(&model, settings).unwrap()
}

/// The rows of `plane` (one of `fb`'s, a value a sample) as the frame has them: where no frame
/// has reached since `fb` was made or resized, `unreached` (what such rows stand for).
fn reached_rows<T: Copy>(fb: &Framebuffer, plane: &[T], unreached: T) -> Vec<T> {
    let rows = plane.chunks(fb.width() as usize).enumerate();
    rows.flat_map(|(y, row)| match fb.reached(y as u32) {
        true => row.to_vec(),
        false => vec![unreached; row.len()],
    })
    .collect()
}

/// The part `renderer`'s last frame shows at each pixel ([`Renderer::part_at`]),
/// [`myomorph_core::NO_PART`] where none does and in the rows no frame reached.
pub fn reached_parts(renderer: &Renderer) -> Vec<u16> {
    let fb = renderer.framebuffer();
    let (w, h) = (fb.width(), fb.height());
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| renderer.part_at(x, y).unwrap_or(myomorph_core::NO_PART))
        .collect()
}

/// `fb`'s depth plane, the far depth in the rows no frame reached.
pub fn reached_depth(fb: &Framebuffer) -> Vec<f32> {
    reached_rows(fb, fb.depth(), 1.0)
}
