//! Command-line parsing, by hand: the options are few and flat, and a parser crate would cost
//! more build time than this file.

use std::fmt;
use std::path::PathBuf;

use myomorph_core::import::MeshUnits;
use myomorph_core::mesh::MAX_SUBDIVISION_DEPTH;
use myomorph_core::presets;
use myomorph_core::viewer::{
    ContractionKindParam as ContractionKind, LightParam as Light, ModeParam,
    ShadingParam as Shading,
};

pub const USAGE: &str = "usage:
  myomorph render [options]   write PNG frames of a contraction
      --preset ID              fusiform, biceps, bipennate or arm (default fusiform)
      --model FILE             a model file (Myomorph JSON, OBJ, glTF, GLB) instead of a preset
      --units auto|m|cm|mm     the unit of a mesh file's coordinates (default auto: glTF in metres, OBJ guessed from its size)
      --width N --height N     frame size in pixels (default 640×480)
      --depth N                belly subdivision depth 0..=7 (default 5)
      --kind isotonic|isometric
      --degree X               isotonic degree or isometric tension, 0..=1 (default 1)
      --k X                    isometric bulge control (default 1.5)
      --frames N               frames in the contraction, 2..=240 (default 2: relaxed and final)
      --mode exact|morph       how in-between frames are made (default exact)
      --frame-range A..B       only frames A to B−1 (A..=B includes B)
      --yaw DEG --pitch DEG    camera orbit (default 0, 0)
      --distance M             camera distance (default: frame the model)
      --light X,Y,Z,INTENSITY,RRGGBB       a point light (repeatable; default one white light)
      --shading flat|gouraud|phong         (default phong)
      --aa --wire --striation --show-lights
      --out DIR                output folder (default frames)
  myomorph bench [--scenario NAME]... [--frames N]
      prints a JSON array of median frame times, one object per scenario";

#[derive(Debug, PartialEq)]
pub enum ArgError {
    NoCommand,
    UnknownCommand(String),
    UnknownOption(String),
    MissingValue(&'static str),
    BadValue {
        option: &'static str,
        value: String,
        expected: &'static str,
    },
}

impl fmt::Display for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArgError::NoCommand => write!(f, "no command given"),
            ArgError::UnknownCommand(c) => write!(f, "unknown command `{c}`"),
            ArgError::UnknownOption(o) => write!(f, "unknown option `{o}`"),
            ArgError::MissingValue(o) => write!(f, "{o} needs a value"),
            ArgError::BadValue {
                option,
                value,
                expected,
            } => write!(f, "{option} `{value}`: expected {expected}"),
        }
    }
}

impl std::error::Error for ArgError {}

#[derive(Debug, PartialEq)]
pub struct RenderArgs {
    pub preset: String,
    pub model: Option<PathBuf>,
    /// The unit of a mesh file's coordinates.
    pub units: MeshUnits,
    pub mode: ModeParam,
    pub width: u32,
    pub height: u32,
    pub depth: u32,
    pub kind: ContractionKind,
    pub degree: f64,
    pub k: f64,
    pub frames: u32,
    /// Half-open range of frame indices to write.
    pub range: (u32, u32),
    pub yaw_deg: f32,
    pub pitch_deg: f32,
    /// None frames the model.
    pub distance: Option<f32>,
    pub lights: Vec<Light>,
    pub shading: Shading,
    pub aa: bool,
    pub wire: bool,
    pub striation: bool,
    pub show_lights: bool,
    pub out: PathBuf,
}

#[derive(Debug, PartialEq)]
pub struct BenchArgs {
    pub scenarios: Vec<String>,
    pub frames: u32,
}

#[derive(Debug, PartialEq)]
pub enum Command {
    Render(RenderArgs),
    Bench(BenchArgs),
    Help,
}

fn number<T: std::str::FromStr>(
    option: &'static str,
    value: &str,
    expected: &'static str,
) -> Result<T, ArgError> {
    value.parse().map_err(|_| ArgError::BadValue {
        option,
        value: value.to_string(),
        expected,
    })
}

fn in_range(
    option: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    expected: &'static str,
) -> Result<f64, ArgError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(ArgError::BadValue {
            option,
            value: value.to_string(),
            expected,
        })
    }
}

/// `X,Y,Z,INTENSITY,RRGGBB`, as in the page's link; the colour is sRGB.
fn light(value: &str) -> Result<Light, ArgError> {
    let bad = || ArgError::BadValue {
        option: "--light",
        value: value.to_string(),
        expected: "X,Y,Z,INTENSITY,RRGGBB",
    };
    let fields: Vec<&str> = value.split(',').collect();
    let [x, y, z, intensity, colour] = fields[..] else {
        return Err(bad());
    };
    let f = |s: &str| {
        s.trim()
            .parse::<f32>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(bad)
    };
    let rgb = u32::from_str_radix(colour.trim().trim_start_matches('#'), 16)
        .ok()
        .filter(|_| colour.trim().trim_start_matches('#').len() == 6)
        .ok_or_else(bad)?;
    Ok(Light {
        position: [f(x)?, f(y)?, f(z)?],
        colour: rgb,
        intensity: f(intensity)?,
    })
}

fn frame_range(value: &str) -> Result<(u32, u32), ArgError> {
    let bad = || ArgError::BadValue {
        option: "--frame-range",
        value: value.to_string(),
        expected: "A..B or A..=B",
    };
    let (a, b, inclusive) = if let Some((a, b)) = value.split_once("..=") {
        (a, b, true)
    } else {
        let (a, b) = value.split_once("..").ok_or_else(bad)?;
        (a, b, false)
    };
    let (a, b): (u32, u32) = (a.parse().map_err(|_| bad())?, b.parse().map_err(|_| bad())?);
    let end = if inclusive { b + 1 } else { b };
    if a >= end {
        return Err(bad());
    }
    Ok((a, end))
}

pub fn parse(args: &[String]) -> Result<Command, ArgError> {
    let (command, rest) = args.split_first().ok_or(ArgError::NoCommand)?;
    match command.as_str() {
        "render" => parse_render(rest).map(Command::Render),
        "bench" => parse_bench(rest).map(Command::Bench),
        "help" | "--help" | "-h" => Ok(Command::Help),
        other => Err(ArgError::UnknownCommand(other.to_string())),
    }
}

fn parse_render(args: &[String]) -> Result<RenderArgs, ArgError> {
    let mut r = RenderArgs {
        preset: "fusiform".into(),
        model: None,
        units: MeshUnits::Auto,
        mode: ModeParam::Exact,
        width: 640,
        height: 480,
        depth: 5,
        kind: ContractionKind::Isotonic,
        degree: 1.0,
        k: 1.5,
        frames: 2,
        range: (0, u32::MAX),
        yaw_deg: 0.0,
        pitch_deg: 0.0,
        distance: None,
        lights: Vec::new(),
        shading: Shading::Phong,
        aa: false,
        wire: false,
        striation: false,
        show_lights: false,
        out: PathBuf::from("frames"),
    };
    let mut it = args.iter();
    while let Some(option) = it.next() {
        let mut value = |name: &'static str| {
            it.next()
                .map(String::as_str)
                .ok_or(ArgError::MissingValue(name))
        };
        match option.as_str() {
            "--preset" => {
                let id = value("--preset")?;
                if presets::preset_json(id).is_none() {
                    return Err(ArgError::BadValue {
                        option: "--preset",
                        value: id.into(),
                        expected: "fusiform, biceps, bipennate or arm",
                    });
                }
                r.preset = id.into();
            }
            "--model" => r.model = Some(PathBuf::from(value("--model")?)),
            "--units" => {
                let v = value("--units")?;
                r.units = MeshUnits::parse(v).ok_or_else(|| ArgError::BadValue {
                    option: "--units",
                    value: v.into(),
                    expected: "auto, m, cm or mm",
                })?;
            }
            "--mode" => {
                r.mode = match value("--mode")? {
                    "exact" => ModeParam::Exact,
                    "morph" => ModeParam::Morph,
                    v => {
                        return Err(ArgError::BadValue {
                            option: "--mode",
                            value: v.into(),
                            expected: "exact or morph",
                        })
                    }
                }
            }
            "--width" => r.width = number("--width", value("--width")?, "a width in pixels")?,
            "--height" => r.height = number("--height", value("--height")?, "a height in pixels")?,
            "--depth" => {
                r.depth = number("--depth", value("--depth")?, "0..=7")?;
                in_range(
                    "--depth",
                    r.depth as f64,
                    0.0,
                    MAX_SUBDIVISION_DEPTH as f64,
                    "0..=7",
                )?;
            }
            "--kind" => {
                r.kind = match value("--kind")? {
                    "isotonic" => ContractionKind::Isotonic,
                    "isometric" => ContractionKind::Isometric,
                    v => {
                        return Err(ArgError::BadValue {
                            option: "--kind",
                            value: v.to_string(),
                            expected: "isotonic or isometric",
                        })
                    }
                }
            }
            "--degree" => {
                r.degree = in_range(
                    "--degree",
                    number("--degree", value("--degree")?, "0..=1")?,
                    0.0,
                    1.0,
                    "0..=1",
                )?
            }
            "--k" => {
                r.k = in_range(
                    "--k",
                    number("--k", value("--k")?, "0.1..=4")?,
                    0.1,
                    4.0,
                    "0.1..=4",
                )?
            }
            "--frames" => {
                r.frames = number(
                    "--frames",
                    value("--frames")?,
                    "a frame count from 2 to 240",
                )?;
                in_range(
                    "--frames",
                    r.frames as f64,
                    2.0,
                    240.0,
                    "a frame count from 2 to 240",
                )?;
            }
            "--frame-range" => r.range = frame_range(value("--frame-range")?)?,
            "--yaw" => r.yaw_deg = number("--yaw", value("--yaw")?, "degrees")?,
            "--pitch" => r.pitch_deg = number("--pitch", value("--pitch")?, "degrees")?,
            "--distance" => {
                let distance: f32 = number("--distance", value("--distance")?, "metres")?;
                in_range(
                    "--distance",
                    distance as f64,
                    1e-2,
                    100.0,
                    "0.01..=100 metres",
                )?;
                r.distance = Some(distance);
            }
            "--light" => r.lights.push(light(value("--light")?)?),
            "--shading" => {
                r.shading = match value("--shading")? {
                    "flat" => Shading::Flat,
                    "gouraud" => Shading::Gouraud,
                    "phong" => Shading::Phong,
                    v => {
                        return Err(ArgError::BadValue {
                            option: "--shading",
                            value: v.to_string(),
                            expected: "flat, gouraud or phong",
                        })
                    }
                }
            }
            "--aa" => r.aa = true,
            "--wire" => r.wire = true,
            "--striation" => r.striation = true,
            "--show-lights" => r.show_lights = true,
            "--out" => r.out = PathBuf::from(value("--out")?),
            other => return Err(ArgError::UnknownOption(other.to_string())),
        }
    }
    if r.width == 0 || r.height == 0 || r.width > 4096 || r.height > 4096 {
        return Err(ArgError::BadValue {
            option: "--width/--height",
            value: format!("{}×{}", r.width, r.height),
            expected: "1..=4096 each",
        });
    }
    Ok(r)
}

fn parse_bench(args: &[String]) -> Result<BenchArgs, ArgError> {
    let mut b = BenchArgs {
        scenarios: Vec::new(),
        frames: 30,
    };
    let mut it = args.iter();
    while let Some(option) = it.next() {
        let mut value = |name: &'static str| {
            it.next()
                .map(String::as_str)
                .ok_or(ArgError::MissingValue(name))
        };
        match option.as_str() {
            "--scenario" => b.scenarios.push(value("--scenario")?.to_string()),
            "--frames" => {
                b.frames = number("--frames", value("--frames")?, "a frame count ≥ 1")?;
                in_range(
                    "--frames",
                    b.frames as f64,
                    1.0,
                    100_000.0,
                    "a frame count ≥ 1",
                )?;
            }
            other => return Err(ArgError::UnknownOption(other.to_string())),
        }
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn render_options_parse_into_their_fields() {
        let Command::Render(r) = parse(&args("render --width 320 --height 200 --frames 10 --frame-range 2..=4 --shading flat --aa --light 0.1,0.2,0.3,1.5,ff8000 --out x")).unwrap() else {
            panic!("not a render command")
        };
        assert_eq!(
            (r.width, r.height, r.frames, r.range, r.shading, r.aa),
            (320, 200, 10, (2, 5), Shading::Flat, true)
        );
        assert_eq!(
            r.lights,
            vec![Light {
                position: [0.1, 0.2, 0.3],
                intensity: 1.5,
                colour: 0xff8000
            }]
        );
        assert_eq!(r.out, PathBuf::from("x"));
        assert_eq!(r.units, MeshUnits::Auto);
        let Command::Render(r) = parse(&args("render --model m.obj --units mm")).unwrap() else {
            panic!("not a render command")
        };
        assert_eq!(
            (r.model, r.units),
            (Some(PathBuf::from("m.obj")), MeshUnits::Millimetres)
        );
    }

    #[test]
    fn bad_values_name_the_option() {
        assert_eq!(
            parse(&args("render --shading toon"))
                .unwrap_err()
                .to_string(),
            "--shading `toon`: expected flat, gouraud or phong"
        );
        assert_eq!(
            parse(&args("render --units inch")).unwrap_err().to_string(),
            "--units `inch`: expected auto, m, cm or mm"
        );
        assert!(matches!(
            parse(&args("render --light 1,2,3")),
            Err(ArgError::BadValue {
                option: "--light",
                ..
            })
        ));
        assert!(matches!(
            parse(&args("render --frame-range 5..5")),
            Err(ArgError::BadValue {
                option: "--frame-range",
                ..
            })
        ));
        assert_eq!(
            parse(&args("render --width")),
            Err(ArgError::MissingValue("--width"))
        );
        assert_eq!(
            parse(&args("paint")),
            Err(ArgError::UnknownCommand("paint".into()))
        );
    }

    #[test]
    fn bench_collects_scenarios() {
        assert_eq!(
            parse(&args(
                "bench --scenario arm --scenario report-depth-5 --frames 5"
            ))
            .unwrap(),
            Command::Bench(BenchArgs {
                scenarios: vec!["arm".into(), "report-depth-5".into()],
                frames: 5
            })
        );
    }
}
