//! A Hill-type estimate of a muscle's force from its activation, normalised fibre length and
//! pennation, with the force-length curves of OpenSim's Thelen2003Muscle.
//!
//! F = F_max · (a · f_L(l̃) + f_PE(l̃)) · cos α, where
//! - f_L(l̃) = exp(−(l̃ − 1)² / γ), γ = 0.5, is the active force-length curve;
//! - f_PE(l̃) = (exp(k_PE·(l̃ − 1)/e0) − 1) / (exp(k_PE) − 1), k_PE = 4, e0 = 0.6, is the passive
//!   curve, zero below the optimal length as in Thelen2003Muscle.
//!
//! The viewer has no velocities (every frame is a pose, not a moment in time), so the
//! force-velocity factor is 1: this is the isometric force at each pose. Pennation is held at its
//! value at optimal fibre length.

/// γ: the width of the active force-length curve.
pub const ACTIVE_SHAPE: f64 = 0.5;
/// k_PE: the passive curve's exponential shape factor.
pub const PASSIVE_SHAPE: f64 = 4.0;
/// e0: the passive fibre strain at which passive force equals the maximum isometric force.
pub const PASSIVE_STRAIN_AT_MAX_FORCE: f64 = 0.6;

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

/// A muscle's force parameters, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceParams {
    /// F_max, the maximum isometric force (N).
    pub max_force: f64,
    /// The fibre length at which active force peaks (m).
    pub optimal_fibre_length: f64,
    /// α at optimal fibre length (rad).
    pub pennation: f64,
    /// Fibre length in the relaxed pose (m); fibres then stretch and shorten with the belly.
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
            relaxed_fibre_length: 0.1,
            isotonic_activation: 1.0,
        }
    }
}

impl ForceParams {
    /// l̃ when the belly is `belly` long and was `relaxed_belly` long relaxed: fibres shorten in
    /// proportion to the belly.
    pub fn normalised_fibre_length(&self, belly: f64, relaxed_belly: f64) -> f64 {
        self.relaxed_fibre_length / self.optimal_fibre_length * (belly / relaxed_belly)
    }

    /// F = F_max · (a · f_L(l̃) + f_PE(l̃)) · cos α, in newtons.
    pub fn force(&self, activation: f64, normalised_fibre_length: f64) -> f64 {
        let l = normalised_fibre_length;
        self.max_force
            * (activation * active_force_length(l) + passive_force_length(l))
            * self.pennation.cos()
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

    #[test]
    fn hill_force_combines_activation_curves_and_pennation() {
        let p = ForceParams {
            max_force: 798.52,
            pennation: 0.2094,
            ..ForceParams::default()
        };
        close(
            p.force(1.0, 1.0),
            798.52 * 0.2094f64.cos(),
            "full activation at optimal length",
        );
        close(p.force(0.0, 1.0), 0.0, "no activation, no stretch");
        let l = 1.3;
        let want =
            798.52 * (0.4 * active_force_length(l) + passive_force_length(l)) * 0.2094f64.cos();
        close(p.force(0.4, l), want, "partial activation when stretched");
    }

    #[test]
    fn fibres_shorten_with_the_belly() {
        let p = ForceParams {
            optimal_fibre_length: 0.1157,
            relaxed_fibre_length: 0.13,
            ..ForceParams::default()
        };
        close(
            p.normalised_fibre_length(0.2, 0.2),
            0.13 / 0.1157,
            "relaxed",
        );
        close(
            p.normalised_fibre_length(0.15, 0.2),
            0.13 / 0.1157 * 0.75,
            "shortened by a quarter",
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
