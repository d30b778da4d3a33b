//! The two-link flexible robot of SAND97-0522 (Example 3, Appendix B, Table 6) re-derived:
//! x = [θ1, q1, θ2, q2] (EQ 23), one clamped-free mode per link, the kinematics of B-3 / A-16
//! (link 2's frame turns by θ2 from link 1's undeformed axis, at link 1's deflected tip;
//! quadratic modes g' = −½ φ'² shorten each link), and Lagrange's equations
//!
//!   M(x) ẍ = B τ − c(x, ẋ) − K x − D ẋ,  M = Σ ∫ μ Jᵀ J dχ,  c = Σ ∫ μ Jᵀ (J̇ ẋ) dχ,
//!
//! with J = ∂r/∂x of each particle, by Gauss-Legendre quadrature. B is constant (τ1 on θ1, τ2
//! on θ2). See the FlexibleTwoLink FMU's README for what this gives against the printed B-5..B-27.

use nalgebra::{Complex, Matrix4, Vector4};
use sand97::{modes, table6};
use serde::{Deserialize, Serialize};

type C64 = Complex<f64>;

const NODES: usize = 24;

/// Geometry and material of the two links (Table 6), and the mode normalisation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Links {
    pub rho: [f64; 2],
    pub e: [f64; 2],
    pub l: [f64; 2],
    pub w: [f64; 2],
    pub h: [f64; 2],
    /// Tip value of each mode shape; −1.32 reproduces the printed M22 and M44.
    pub phi_tip: [f64; 2],
    /// Modal stiffness; 0 means E I ∫ φ''² from the geometry.
    pub k_override: [f64; 2],
    /// Modal damping: force −d_i q̇_i.
    pub damping: [f64; 2],
}

impl Default for Links {
    fn default() -> Self {
        Links {
            rho: table6::RHO,
            e: table6::E,
            l: table6::L,
            w: table6::W,
            h: table6::H,
            phi_tip: [-1.32, -1.32],
            k_override: [0.0; 2],
            damping: [0.0; 2],
        }
    }
}

/// One quadrature node of a link: position, weight, mode value φ and quadratic mode g.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
struct Node {
    chi: f64,
    weight: f64,
    phi: f64,
    g: f64,
}

/// The equations of motion, ready to evaluate (quadrature prepared once).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Dynamics {
    pub links: Links,
    nodes: [Vec<Node>; 2],
    /// φ1 and g1 at link 1's tip (the elbow).
    elbow: (f64, f64),
    k: [f64; 2],
}

impl Links {
    fn mu(&self, i: usize) -> f64 {
        self.rho[i] * self.w[i] * self.h[i]
    }

    /// Mode shape of link i scaled to `phi_tip[i]` at the tip: (φ, φ', φ'') at χ.
    fn mode(&self, i: usize, chi: f64) -> (f64, f64, f64) {
        let (bl, l) = (modes::beta_l(1), self.l[i]);
        let scale = self.phi_tip[i] / modes::shape(bl, l, l);
        let (d1, d2) = modes::shape_derivatives(bl, l, chi);
        (scale * modes::shape(bl, l, chi), scale * d1, scale * d2)
    }

    /// g(χ) = −½ ∫₀^χ φ'² dξ (A-2, corrected to first derivatives).
    fn quadratic_mode(&self, i: usize, chi: f64) -> f64 {
        -0.5 * modes::gauss_legendre(NODES, chi).iter().map(|(xi, wt)| wt * self.mode(i, *xi).1.powi(2)).sum::<f64>()
    }

    /// Modal stiffness E I ∫ φ''² dχ of link i (I = w h³/12).
    pub fn stiffness(&self, i: usize) -> f64 {
        let ei = self.e[i] * self.w[i] * self.h[i].powi(3) / 12.0;
        modes::gauss_legendre(NODES, self.l[i]).iter().map(|(chi, wt)| wt * self.mode(i, *chi).2.powi(2)).sum::<f64>() * ei
    }
}

impl Dynamics {
    pub fn new(links: Links) -> Result<Dynamics, String> {
        for i in 0..2 {
            if !(links.mu(i) > 0.0 && links.l[i] > 0.0 && links.e[i] > 0.0 && links.phi_tip[i] != 0.0) {
                return Err(format!("link {}: rho, w, h, L, E must be positive and phi_tip non-zero", i + 1));
            }
        }
        let nodes = [0, 1].map(|i| {
            modes::gauss_legendre(NODES, links.l[i])
                .into_iter()
                .map(|(chi, weight)| Node { chi, weight, phi: links.mode(i, chi).0, g: links.quadratic_mode(i, chi) })
                .collect()
        });
        let k = [0, 1].map(|i| if links.k_override[i] > 0.0 { links.k_override[i] } else { links.stiffness(i) });
        let elbow = (links.mode(0, links.l[0]).0, links.quadratic_mode(0, links.l[0]));
        Ok(Dynamics { links, nodes, elbow, k })
    }

    /// Modal stiffness in use (link 1, link 2).
    pub fn k(&self) -> [f64; 2] {
        self.k
    }

    /// φ1(L1), the elbow's deflection per unit q1.
    pub fn elbow_mode(&self) -> f64 {
        self.elbow.0
    }

    /// Mass matrix and velocity terms at (x, ẋ).
    pub fn mass_and_bias(&self, x: &Vector4<f64>, v: &Vector4<f64>) -> (Matrix4<f64>, Vector4<f64>) {
        let i = C64::i();
        let (q1, q2, w1, w2) = (x[1], x[3], v[0], v[2]);
        let (dq1, dq2) = (v[1], v[3]);
        let mut m = Matrix4::zeros();
        let mut c = Vector4::zeros();
        let mut add = |mu: f64, j: [C64; 4], a: C64| {
            for k in 0..4 {
                for l in 0..4 {
                    m[(k, l)] += mu * (j[k].conj() * j[l]).re;
                }
                c[k] += mu * (j[k].conj() * a).re;
            }
        };
        // Link 1 (frame of θ1, whose rotation drops out of every inner product).
        for n in &self.nodes[0] {
            let p = C64::new(n.chi + n.g * q1 * q1, n.phi * q1);
            let dp = C64::new(2.0 * n.g * q1 * dq1, n.phi * dq1);
            let j = [i * p, C64::new(2.0 * n.g * q1, n.phi), C64::new(0.0, 0.0), C64::new(0.0, 0.0)];
            let a = -w1 * w1 * p + 2.0 * i * w1 * dp + 2.0 * n.g * dq1 * dq1;
            add(self.links.mu(0) * n.weight, j, a);
        }
        // Link 2, from link 1's deflected tip, turned by θ2 from link 1's axis.
        let (phi_e, g_e) = self.elbow;
        let tip = C64::new(self.links.l[0] + g_e * q1 * q1, phi_e * q1);
        let dtip = C64::new(2.0 * g_e * q1 * dq1, phi_e * dq1);
        let e2 = C64::from_polar(1.0, x[2]);
        for n in &self.nodes[1] {
            let p = C64::new(n.chi + n.g * q2 * q2, n.phi * q2);
            let dp = C64::new(2.0 * n.g * q2 * dq2, n.phi * dq2);
            let r = tip + e2 * p;
            let dr = dtip + e2 * (i * w2 * p + dp);
            let ddr = 2.0 * g_e * dq1 * dq1 + e2 * (-w2 * w2 * p + 2.0 * i * w2 * dp + 2.0 * n.g * dq2 * dq2);
            let j = [i * r, C64::new(2.0 * g_e * q1, phi_e), e2 * i * p, e2 * C64::new(2.0 * n.g * q2, n.phi)];
            let a = -w1 * w1 * r + 2.0 * i * w1 * dr + ddr;
            add(self.links.mu(1) * n.weight, j, a);
        }
        (m, c)
    }

    /// ẍ from the equations of motion, or an error if M is not positive definite.
    pub fn acceleration(&self, x: &Vector4<f64>, v: &Vector4<f64>, tau: [f64; 2]) -> Result<Vector4<f64>, String> {
        let (m, bias) = self.mass_and_bias(x, v);
        let force = self.force(x, v, &bias, tau);
        m.cholesky().map(|ch| ch.solve(&force)).ok_or_else(|| format!("the mass matrix is not positive definite at x = {x:?}"))
    }

    /// The right-hand side B τ − c − K x − D ẋ, for the velocity terms `bias` = c(x, ẋ).
    pub fn force(&self, x: &Vector4<f64>, v: &Vector4<f64>, bias: &Vector4<f64>, tau: [f64; 2]) -> Vector4<f64> {
        Vector4::new(tau[0], -self.k[0] * x[1] - self.links.damping[0] * v[1], tau[1], -self.k[1] * x[3] - self.links.damping[1] * v[3])
            - bias
    }

    /// Kinetic plus elastic energy at (x, ẋ).
    pub fn energy(&self, x: &Vector4<f64>, v: &Vector4<f64>) -> f64 {
        let (m, _) = self.mass_and_bias(x, v);
        0.5 * v.dot(&(m * v)) + 0.5 * (self.k[0] * x[1].powi(2) + self.k[1] * x[3].powi(2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sand97::appendix_b;

    fn model() -> Dynamics {
        Dynamics::new(Links::default()).unwrap()
    }

    fn mass_at(m: &Dynamics, theta2: f64) -> Matrix4<f64> {
        m.mass_and_bias(&Vector4::new(0.0, 0.0, theta2, 0.0), &Vector4::zeros()).0
    }

    #[test]
    fn the_printed_mass_matrix_is_indefinite() {
        for c2 in [1.0, 0.0, -1.0] {
            let mut printed = Matrix4::zeros();
            for ((r, c), constant, cosine) in appendix_b::M {
                printed[(r, c)] = constant + cosine * c2;
                printed[(c, r)] = printed[(r, c)];
            }
            let lowest = printed.symmetric_eigenvalues().min();
            assert!(lowest < 0.0, "cos θ2 = {c2}: lowest eigenvalue {lowest}");
        }
        assert!(mass_at(&model(), 0.0).symmetric_eigenvalues().min() > 0.0, "the re-derived one is positive definite");
    }

    #[test]
    fn re_derived_coefficients_match_the_printed_ones_but_the_sign_of_m31() {
        // The tip value -1.32 of both modes is chosen to reproduce the printed M22 and M44, so
        // those two of the ten comparisons hold by construction; the other eight are evidence.
        let m = model();
        let (at0, at90) = (mass_at(&m, 0.0), mass_at(&m, std::f64::consts::FRAC_PI_2));
        let fitted = [(1, 1), (3, 3)];
        let evidence = appendix_b::M.iter().filter(|(rc, _, _)| !fitted.contains(rc)).count();
        assert_eq!(evidence, 8);
        for ((r, c), constant, cosine) in appendix_b::M {
            let (ours_constant, ours_cosine) = (at90[(r, c)], at0[(r, c)] - at90[(r, c)]);
            assert!((ours_cosine - cosine).abs() < 0.006, "M{}{} cos: {ours_cosine:.4} vs {cosine}", r + 1, c + 1);
            if (r, c) == (2, 0) {
                assert!((ours_constant + constant).abs() < 0.006, "M31 constant: {ours_constant:.4} vs printed {constant}");
            } else {
                assert!((ours_constant - constant).abs() < 0.006, "M{}{}: {ours_constant:.4} vs {constant}", r + 1, c + 1);
            }
        }
    }

    #[test]
    fn table_6_stiffness_is_four_times_the_printed_one() {
        let m = model();
        for i in 0..2 {
            let ratio = m.links.stiffness(i) / appendix_b::K[i];
            assert!((ratio - 4.08).abs() < 0.03, "link {}: {ratio}", i + 1);
        }
    }

    #[test]
    fn velocity_terms_are_christoffel_terms_of_the_mass_matrix() {
        // c_k = Σ (∂M_kj/∂x_i − ½ ∂M_ij/∂x_k) v_i v_j, by central differences of M.
        let m = model();
        let x = Vector4::new(0.3, 0.02, 0.7, -0.03);
        let v = Vector4::new(0.8, -0.5, 1.2, 0.9);
        let (_, c) = m.mass_and_bias(&x, &v);
        let h = 1e-6;
        let dm = |i: usize| {
            let mut up = x;
            let mut down = x;
            up[i] += h;
            down[i] -= h;
            (m.mass_and_bias(&up, &v).0 - m.mass_and_bias(&down, &v).0) / (2.0 * h)
        };
        let derivatives: Vec<Matrix4<f64>> = (0..4).map(dm).collect();
        for k in 0..4 {
            let mut expected = 0.0;
            for i in 0..4 {
                for j in 0..4 {
                    expected += (derivatives[i][(k, j)] - 0.5 * derivatives[k][(i, j)]) * v[i] * v[j];
                }
            }
            assert!((c[k] - expected).abs() < 1e-6 * (1.0 + expected.abs()), "c[{k}] = {} vs {expected}", c[k]);
        }
    }
}
