//! `myomorph`: renders contraction frames to PNG and times the benchmark scenarios, with the
//! same core the browser runs.

mod args;
mod scene_source;

use std::fmt;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use args::{ArgError, BenchArgs, Command, RenderArgs, USAGE};
use glam::Vec3;
use myomorph_core::bench_scenes::{scenario, scenario_names};
use myomorph_core::camera::Camera;
use myomorph_core::render::{Drawable, RenderSettings, Renderer};
use myomorph_core::scene::{ContractionState, Fusiform};
use myomorph_core::shade::Light;
use scene_source::{DefaultFusiform, SceneSource};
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
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Args(e) => write!(f, "{e}\n\n{USAGE}"),
            CliError::Io { path, error } => write!(f, "{}: {error}", path.display()),
            CliError::Png { path, error } => write!(f, "{}: {error}", path.display()),
            CliError::UnknownScenario(name) => {
                write!(
                    f,
                    "unknown scenario `{name}`; known: {}",
                    scenario_names().join(", ")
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
            Command::Render(r) => render(&r, &DefaultFusiform(Fusiform::default())),
            Command::Bench(b) => bench(&b),
            Command::Help => {
                println!("{USAGE}");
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

/// The contraction state of frame `i` of `frames`: frame 0 is relaxed and the last reaches the
/// chosen degree; a single frame shows the chosen degree.
fn state_at(r: &RenderArgs, i: u32) -> ContractionState {
    let t = if r.frames == 1 {
        1.0
    } else {
        i as f64 / (r.frames - 1) as f64
    };
    ContractionState {
        kind: r.kind,
        degree: r.degree * t,
        bulge: r.k,
    }
}

fn render(r: &RenderArgs, source: &dyn SceneSource) -> Result<(), CliError> {
    std::fs::create_dir_all(&r.out).map_err(|error| CliError::Io {
        path: r.out.clone(),
        error,
    })?;
    // The camera aims at the relaxed scene's centre and stays there for every frame.
    let (lo, hi) = source
        .parts(
            r.depth,
            &ContractionState {
                degree: 0.0,
                ..state_at(r, 0)
            },
        )
        .iter()
        .map(|p| p.mesh.bounds())
        .fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), (a, b)| (lo.min(a), hi.max(b)),
        );
    let camera = Camera {
        yaw: r.yaw_deg.to_radians(),
        pitch: r.pitch_deg.to_radians(),
        distance: r.distance,
        target: (lo + hi) * 0.5,
        ..Camera::default()
    };
    let settings = RenderSettings {
        shading: r.shading,
        lights: if r.lights.is_empty() {
            vec![Light::white(Vec3::new(-0.1, 0.25, 0.3), 1.0)]
        } else {
            r.lights.clone()
        },
        antialias: r.aa,
        wireframe: r.wire,
        striation: r.striation,
        show_lights: r.show_lights,
        ..RenderSettings::default()
    };
    let mut renderer = Renderer::new(r.width, r.height);
    let frames = r.range.0..r.range.1.min(r.frames);
    let count = frames.len();
    for i in frames {
        let parts = source.parts(r.depth, &state_at(r, i));
        let drawables: Vec<Drawable> = parts.iter().map(Drawable::from_part).collect();
        renderer.render(&drawables, &camera, &settings);
        let fb = renderer.framebuffer();
        write_png(
            &r.out.join(format!("frame_{i:04}.png")),
            fb.width(),
            fb.height(),
            fb.color(),
        )?;
    }
    eprintln!(
        "wrote {count} frame(s) of the {} to {}",
        source.name(),
        r.out.display()
    );
    Ok(())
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
    frames_timed: u32,
}

fn bench(b: &BenchArgs) -> Result<(), CliError> {
    let names = if b.scenarios.is_empty() {
        scenario_names()
    } else {
        b.scenarios.clone()
    };
    let mut results = Vec::new();
    for name in names {
        let scene = scenario(&name).ok_or_else(|| CliError::UnknownScenario(name.clone()))?;
        let drawables = scene.drawables();
        let mut renderer = Renderer::new(scene.width, scene.height);
        // Warm-up frames grow the scratch buffers and the caches; they are not timed.
        for _ in 0..3 {
            renderer.render(&drawables, &scene.camera, &scene.settings);
        }
        let mut times: Vec<f64> = (0..b.frames)
            .map(|_| {
                let start = Instant::now();
                renderer.render(&drawables, &scene.camera, &scene.settings);
                std::hint::black_box(renderer.framebuffer().color());
                start.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        results.push(BenchResult {
            scenario: scene.name.clone(),
            engine: "native",
            triangles: scene.triangles(),
            width: scene.width,
            height: scene.height,
            shading: scene.shading_name(),
            ms_per_frame: (median * 1000.0).round() / 1000.0,
            frames_timed: b.frames,
        });
    }
    println!(
        "{}",
        serde_json::to_string_pretty(&results).expect("JSON values always serialise")
    );
    Ok(())
}
