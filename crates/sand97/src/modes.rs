//! Clamped-free mode shapes of the link (Appendix A, A-10 and A-11), used for the tip
//! deflection u(L, t) = Σ φ_i(L) q_i (A-1 without the quadratic modes, which only shorten
//! the beam).
//!
//! Erratum: A-10 as printed is not a clamped-free mode (its curvature at the tip is not zero).
//! This module uses the corrected form
//!   φ_i(χ) = A_i [(sin βL + sinh βL)(cos βχ − cosh βχ) − (cos βL + cosh βL)(sin βχ − sinh βχ)],
//! with β_i L the roots of cos βL cosh βL = −1 (1.8751, 4.6941, 7.8548; the report rounds them),
//! A_i > 0 and the A-11 normalisation m_o ∫ φ_i² dχ = 1 with m_o = ρ w h.
//!
//! For clamped-free modes ∫₀ᴸ φ̃² dχ = L φ̃(L)² / 4, so the normalised tip value is
//! φ_i(L) = sgn(φ̃_i(L)) · 2 / sqrt(m_o L): −3.486, +3.486, −3.486 m per unit q for Table 4.
//! With A_i > 0, m_o ∫ χ φ_i dχ is negative for all three modes, the same sign as the hub
//! coupling implied by the printed matrices (B > 0), so the printed q's and these shapes agree
//! in sign. They do not agree in scale: the printed matrices imply modal masses of about 0.16
//! rather than 1 (see the crate README), so treat the tip deflection's magnitude as uncertain
//! by that factor.

/// β_i L for the first `n` clamped-free modes: Newton on cos x cosh x + 1 = 0.
pub fn beta_l(mode: usize) -> f64 {
    let mut x = (2.0 * mode as f64 - 1.0) * std::f64::consts::FRAC_PI_2;
    for _ in 0..50 {
        let f = x.cos() * x.cosh() + 1.0;
        let df = -x.sin() * x.cosh() + x.cos() * x.sinh();
        let dx = f / df;
        x -= dx;
        if dx.abs() < 1e-15 {
            break;
        }
    }
    x
}

/// The unnormalised corrected shape φ̃ at χ for β L = `bl` on a link of length `l`.
pub fn shape(bl: f64, l: f64, chi: f64) -> f64 {
    let b = bl / l;
    (bl.sin() + bl.sinh()) * ((b * chi).cos() - (b * chi).cosh()) - (bl.cos() + bl.cosh()) * ((b * chi).sin() - (b * chi).sinh())
}

/// First and second derivatives of [`shape`] with respect to χ.
pub fn shape_derivatives(bl: f64, l: f64, chi: f64) -> (f64, f64) {
    let b = bl / l;
    let (s, c) = (bl.sin() + bl.sinh(), bl.cos() + bl.cosh());
    let x = b * chi;
    let d1 = b * (-s * (x.sin() + x.sinh()) - c * (x.cos() - x.cosh()));
    let d2 = b * b * (-s * (x.cos() + x.cosh()) + c * (x.sin() + x.sinh()));
    (d1, d2)
}

/// Gauss-Legendre nodes and weights on [0, l] (Newton on the Legendre polynomial).
pub fn gauss_legendre(n: usize, l: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    (p0, p1) = (p1, p2);
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            (0.5 * l * (x + 1.0), 0.5 * l * w)
        })
        .collect()
}

/// φ_i(L) under A-11's normalisation, for mass per length `m_o` [kg/m] and length `l` [m].
pub fn tip_value(mode: usize, m_o: f64, l: f64) -> f64 {
    shape(beta_l(mode), l, l).signum() * 2.0 / (m_o * l).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_are_the_clamped_free_eigenvalues() {
        let expected = [1.875104068711961, 4.694091132974175, 7.854757438237325];
        for (i, e) in expected.iter().enumerate() {
            assert!((beta_l(i + 1) - e).abs() < 1e-12);
        }
    }

    #[test]
    fn corrected_shape_is_clamped_free() {
        let l = 1.0;
        for mode in 1..=3 {
            let bl = beta_l(mode);
            let h = 1e-4;
            let at = |x: f64| shape(bl, l, x);
            assert!(at(0.0).abs() < 1e-12);
            // Zero slope at the root, zero curvature and shear at the tip (finite differences).
            assert!(((at(h) - at(0.0)) / h).abs() < 1e-2 * at(l).abs());
            let curvature = (at(l) - 2.0 * at(l - h) + at(l - 2.0 * h)) / (h * h);
            assert!(curvature.abs() < 1e-2 * at(l).abs() * bl * bl, "mode {mode}: {curvature}");
        }
    }

    #[test]
    fn normalisation_identity_holds_by_quadrature() {
        let (l, n) = (1.0, 20000);
        for mode in 1..=3 {
            let bl = beta_l(mode);
            let h = l / n as f64;
            let f = |i: usize| shape(bl, l, i as f64 * h).powi(2);
            let simpson: f64 = (0..n / 2).map(|k| f(2 * k) + 4.0 * f(2 * k + 1) + f(2 * k + 2)).sum::<f64>() * h / 3.0;
            let identity = l * shape(bl, l, l).powi(2) / 4.0;
            assert!((simpson / identity - 1.0).abs() < 1e-9, "mode {mode}");
        }
    }

    #[test]
    fn gauss_legendre_is_exact_for_polynomials_of_degree_2n_minus_1() {
        let nodes = gauss_legendre(10, 2.0);
        let integral: f64 = nodes.iter().map(|(x, w)| w * x.powi(19)).sum();
        assert!((integral - 2f64.powi(20) / 20.0).abs() < 1e-9 * 2f64.powi(20));
        assert!((nodes.iter().map(|(_, w)| w).sum::<f64>() - 2.0).abs() < 1e-14);
    }

    #[test]
    fn shape_derivatives_match_finite_differences() {
        let (bl, l, chi, h) = (beta_l(1), 0.5, 0.3, 1e-5);
        let (d1, d2) = shape_derivatives(bl, l, chi);
        let f = |x: f64| shape(bl, l, x);
        assert!(((f(chi + h) - f(chi - h)) / (2.0 * h) - d1).abs() < 1e-6 * d1.abs());
        assert!(((f(chi + h) - 2.0 * f(chi) + f(chi - h)) / (h * h) - d2).abs() < 1e-4 * d2.abs());
        // Clamped-free: no curvature at the tip.
        assert!(shape_derivatives(bl, l, l).1.abs() < 1e-9 * d2.abs());
    }

    #[test]
    fn tip_values_for_table_4() {
        let m_o = 2700.0 * 0.0762 * 0.0016;
        let expected = [-3.485865584100881, 3.48586558410089, -3.485865584099816];
        for (i, e) in expected.iter().enumerate() {
            assert!((tip_value(i + 1, m_o, 1.0) - e).abs() < 1e-9);
        }
    }
}
