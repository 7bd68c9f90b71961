//! Command-line parsing, by hand: the options are few and flat, and a parser crate would cost
//! more build time than this file.

use std::fmt;
use std::path::PathBuf;

use myomorph_core::{
    preset_json, ContractionKindParam as ContractionKind, Detail, LightParam as Light, MeshUnits,
    ModeParam, Range, ShadingParam as Shading, BULGE, DEFAULT_DURATION, DEGREE, DISTANCE, DURATION,
    MAX_DEPTH, MAX_DIMENSION, MAX_FRAMES, MIN_FRAMES, PRESET_IDS,
};

/// What `myomorph help` prints; the ranges come from the core's limits.
pub fn usage() -> String {
    format!(
        "usage:
  myomorph render [options]   write PNG frames of a contraction
      --preset ID              {presets} (default fusiform)
      --model FILE             a model file (Myomorph JSON, OBJ, glTF, GLB) instead of a preset
      --units auto|m|cm|mm     the unit of a mesh file's coordinates (default auto: glTF in metres, OBJ guessed from its size)
      --width N --height N     frame size in pixels, 1..={MAX_DIMENSION} (default 640×480)
      --depth N                belly subdivision depth 0..={MAX_DEPTH} (default 5)
      --detail auto|fixed      auto: each part as deep as its size on screen needs, up to the depth; fixed: all at the depth (default auto)
      --kind isotonic|isometric
      --degree X               isotonic degree or isometric tension, {degree} (default 1)
      --k X                    isometric bulge control, {k} (default 1.5)
      --frames N               frames in the contraction, {MIN_FRAMES}..={MAX_FRAMES} (default 2: relaxed and final)
      --mode exact|morph       how in-between frames are made (default exact)
      --duration S             seconds the contraction takes, {duration} (default {default_duration}; 0: quasi-static)
      --frame-range A..B       only frames A to B−1 (A..=B includes B)
      --yaw DEG --pitch DEG    camera orbit (default 0, 0)
      --distance M             camera distance, {distance} metres (default: frame the model)
      --light X,Y,Z,INTENSITY,RRGGBB       a point light (repeatable; default one white light)
      --shading flat|gouraud|phong         (default phong)
      --aa --wire --striation --show-lights
      --out DIR                output folder (default frames)
  myomorph bench [--scenario NAME]... [--frames N]
      prints a JSON array of median frame times, one object per scenario",
        presets = preset_list(),
        degree = span(DEGREE),
        k = span(BULGE),
        distance = span(DISTANCE),
        duration = span(DURATION),
        default_duration = DEFAULT_DURATION,
    )
}

/// A range as the messages write it: `0.1..=4`.
fn span(range: Range) -> String {
    format!("{}..={}", range.min, range.max)
}

/// The preset ids as a sentence: `fusiform, biceps, bipennate or arm`.
fn preset_list() -> String {
    match PRESET_IDS.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => PRESET_IDS.join(""),
    }
}

#[derive(Debug, PartialEq)]
pub enum ArgError {
    NoCommand,
    UnknownCommand(String),
    UnknownOption(String),
    MissingValue(&'static str),
    BadValue {
        option: &'static str,
        value: String,
        /// What the option takes, in words or as a range.
        expected: String,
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
    pub detail: Detail,
    pub kind: ContractionKind,
    pub degree: f64,
    pub k: f64,
    pub frames: u32,
    /// Seconds the contraction takes; 0 is quasi-static.
    pub duration: f64,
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

fn bad_value(option: &'static str, value: &str, expected: impl Into<String>) -> ArgError {
    ArgError::BadValue {
        option,
        value: value.to_string(),
        expected: expected.into(),
    }
}

fn number<T: std::str::FromStr>(
    option: &'static str,
    value: &str,
    expected: &str,
) -> Result<T, ArgError> {
    value
        .parse()
        .map_err(|_| bad_value(option, value, expected))
}

/// A number in `range`, which the message names when it is not.
fn number_in<T: std::str::FromStr + Into<f64> + Copy>(
    option: &'static str,
    value: &str,
    range: Range,
) -> Result<T, ArgError> {
    let parsed: T = number(option, value, &span(range))?;
    match range.contains(parsed.into()) {
        true => Ok(parsed),
        false => Err(bad_value(option, value, span(range))),
    }
}

/// A count's range, for [`number_in`].
fn counts(min: usize, max: usize) -> Range {
    Range {
        min: min as f64,
        max: max as f64,
    }
}

/// `X,Y,Z,INTENSITY,RRGGBB`, as in the page's link; the colour is sRGB.
fn light(value: &str) -> Result<Light, ArgError> {
    let bad = || bad_value("--light", value, "X,Y,Z,INTENSITY,RRGGBB");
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
    let bad = || bad_value("--frame-range", value, "A..B or A..=B");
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
        detail: Detail::Auto,
        kind: ContractionKind::Isotonic,
        degree: 1.0,
        k: 1.5,
        frames: 2,
        duration: DEFAULT_DURATION,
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
                if preset_json(id).is_none() {
                    return Err(bad_value("--preset", id, preset_list()));
                }
                r.preset = id.into();
            }
            "--model" => r.model = Some(PathBuf::from(value("--model")?)),
            "--units" => {
                let v = value("--units")?;
                r.units = MeshUnits::parse(v)
                    .ok_or_else(|| bad_value("--units", v, "auto, m, cm or mm"))?;
            }
            "--mode" => {
                r.mode = match value("--mode")? {
                    "exact" => ModeParam::Exact,
                    "morph" => ModeParam::Morph,
                    v => return Err(bad_value("--mode", v, "exact or morph")),
                }
            }
            "--width" => r.width = number("--width", value("--width")?, "a width in pixels")?,
            "--height" => r.height = number("--height", value("--height")?, "a height in pixels")?,
            "--depth" => {
                r.depth = number_in("--depth", value("--depth")?, counts(0, MAX_DEPTH as usize))?
            }
            "--detail" => {
                r.detail = match value("--detail")? {
                    "auto" => Detail::Auto,
                    "fixed" => Detail::Fixed,
                    v => return Err(bad_value("--detail", v, "auto or fixed")),
                }
            }
            "--kind" => {
                r.kind = match value("--kind")? {
                    "isotonic" => ContractionKind::Isotonic,
                    "isometric" => ContractionKind::Isometric,
                    v => return Err(bad_value("--kind", v, "isotonic or isometric")),
                }
            }
            "--degree" => r.degree = number_in("--degree", value("--degree")?, DEGREE)?,
            "--k" => r.k = number_in("--k", value("--k")?, BULGE)?,
            "--frames" => {
                let frames = counts(MIN_FRAMES, MAX_FRAMES);
                r.frames = number_in("--frames", value("--frames")?, frames)?;
            }
            "--duration" => r.duration = number_in("--duration", value("--duration")?, DURATION)?,
            "--frame-range" => r.range = frame_range(value("--frame-range")?)?,
            "--yaw" => r.yaw_deg = number("--yaw", value("--yaw")?, "degrees")?,
            "--pitch" => r.pitch_deg = number("--pitch", value("--pitch")?, "degrees")?,
            "--distance" => {
                r.distance = Some(number_in("--distance", value("--distance")?, DISTANCE)?)
            }
            "--light" => r.lights.push(light(value("--light")?)?),
            "--shading" => {
                r.shading = match value("--shading")? {
                    "flat" => Shading::Flat,
                    "gouraud" => Shading::Gouraud,
                    "phong" => Shading::Phong,
                    v => return Err(bad_value("--shading", v, "flat, gouraud or phong")),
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
    if r.width == 0 || r.height == 0 || r.width > MAX_DIMENSION || r.height > MAX_DIMENSION {
        let size = format!("{}×{}", r.width, r.height);
        let expected = format!("1..={MAX_DIMENSION} each");
        return Err(bad_value("--width/--height", &size, expected));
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
                b.frames = number_in("--frames", value("--frames")?, counts(1, 100_000))?;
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
    fn duration_is_read_in_seconds_and_checked_against_its_range() {
        let Command::Render(r) = parse(&args("render --duration 0.5")).unwrap() else {
            panic!("not a render command")
        };
        assert_eq!(r.duration, 0.5);
        let Command::Render(r) = parse(&args("render")).unwrap() else {
            panic!("not a render command")
        };
        assert_eq!(r.duration, DEFAULT_DURATION);
        assert_eq!(
            parse(&args("render --duration 11"))
                .unwrap_err()
                .to_string(),
            "--duration `11`: expected 0..=10"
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
