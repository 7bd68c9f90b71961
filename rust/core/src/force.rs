//! A Hill-type muscle with OpenSim's Thelen2003Muscle curves and first-order activation
//! dynamics, in the rigid-tendon limit.
//!
//! F = F_max · (a · f_L(l̃) · f_V(ṽ) + f_PE(l̃)) · cos α along the tendon, where
//! - f_L(l̃) = exp(−(l̃ − 1)² / γ) is the active force-length curve;
//! - f_PE(l̃) = (exp(k_PE·(l̃ − 1)/e0) − 1) / (exp(k_PE) − 1) above l̃ = 1, and 0 below, is the
//!   passive curve;
//! - f_V is Thelen's force-velocity curve (his eqs. 6 and 7, solved for the force), of the fibre
//!   velocity ṽ in optimal fibre lengths per second;
//! - α follows from a fibre sheet of constant width: l_f·sin α = l0·sin α0.
//!
//! Every constant is the value OpenSim's arm26 model gives each of its six muscles (which differs
//! from the Thelen2003Muscle class defaults for γ, k_PE, A_f and both time constants), or, where
//! arm26 sets none, the class's own: the tests hold each to its source.
//!
//! The tendon is rigid: with a tendon slack length L_s, fibres take all of the musculotendon
//! length L beyond it, l_f·cos α = L − L_s, so l_f = sqrt((L − L_s)² + (l0·sin α0)²). A muscle
//! without L_s keeps the older law, fibres lengthening and shortening in proportion to its belly.

/// γ: the width of the active force-length curve (arm26's `KshapeActive`).
pub const ACTIVE_SHAPE: f64 = 0.5;
/// k_PE: the passive curve's exponential shape factor (arm26's `KshapePassive`).
pub const PASSIVE_SHAPE: f64 = 4.0;
/// e0: the passive fibre strain at which passive force equals the maximum isometric force
/// (arm26's `FmaxMuscleStrain`).
pub const PASSIVE_STRAIN_AT_MAX_FORCE: f64 = 0.6;
/// A_f: the force-velocity curve's shape factor (arm26's `Af`).
pub const FORCE_VELOCITY_SHAPE: f64 = 0.3;
/// F_len: the force, over the isometric force, that lengthening fibres approach (arm26's `Flen`).
pub const MAX_LENGTHENING_FORCE: f64 = 1.8;
/// V_max: the fibres' maximum shortening velocity at full activation, in optimal fibre lengths
/// per second (arm26's `max_contraction_velocity`).
pub const MAX_CONTRACTION_VELOCITY: f64 = 10.0;
/// Where Thelen2003Muscle continues the lengthening curve as a straight line, as a fraction of
/// F_len (the class default `fv_linear_extrap_threshold`, which arm26 leaves as it is).
pub const FV_EXTRAPOLATION_THRESHOLD: f64 = 0.95;
/// τ_a, seconds (arm26's `activation_time_constant`).
pub const ACTIVATION_TIME_CONSTANT: f64 = 0.01;
/// τ_d, seconds (arm26's `deactivation_time_constant`).
pub const DEACTIVATION_TIME_CONSTANT: f64 = 0.04;
/// The activation the time constants are evaluated at, at least (Thelen2003Muscle's
/// `activation_minimum_value`).
pub const MINIMUM_ACTIVATION: f64 = 0.01;
/// The largest pennation angle, acos(0.1) ≈ 84.3° (OpenSim's MuscleFixedWidthPennationModel):
/// fibres shorter than their sheet is wide stay at it.
pub const MAX_PENNATION: f64 = 1.470_628_905_633_336_8;

/// Active force-length multiplier at normalised fibre length `l`.
pub fn active_force_length(l: f64) -> f64 {
    (-(l - 1.0).powi(2) / ACTIVE_SHAPE).exp()
}

/// Passive force-length multiplier at normalised fibre length `l`.
pub fn passive_force_length(l: f64) -> f64 {
    if l <= 1.0 {
        return 0.0;
    }
    ((PASSIVE_SHAPE * (l - 1.0) / PASSIVE_STRAIN_AT_MAX_FORCE).exp() - 1.0)
        / (PASSIVE_SHAPE.exp() - 1.0)
}

/// Thelen's force-velocity multiplier at fibre velocity `velocity` (optimal fibre lengths per
/// second, negative shortening) and activation `activation`.
///
/// Thelen gives the velocity of a force: ṽ/V_max = (0.25 + 0.75a)·(f_V − 1)/b with
/// b = 1 + f_V/A_f when shortening and b = (2 + 2/A_f)·(F_len − f_V)/(F_len − 1) when
/// lengthening. Solved for f_V: shortening gives (c + v)/(c − v/A_f), zero at v = −c, the
/// fastest the fibres shorten at this activation (and zero beyond, where the force would turn
/// negative); lengthening gives (c + v·k·F_len)/(c + v·k), continued as a straight line past
/// 0.95·F_len (`FV_EXTRAPOLATION_THRESHOLD`) as Thelen2003Muscle does, with c = 0.25 + 0.75a,
/// v = ṽ/V_max and k = (2 + 2/A_f)/(F_len − 1).
pub fn force_velocity(velocity: f64, activation: f64) -> f64 {
    let c = 0.25 + 0.75 * activation.clamp(0.0, 1.0);
    let v = velocity / MAX_CONTRACTION_VELOCITY;
    if v <= 0.0 {
        return ((c + v) / (c - v / FORCE_VELOCITY_SHAPE)).max(0.0);
    }
    let flen = MAX_LENGTHENING_FORCE;
    let k = (2.0 + 2.0 / FORCE_VELOCITY_SHAPE) / (flen - 1.0);
    let fv = (c + v * k * flen) / (c + v * k);
    let last = FV_EXTRAPOLATION_THRESHOLD * flen;
    if fv <= last {
        return fv;
    }
    let v_last = c * (last - 1.0) / (k * (flen - last));
    let slope = c * (flen - 1.0) / (k * (flen - last).powi(2));
    last + (v - v_last) / slope
}

/// The rate of change of activation at `activation` under `excitation` (per second): Thelen's
/// first-order dynamics, (u − a)/τ with τ = τ_a·(0.5 + 1.5a) while activation rises and
/// τ_d/(0.5 + 1.5a) while it falls, a taken at least 0.01 (`MINIMUM_ACTIVATION`; OpenSim's
/// MuscleFirstOrderActivationDynamicModel).
pub fn activation_rate(activation: f64, excitation: f64) -> f64 {
    let a = activation.clamp(MINIMUM_ACTIVATION, 1.0);
    let u = excitation.clamp(0.0, 1.0);
    let tau = if u > a {
        ACTIVATION_TIME_CONSTANT * (0.5 + 1.5 * a)
    } else {
        DEACTIVATION_TIME_CONSTANT / (0.5 + 1.5 * a)
    };
    (u - a) / tau
}

/// The longest step the activation integrator takes (s): a twentieth of the shortest time
/// constant, 5 ms, keeps RK4 within 1e-7 of the exact activation.
const ACTIVATION_STEP: f64 = 2.5e-4;

/// Activation at time `time` of an excitation ramp rising from 0 at time 0 to `peak` at time
/// `ramp` (s), starting from rest. It is integrated from time 0 in equal steps chosen from
/// `time` alone, so it depends on the time and the ramp only, never on what was asked before.
/// A ramp of no duration is a step: activation is `peak` at once.
pub fn ramp_activation(peak: f64, ramp: f64, time: f64) -> f64 {
    if ramp <= 0.0 {
        return peak;
    }
    if time <= 0.0 {
        return 0.0;
    }
    let excitation = |t: f64| peak * (t / ramp).min(1.0);
    let steps = (time / ACTIVATION_STEP).ceil().max(1.0);
    let h = time / steps;
    let mut a = 0.0;
    for i in 0..steps as u64 {
        let t = i as f64 * h;
        let k1 = activation_rate(a, excitation(t));
        let k2 = activation_rate(a + 0.5 * h * k1, excitation(t + 0.5 * h));
        let k3 = activation_rate(a + 0.5 * h * k2, excitation(t + 0.5 * h));
        let k4 = activation_rate(a + h * k3, excitation(t + h));
        a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    a.clamp(0.0, 1.0)
}

/// A muscle's force parameters, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceParams {
    /// F_max, the maximum isometric force (N).
    pub max_force: f64,
    /// l0, the fibre length at which active force peaks (m).
    pub optimal_fibre_length: f64,
    /// α0, the pennation angle at optimal fibre length (rad).
    pub pennation: f64,
    /// L_s, the rigid tendon's length (m), where the model gives one: the fibres then take the
    /// rest of the musculotendon length. The tendons a model draws are at most this long; the
    /// rest of it is not drawn.
    pub tendon_slack_length: Option<f64>,
    /// Fibre length in the relaxed pose (m), for a muscle without a tendon slack length: its
    /// fibres lengthen and shorten with the belly.
    pub relaxed_fibre_length: f64,
    /// Activation during an isotonic contraction, in [0, 1]; an isometric one uses its tension.
    pub isotonic_activation: f64,
}

impl Default for ForceParams {
    /// A generic 10 cm fusiform muscle at optimal length.
    fn default() -> Self {
        ForceParams {
            max_force: 500.0,
            optimal_fibre_length: 0.1,
            pennation: 0.0,
            tendon_slack_length: None,
            relaxed_fibre_length: 0.1,
            isotonic_activation: 1.0,
        }
    }
}

/// The fibres of a muscle in one pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fibres {
    /// l̃, the fibre length over the optimal fibre length.
    pub length: f64,
    /// α, the angle between the fibres and the tendon (rad).
    pub pennation: f64,
}

/// A muscle's force along its tendon, split into what the fibres' activation and their stretch
/// contribute (N).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MuscleForce {
    /// F_max · a · f_L · f_V · cos α.
    pub active: f64,
    /// F_max · f_PE · cos α.
    pub passive: f64,
}

impl MuscleForce {
    /// Active and passive together: the tendon's force (N).
    pub fn total(&self) -> f64 {
        self.active + self.passive
    }
}

impl ForceParams {
    /// h = l0·sin α0, the fibre sheet's constant width (m).
    pub fn sheet_width(&self) -> f64 {
        self.optimal_fibre_length * self.pennation.sin()
    }

    /// The fibres when the belly is `belly` long along the path and was `relaxed_belly` long
    /// relaxed. With a tendon slack length the belly is the fibres' length along the tendon
    /// (l_f·cos α = L − L_s, the belly being what the drawn tendons leave of the path, and L_s
    /// the drawn tendons and the part not drawn); without one the fibres follow the belly in
    /// proportion from their relaxed length.
    pub fn fibres(&self, belly: f64, relaxed_belly: f64) -> Fibres {
        let width = self.sheet_width();
        let fibre = match self.tendon_slack_length {
            Some(_) => belly.max(0.0).hypot(width),
            None => self.relaxed_fibre_length * belly / relaxed_belly,
        };
        self.fibres_of_length(fibre)
    }

    /// The fibres at length `fibre` (m), their pennation from the sheet's constant width.
    pub fn fibres_of_length(&self, fibre: f64) -> Fibres {
        let sin = (self.sheet_width() / fibre.max(f64::MIN_POSITIVE)).min(MAX_PENNATION.sin());
        Fibres {
            length: fibre / self.optimal_fibre_length,
            pennation: sin.asin(),
        }
    }

    /// The force along the tendon at `activation`, fibres `fibres` and fibre velocity
    /// `velocity` (optimal fibre lengths per second).
    pub fn force(&self, activation: f64, fibres: Fibres, velocity: f64) -> MuscleForce {
        let along = self.max_force * fibres.pennation.cos();
        let l = fibres.length;
        MuscleForce {
            active: along
                * activation
                * active_force_length(l)
                * force_velocity(velocity, activation),
            passive: along * passive_force_length(l),
        }
    }
}

/// One sample of the force-length curves, for plotting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// l̃, the fibre length over the optimal fibre length.
    pub normalised_fibre_length: f64,
    /// f_L(l̃), the active force-length multiplier.
    pub active: f64,
    /// f_PE(l̃), the passive force-length multiplier.
    pub passive: f64,
}

/// `samples` evenly spaced points of both curves from l̃ = `from` to `to` (both included).
pub fn force_length_curves(from: f64, to: f64, samples: usize) -> Vec<CurvePoint> {
    let steps = samples.max(2) - 1;
    (0..=steps)
        .map(|i| {
            let l = from + (to - from) * i as f64 / steps as f64;
            CurvePoint {
                normalised_fibre_length: l,
                active: active_force_length(l),
                passive: passive_force_length(l),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(got: f64, want: f64, what: &str) {
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{what}: got {got}, want {want}"
        );
    }

    #[test]
    fn active_curve_peaks_at_optimal_length_and_matches_the_gaussian() {
        close(active_force_length(1.0), 1.0, "f_L(1)");
        // exp(−0.25/0.5) = exp(−0.5)
        close(
            active_force_length(0.5),
            0.606_530_659_712_633_4,
            "f_L(0.5)",
        );
        close(
            active_force_length(1.5),
            0.606_530_659_712_633_4,
            "f_L(1.5)",
        );
        // exp(−0.04/0.5) = exp(−0.08)
        close(
            active_force_length(0.8),
            0.923_116_346_386_635_8,
            "f_L(0.8)",
        );
    }

    #[test]
    fn passive_curve_is_zero_when_slack_and_reaches_one_at_strain_e0() {
        close(passive_force_length(0.7), 0.0, "f_PE(0.7)");
        close(passive_force_length(1.0), 0.0, "f_PE(1)");
        close(passive_force_length(1.6), 1.0, "f_PE(1.6)");
        // (exp(4·0.2/0.6) − 1)/(exp(4) − 1) = (e^(4/3) − 1)/(e^4 − 1)
        let want = ((4.0f64 / 3.0).exp() - 1.0) / (4.0f64.exp() - 1.0);
        close(passive_force_length(1.2), want, "f_PE(1.2)");
        close(want, 0.052_122_468_647_810_01, "the formula's value at 1.2");
    }

    /// Thelen2003Muscle::calcdlceN (OpenSim), transcribed: the normalised fibre velocity
    /// (over V_max) at which activation `a` and active force-length factor `fal` give the
    /// active fibre force `fm` (over F_max), continued linearly outside its range.
    fn thelen_dlcen(a: f64, fal: f64, fm: f64) -> f64 {
        let (af, flen) = (FORCE_VELOCITY_SHAPE, MAX_LENGTHENING_FORCE);
        let afl = a * fal;
        let c = 0.25 + 0.75 * a;
        let asy_e = afl * flen;
        let b_of = |fm: f64| {
            if fm <= afl {
                (afl + fm / af, 1.0 / af)
            } else {
                (
                    (2.0 + 2.0 / af) * (afl * flen - fm) / (flen - 1.0),
                    -(2.0 + 2.0 / af) / (flen - 1.0),
                )
            }
        };
        if fm > 0.0 && fm < asy_e * FV_EXTRAPOLATION_THRESHOLD {
            let (b, _) = b_of(fm);
            return c * (fm - afl) / b;
        }
        let fm0 = if fm <= 0.0 {
            0.0
        } else {
            FV_EXTRAPOLATION_THRESHOLD * asy_e
        };
        let (b, db) = b_of(fm0);
        let dlce0 = c * (fm0 - afl) / b;
        let slope = c / b - c * (fm0 - afl) / (b * b) * db;
        dlce0 + slope * (fm - fm0)
    }

    #[test]
    fn force_velocity_inverts_thelens_velocity_formula() {
        // Shortening fast and slowly, isometric, lengthening, and past the straight-line
        // continuation; at full and at partial activation.
        for a in [1.0, 0.4] {
            let fastest = (0.25 + 0.75 * a) * MAX_CONTRACTION_VELOCITY;
            for velocity in [-0.8 * fastest, -0.2 * fastest, 0.0, 0.5, 10.0] {
                let fv = force_velocity(velocity, a);
                let fal = 0.9;
                let back = thelen_dlcen(a, fal, a * fal * fv) * MAX_CONTRACTION_VELOCITY;
                assert!(
                    (back - velocity).abs() < 1e-9,
                    "a = {a}, v = {velocity} l0/s: f_V = {fv}, which Thelen's formula puts at {back} l0/s"
                );
            }
        }
        close(force_velocity(0.0, 1.0), 1.0, "isometric");
        close(force_velocity(-10.0, 1.0), 0.0, "at V_max, full activation");
        assert_eq!(force_velocity(-20.0, 1.0), 0.0, "faster than V_max");
        // Lengthening force rises towards F_len = 1.8 and passes 0.95·F_len on a straight line.
        assert!((1.0..1.8).contains(&force_velocity(0.5, 1.0)));
        assert!(force_velocity(10.0, 1.0) > 0.95 * 1.8);
    }

    #[test]
    fn constants_are_arm26s_and_opensims() {
        // arm26.osim gives every muscle these (opensim-models, Models/Arm26/arm26.osim).
        assert_eq!(
            [
                ACTIVE_SHAPE,
                PASSIVE_SHAPE,
                PASSIVE_STRAIN_AT_MAX_FORCE,
                FORCE_VELOCITY_SHAPE
            ],
            [0.5, 4.0, 0.6, 0.3]
        );
        assert_eq!(
            [MAX_LENGTHENING_FORCE, MAX_CONTRACTION_VELOCITY],
            [1.8, 10.0]
        );
        assert_eq!(
            [ACTIVATION_TIME_CONSTANT, DEACTIVATION_TIME_CONSTANT],
            [0.01, 0.04]
        );
        close(MAX_PENNATION, 0.1f64.acos(), "acos(0.1)");
    }

    #[test]
    fn activation_lags_a_ramp_by_about_its_time_constant() {
        close(ramp_activation(0.7, 0.0, 0.3), 0.7, "a step");
        close(ramp_activation(1.0, 1.0, 0.0), 0.0, "at rest at time 0");
        // A 1 s ramp to full excitation: activation trails it by about τ_a·(0.5 + 1.5a),
        // 20 ms near a = 1, so it ends near 0.98.
        let end = ramp_activation(1.0, 1.0, 1.0);
        assert!(
            (0.975..0.985).contains(&end),
            "activation {end} at the end of a 1 s ramp"
        );
        let mid = ramp_activation(1.0, 1.0, 0.5);
        assert!(
            (0.47..0.49).contains(&mid),
            "activation {mid} half-way up the ramp"
        );
        // Rising: activation climbs towards a held excitation.
        assert!(activation_rate(0.2, 0.9) > 0.0 && activation_rate(0.9, 0.2) < 0.0);
        close(
            activation_rate(0.5, 1.0),
            0.5 / (0.01 * (0.5 + 0.75)),
            "rising rate at a = 0.5",
        );
        close(
            activation_rate(0.5, 0.0),
            -0.5 / (0.04 / (0.5 + 0.75)),
            "falling rate at a = 0.5",
        );
    }

    #[test]
    fn fibres_take_the_musculotendon_length_beyond_the_tendon_with_a_sheet_of_constant_width() {
        let p = ForceParams {
            optimal_fibre_length: 0.134,
            pennation: 0.2094,
            tendon_slack_length: Some(0.143),
            ..ForceParams::default()
        };
        // The belly is the fibres' length along the tendon, L − L_s.
        let along = 0.12;
        let fibres = p.fibres(along, 0.2);
        let fibre = (along * along + (0.134 * 0.2094f64.sin()).powi(2)).sqrt();
        close(fibres.length, fibre / 0.134, "l_f / l0");
        close(
            fibres.pennation.sin() * fibre,
            0.134 * 0.2094f64.sin(),
            "width",
        );
        // At optimal length the pennation is α0.
        close(p.fibres_of_length(0.134).pennation, 0.2094, "α at l0");
        // Shorter than the sheet is wide, the angle stops at acos(0.1).
        close(
            p.fibres_of_length(0.01).pennation,
            MAX_PENNATION,
            "α for short fibres",
        );
    }

    #[test]
    fn without_a_tendon_slack_length_fibres_shorten_with_the_belly() {
        let p = ForceParams {
            optimal_fibre_length: 0.1157,
            relaxed_fibre_length: 0.13,
            ..ForceParams::default()
        };
        close(p.fibres(0.2, 0.2).length, 0.13 / 0.1157, "relaxed");
        close(
            p.fibres(0.15, 0.2).length,
            0.13 / 0.1157 * 0.75,
            "shortened by a quarter",
        );
    }

    #[test]
    fn hill_force_combines_activation_curves_velocity_and_pennation() {
        let p = ForceParams {
            max_force: 798.52,
            optimal_fibre_length: 0.134,
            pennation: 0.2094,
            ..ForceParams::default()
        };
        let optimal = p.fibres_of_length(0.134);
        close(
            p.force(1.0, optimal, 0.0).total(),
            798.52 * 0.2094f64.cos(),
            "full activation at optimal length",
        );
        close(
            p.force(0.0, optimal, 0.0).total(),
            0.0,
            "no activation, no stretch",
        );
        let stretched = p.fibres_of_length(1.3 * 0.134);
        let cos = stretched.pennation.cos();
        let f = p.force(0.4, stretched, -1.5);
        close(
            f.active,
            798.52 * 0.4 * active_force_length(1.3) * force_velocity(-1.5, 0.4) * cos,
            "active, shortening",
        );
        close(
            f.passive,
            798.52 * passive_force_length(1.3) * cos,
            "passive",
        );
    }

    #[test]
    fn sampled_curves_span_the_requested_range() {
        let curve = force_length_curves(0.5, 1.7, 13);
        assert_eq!(curve.len(), 13);
        close(curve[0].normalised_fibre_length, 0.5, "first sample");
        close(curve[12].normalised_fibre_length, 1.7, "last sample");
        close(curve[5].active, active_force_length(1.0), "sample at 1.0");
    }
}
