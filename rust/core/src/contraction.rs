//! Contraction laws: what one frame of a contraction asks of a muscle, and the ellipsoidal
//! belly's answer (Scheepers et al. 1997).
//!
//! The relaxed belly fixes two invariants once: its volume v = 4/3·π·a·b·c and its cross-section
//! ratio r = a/b. Every contracted shape is derived from those invariants, never from the previous
//! frame, so volume cannot drift however many frames are evaluated. The other kinds of muscle
//! (`muscle::*`) apply the same two rules to their own geometry: isotonic shortens at constant
//! volume, isometric keeps length and changes the cross-section ratio by `(1 − t + k·t)`.

use std::f64::consts::PI;

/// The two ways a muscle contracts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContractionKind {
    /// Shortens under constant load; `amount` is the degree d in [0, 1].
    Isotonic,
    /// Keeps its length and raises tension; `amount` is the tension t in [0, 1].
    Isometric,
}

/// One instant of a contraction: its kind, how far it has gone (degree or tension in [0, 1]) and
/// the isometric bulge control k.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contraction {
    /// Isotonic or isometric.
    pub kind: ContractionKind,
    /// The degree d (isotonic) or tension t (isometric), in [0, 1].
    pub amount: f64,
    /// The isometric bulge control k.
    pub bulge: f64,
}

impl Contraction {
    /// The isometric tension; zero for an isotonic contraction.
    pub fn tension(&self) -> f64 {
        match self.kind {
            ContractionKind::Isotonic => 0.0,
            ContractionKind::Isometric => self.amount,
        }
    }

    /// The isotonic degree; zero for an isometric contraction.
    pub fn degree(&self) -> f64 {
        match self.kind {
            ContractionKind::Isotonic => self.amount,
            ContractionKind::Isometric => 0.0,
        }
    }

    /// The factor `(1 − t + k·t)` by which isometric tension multiplies the cross-section ratio.
    pub fn ratio_factor(&self) -> f64 {
        let t = self.tension();
        1.0 - t + self.bulge * t
    }
}

/// Wilhelms & Van Gelder's rule for a generalised cylinder: when its axis goes from the relaxed
/// length `relaxed` to `length`, every section scales by sqrt(l_n / l), which keeps ∫A ds.
pub fn section_scale(relaxed: f64, length: f64) -> f64 {
    (relaxed / length).sqrt()
}

/// Semi-axes of an ellipsoidal belly: `a` across (x), `b` through (y), `c` half the length (z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BellyShape {
    /// Semi-axis across (x).
    pub a: f64,
    /// Semi-axis through (y).
    pub b: f64,
    /// Semi-axis along (z), half the belly's length.
    pub c: f64,
}

impl BellyShape {
    /// Volume of the ellipsoid, 4/3·π·a·b·c.
    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * PI * self.a * self.b * self.c
    }

    /// Full belly length, 2c.
    pub fn length(&self) -> f64 {
        2.0 * self.c
    }

    /// Isotonic contraction to a new belly length `length`: c' = l'/2,
    /// b' = sqrt(3v / (4π·r·c')), a' = b'·r, with v and r those of `self` (the relaxed belly).
    pub fn isotonic(&self, length: f64) -> BellyShape {
        let r = self.a / self.b;
        let c = length / 2.0;
        let b = (3.0 * self.volume() / (4.0 * PI * r * c)).sqrt();
        BellyShape { a: b * r, b, c }
    }

    /// Isometric contraction: the length is kept and the cross-section ratio becomes
    /// r = (1 − t + k·t)·r_n for tension `t` in [0, 1] and bulge control `k`; the area a·b, and so
    /// the volume, is kept.
    pub fn isometric(&self, tension: f64, bulge: f64) -> BellyShape {
        let r = (1.0 - tension + bulge * tension) * (self.a / self.b);
        let b = (self.a * self.b / r).sqrt();
        BellyShape {
            a: b * r,
            b,
            c: self.c,
        }
    }

    /// The belly at a given length and contraction, from the relaxed belly `self`: the isotonic
    /// law to reach `length`, then the isometric ratio change (an identity at zero tension).
    pub fn contracted(&self, length: f64, contraction: &Contraction) -> BellyShape {
        self.isotonic(length)
            .isometric(contraction.tension(), contraction.bulge)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RELAXED: BellyShape = BellyShape {
        a: 1.5,
        b: 1.0,
        c: 5.0,
    };

    fn round4(x: f64) -> f64 {
        (x * 1e4).round() / 1e4
    }

    #[test]
    fn isotonic_contraction_matches_the_reports_numbers() {
        let s = RELAXED.isotonic(0.9 * 10.0);
        assert_eq!((round4(s.a), round4(s.b)), (1.5811, 1.0541), "{s:?}");
        let s = RELAXED.isotonic(0.8 * 10.0);
        assert_eq!((round4(s.a), round4(s.b)), (1.6771, 1.1180), "{s:?}");
    }

    #[test]
    fn isotonic_contraction_keeps_volume_and_ratio() {
        let v = RELAXED.volume();
        for i in 0..=100 {
            let degree = i as f64 / 100.0;
            let s = RELAXED.isotonic(RELAXED.length() * (1.0 - 0.3 * degree));
            let drift = (s.volume() - v).abs() / v;
            assert!(
                drift < 1e-9,
                "degree {degree}: volume {} vs {v} (relative {drift:e})",
                s.volume()
            );
            assert!(
                (s.a / s.b - 1.5).abs() < 1e-12,
                "degree {degree}: ratio {}",
                s.a / s.b
            );
            assert!((s.length() - RELAXED.length() * (1.0 - 0.3 * degree)).abs() < 1e-12);
        }
    }

    #[test]
    fn isometric_contraction_keeps_length_and_volume_and_bulges_by_k() {
        let v = RELAXED.volume();
        for i in 0..=100 {
            let t = i as f64 / 100.0;
            let s = RELAXED.isometric(t, 1.5);
            assert!(
                (s.volume() - v).abs() / v < 1e-9,
                "tension {t}: volume {}",
                s.volume()
            );
            assert_eq!(s.c, RELAXED.c);
            let expected_ratio = (1.0 - t + 1.5 * t) * 1.5;
            assert!(
                (s.a / s.b - expected_ratio).abs() < 1e-12,
                "tension {t}: ratio {}",
                s.a / s.b
            );
        }
    }
}
