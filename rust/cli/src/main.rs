//! `myomorph`: renders contraction frames to PNG and times the benchmark scenarios, with the
//! same core the browser runs.

mod args;

use std::fmt;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use args::{usage, ArgError, BenchArgs, Command, RenderArgs};
use myomorph_core::{
    bench_scenario, bench_scenarios, LightParam, ModelSummary, Renderer, Session, ViewParams,
    DEFAULT_AMBIENT, DEFAULT_LIGHT, SMALLEST_FRAMED,
};
use serde::Serialize;

#[derive(Debug)]
enum CliError {
    Args(ArgError),
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
    Png {
        path: PathBuf,
        error: png::EncodingError,
    },
    UnknownScenario(String),
    /// The model or its parameters were refused; the message says what and where.
    Model(String),
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Args(e) => write!(f, "{e}\n\n{}", usage()),
            CliError::Io { path, error } => write!(f, "{}: {error}", path.display()),
            CliError::Png { path, error } => write!(f, "{}: {error}", path.display()),
            CliError::Model(message) => f.write_str(message),
            CliError::UnknownScenario(name) => {
                write!(
                    f,
                    "unknown scenario `{name}`; known: {}",
                    bench_scenarios().join(", ")
                )
            }
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = args::parse(&args)
        .map_err(CliError::Args)
        .and_then(|command| match command {
            Command::Render(r) => render(&r),
            Command::Bench(b) => bench(&b),
            Command::Help => {
                println!("{}", usage());
                Ok(())
            }
        });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("myomorph: {e}");
            ExitCode::from(if matches!(e, CliError::Args(_)) { 2 } else { 1 })
        }
    }
}

fn write_png(path: &Path, width: u32, height: u32, rgba: &[u8]) -> Result<(), CliError> {
    let file = std::fs::File::create(path).map_err(|error| CliError::Io {
        path: path.into(),
        error,
    })?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let png = |error| CliError::Png {
        path: path.into(),
        error,
    };
    encoder
        .write_header()
        .map_err(png)?
        .write_image_data(rgba)
        .map_err(png)
}

/// The page's parameters for frame `frame` of the contraction `r` describes, with the camera
/// `view` when no distance was given.
fn params(r: &RenderArgs, frame: u32, view: [f32; 6]) -> ViewParams {
    let [_, _, fit_distance, x, y, z] = view;
    ViewParams {
        kind: r.kind,
        degree: r.degree,
        k: r.k,
        frames: r.frames,
        frame,
        mode: r.mode,
        shading: r.shading,
        depth: r.depth,
        detail: r.detail,
        aa: r.aa,
        striation: r.striation,
        wire: r.wire,
        cam: [
            r.yaw_deg,
            r.pitch_deg,
            r.distance.unwrap_or(fit_distance),
            x,
            y,
            z,
        ],
        pos: [0.0; 3],
        rot: [0.0; 3],
        ambient: DEFAULT_AMBIENT as f32,
        lights: if r.lights.is_empty() {
            let l = DEFAULT_LIGHT;
            vec![LightParam {
                position: [l.x as f32, l.y as f32, l.z as f32],
                intensity: l.intensity as f32,
                colour: l.rgb(),
            }]
        } else {
            r.lights.clone()
        },
        selection: None,
        hidden: Vec::new(),
        duration: r.duration,
    }
}

/// Renders through the same viewer session the browser uses, so a frame written here is the
/// frame the page shows for the same parameters.
fn render(r: &RenderArgs) -> Result<(), CliError> {
    std::fs::create_dir_all(&r.out).map_err(|error| CliError::Io {
        path: r.out.clone(),
        error,
    })?;
    let mut session = Session::new(r.width, r.height);
    session.set_light_markers(r.show_lights);
    let first = params(r, 0, [0.0, 0.0, 0.3, 0.0, 0.0, 0.0]);
    session
        .set_params(first.clone())
        .map_err(|e| CliError::Model(e.to_string()))?;
    // What the messages name: the file, as the load errors do, or the preset.
    let (summary, source) = match &r.model {
        Some(path) => {
            let bytes = std::fs::read(path).map_err(|error| CliError::Io {
                path: path.clone(),
                error,
            })?;
            let name = path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            (session.load_file(&name, &bytes, r.units), name)
        }
        None => (session.use_preset(&r.preset), r.preset.clone()),
    };
    let summary = summary.map_err(|e| CliError::Model(e.to_string()))?;
    if let Some(note) = small_note(&source, &summary) {
        eprintln!("{note}");
    }
    let frames = r.range.0..r.range.1.min(r.frames);
    let count = frames.len();
    for i in frames {
        session
            .set_params(params(r, i, summary.view))
            .map_err(|e| CliError::Model(e.to_string()))?;
        session.render();
        let fb = session.renderer().framebuffer();
        write_png(
            &r.out.join(format!("frame_{i:04}.png")),
            fb.width(),
            fb.height(),
            fb.color(),
        )?;
    }
    eprintln!(
        "wrote {count} frame(s) of {} to {}",
        summary.name,
        r.out.display()
    );
    Ok(())
}

/// What to tell the user of a model smaller than the view frames whole, which its frames show
/// small (often a mesh read in the wrong unit), naming it by `source`, its file or preset;
/// `None` for any other.
fn small_note(source: &str, summary: &ModelSummary) -> Option<String> {
    let across = summary.small?;
    let size = match across >= 1e-4 {
        true => format!("{:.2} mm", across * 1e3),
        false => format!("{:.1} µm", across * 1e6),
    };
    let unit = match summary.units {
        Some(unit) => {
            format!("; its coordinates were read in {unit} (--units says how to read them)")
        }
        None => String::new(),
    };
    let most = SMALLEST_FRAMED * 1e3;
    Some(format!(
        "{source}: the model is only {size} across, less than the {most} mm a view frames whole, so its frames show it small{unit}"
    ))
}

/// One line of `myomorph bench` output; the browser's benchmark page writes the same fields.
#[derive(Serialize)]
struct BenchResult {
    scenario: String,
    engine: &'static str,
    triangles: usize,
    width: u32,
    height: u32,
    shading: &'static str,
    /// Median over the timed frames.
    ms_per_frame: f64,
    /// The fastest timed frame: on a busy or shared machine it moves less from run to run than
    /// the median, so it tells two builds apart sooner.
    best_ms_per_frame: f64,
    frames_timed: u32,
}

/// The median (the upper middle of an even count) and the least of frame times `times`, in
/// milliseconds rounded to microseconds; `None` for no times.
fn median_and_best(times: &mut [f64]) -> Option<(f64, f64)> {
    times.sort_by(f64::total_cmp);
    let round = |ms: f64| (ms * 1000.0).round() / 1000.0;
    Some((round(*times.get(times.len() / 2)?), round(times[0])))
}

fn bench(b: &BenchArgs) -> Result<(), CliError> {
    let names = if b.scenarios.is_empty() {
        bench_scenarios()
    } else {
        b.scenarios.clone()
    };
    let mut results = Vec::new();
    for name in names {
        let scene = bench_scenario(&name).ok_or_else(|| CliError::UnknownScenario(name.clone()))?;
        let mut renderer = Renderer::new(scene.width, scene.height);
        // Warm-up frames grow the scratch buffers and the caches; they are not timed.
        for _ in 0..3 {
            renderer.render(scene.drawables(), &scene.camera, &scene.settings);
        }
        let mut times: Vec<f64> = (0..b.frames)
            .map(|_| {
                let start = Instant::now();
                renderer.render(scene.drawables(), &scene.camera, &scene.settings);
                std::hint::black_box(renderer.framebuffer().color());
                start.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        let (median, best) =
            median_and_best(&mut times).expect("the parser takes --frames of 1 or more");
        results.push(BenchResult {
            scenario: scene.name.clone(),
            engine: "native",
            triangles: scene.triangles(),
            width: scene.width,
            height: scene.height,
            shading: scene.shading_name(),
            ms_per_frame: median,
            best_ms_per_frame: best,
            frames_timed: b.frames,
        });
    }
    println!(
        "{}",
        serde_json::to_string_pretty(&results).expect("JSON values always serialise")
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use myomorph_core::MeshUnits;

    /// A cube `side` file units on a side, as OBJ.
    fn cube(side: f64) -> String {
        let h = side / 2.0;
        let corners = (0..8).map(|i| {
            let c = |bit: u32| if i & bit == 0 { -h } else { h };
            format!("v {} {} {}\n", c(1), c(2), c(4))
        });
        let faces = [
            "1 3 4 2", "5 6 8 7", "1 2 6 5", "3 7 8 4", "1 5 7 3", "2 4 8 6",
        ];
        corners.chain(faces.map(|f| format!("f {f}\n"))).collect()
    }

    #[test]
    fn a_benchmark_reports_its_median_and_its_fastest_frame() {
        let mut times = [3.0004, 1.25, 9.0, 2.0];
        assert_eq!(median_and_best(&mut times), Some((3.0, 1.25)));
        assert_eq!(median_and_best(&mut [4.5]), Some((4.5, 4.5)));
        assert_eq!(median_and_best(&mut []), None);
    }

    #[test]
    fn a_model_too_small_to_frame_gets_a_note_with_its_size_and_unit() {
        let mut session = Session::new(64, 48);
        let mut open = |side: f64, units| {
            let summary = session.load_file("grain.obj", cube(side).as_bytes(), units);
            small_note("grain.obj", &summary.unwrap())
        };
        assert_eq!(
            open(0.5, MeshUnits::Millimetres).as_deref(),
            Some(
                "grain.obj: the model is only 0.87 mm across, less than the 2 mm a view frames whole, \
                 so its frames show it small; its coordinates were read in mm (--units says how \
                 to read them)"
            )
        );
        assert_eq!(
            open(2e-5, MeshUnits::Metres).as_deref(),
            Some(
                "grain.obj: the model is only 34.6 µm across, less than the 2 mm a view frames whole, \
                 so its frames show it small; its coordinates were read in m (--units says how to \
                 read them)"
            )
        );
        assert_eq!(open(0.5, MeshUnits::Metres), None);
    }
}
