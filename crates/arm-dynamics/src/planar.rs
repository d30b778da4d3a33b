//! A planar serial arm of N revolute joints (the FDI example's two-link arm, the redundant
//! three-link arm of the optimal-design section). Joint angle θ_i is link i relative to link
//! i−1 (θ_1 to the x axis); gravity g acts along −y of the plane (g = 0: a horizontal plane).
//! Link i has mass m_i, length l_i, its centre of mass at lc_i along the link and inertia I_i
//! about it; joint i has viscous friction b_i.
//!
//!   M(θ) θ̈ + c(θ, θ̇) + G(θ) + B θ̇ = τ
//!
//! Inverse dynamics by the recursive Newton-Euler algorithm in the plane (O(N)): accelerations
//! outward from a base accelerating upward at g (which is gravity), forces and moments inward.
//! M is the inverse dynamics of unit accelerations with θ̇ = 0 and g = 0, column by column; the
//! bias c + G + B θ̇ that of θ̈ = 0.

use crate::{range, row, solve_spd, ParameterRow};
use nalgebra::{SMatrix, SVector, Vector2};
use serde::{Deserialize, Serialize};

/// The description of the `uniform_links` parameter of every FMU that holds a planar arm.
pub const UNIFORM_LINKS: &str = "Links are uniform rods: lc_i = l_i/2, I_i = m_i l_i^2/12";

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanarArm<const N: usize> {
    /// Link masses [kg].
    pub m: SVector<f64, N>,
    /// Link lengths [m].
    pub l: SVector<f64, N>,
    /// Distance of each link's centre of mass from its joint [m].
    pub lc: SVector<f64, N>,
    /// Inertia of each link about its centre of mass [kg·m²].
    pub inertia: SVector<f64, N>,
    /// Viscous joint friction [N·m·s/rad].
    pub friction: SVector<f64, N>,
    /// Gravity along −y of the plane [m/s²].
    pub g: f64,
}

impl<const N: usize> Default for PlanarArm<N> {
    fn default() -> Self {
        PlanarArm::uniform(Self::DEFAULT_MASSES, Self::DEFAULT_LENGTHS)
    }
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The vector a rotation rate ω turns r into: ω × r in the plane.
fn perp(r: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-r.y, r.x)
}

/// The Newton–Euler recursion's values at one motion: the links' vectors to their centres of
/// mass and to the next joints, their absolute rates and accelerations, and the force each
/// link takes from the one before.
struct Recursion<const N: usize> {
    rc: [Vector2<f64>; N],
    rl: [Vector2<f64>; N],
    omega: [f64; N],
    alpha: [f64; N],
    force: [Vector2<f64>; N],
}

/// The force link i passes on: what the next link takes from it (none beyond the last).
fn passed<const N: usize>(force: &[Vector2<f64>; N], i: usize) -> Vector2<f64> {
    force.get(i + 1).copied().unwrap_or_else(Vector2::zeros)
}

impl<const N: usize> PlanarArm<N> {
    /// Defaults: for two links the FDI example's arm (25 kg × 1 m, 15 kg × 0.8 m, as
    /// `rigid_two_link`); for three, 0.8 m each (the design section's Σl = 2.4 m) of 20, 15 and
    /// 10 kg. The report gives no masses.
    const DEFAULT_MASSES: [f64; N] = default_row(&[25.0, 15.0], &[20.0, 15.0, 10.0], 10.0);
    const DEFAULT_LENGTHS: [f64; N] = default_row(&[1.0, 0.8], &[0.8, 0.8, 0.8], 0.8);

    /// Uniform rods: centre of mass at mid-length, inertia m l² / 12; no friction, no gravity.
    pub fn uniform(m: [f64; N], l: [f64; N]) -> Self {
        let (m, l) = (SVector::from(m), SVector::from(l));
        PlanarArm { m, l, lc: l * 0.5, inertia: m.component_mul(&l.component_mul(&l)) / 12.0, friction: SVector::zeros(), g: 0.0 }
    }

    /// Make links uniform rods of their current mass and length.
    pub fn make_uniform(&mut self) {
        self.lc = self.l * 0.5;
        self.inertia = self.m.component_mul(&self.l.component_mul(&self.l)) / 12.0;
    }

    /// The arm a model uses: this one, made uniform rods when `uniform` (the FMUs'
    /// `uniform_links` parameter, [`UNIFORM_LINKS`]).
    pub fn in_use(&self, uniform: bool) -> Self {
        let mut arm = *self;
        if uniform {
            arm.make_uniform();
        }
        arm
    }

    pub fn check(&self) -> Result<(), String> {
        for i in 0..N {
            let n = i + 1;
            if !(self.m[i] > 0.0 && self.l[i] > 0.0) {
                return Err(format!("link {n}: mass {} kg and length {} m must be positive", self.m[i], self.l[i]));
            }
            if !(self.inertia[i] >= 0.0 && self.lc[i].is_finite()) {
                return Err(format!("link {n}: inertia {} kg.m2 must not be negative", self.inertia[i]));
            }
        }
        Ok(())
    }

    /// Absolute link angles φ_i = θ_1 + … + θ_i.
    fn absolute(q: &SVector<f64, N>) -> SVector<f64, N> {
        let mut phi = SVector::zeros();
        let mut sum = 0.0;
        for i in 0..N {
            sum += q[i];
            phi[i] = sum;
        }
        phi
    }

    /// Unit vectors along the links, at the absolute angles: the arm's trigonometry at θ, what
    /// M and the bias share.
    pub fn frames(q: &SVector<f64, N>) -> [Vector2<f64>; N] {
        let phi = Self::absolute(q);
        std::array::from_fn(|i| Vector2::new(phi[i].cos(), phi[i].sin()))
    }

    /// Joint torques for the motion (θ, θ̇, θ̈), with gravity `g` and friction if `friction`.
    fn inverse(&self, q: &SVector<f64, N>, v: &SVector<f64, N>, a: &SVector<f64, N>, g: f64, friction: bool) -> SVector<f64, N> {
        self.newton_euler(&Self::frames(q), v, a, g, friction)
    }

    /// The recursion of [`Self::inverse`] on link frames `e` already computed.
    fn newton_euler(&self, e: &[Vector2<f64>; N], v: &SVector<f64, N>, a: &SVector<f64, N>, g: f64, friction: bool) -> SVector<f64, N> {
        let (mut omega, mut alpha) = (0.0, 0.0);
        let mut a_joint = Vector2::new(0.0, g);
        let mut a_com = [Vector2::zeros(); N];
        let mut alphas = [0.0; N];
        let mut rc = [Vector2::zeros(); N];
        let mut rl = [Vector2::zeros(); N];
        for i in 0..N {
            omega += v[i];
            alpha += a[i];
            (rc[i], rl[i]) = (e[i] * self.lc[i], e[i] * self.l[i]);
            a_com[i] = a_joint + perp(rc[i]) * alpha - rc[i] * (omega * omega);
            a_joint += perp(rl[i]) * alpha - rl[i] * (omega * omega);
            alphas[i] = alpha;
        }
        let (mut f_next, mut n_next) = (Vector2::zeros(), 0.0);
        let mut tau = SVector::zeros();
        for i in (0..N).rev() {
            let f = a_com[i] * self.m[i] + f_next;
            let n = n_next + self.inertia[i] * alphas[i] + cross(rc[i], f) + cross(rl[i] - rc[i], f_next);
            tau[i] = n + if friction { self.friction[i] * v[i] } else { 0.0 };
            (f_next, n_next) = (f, n);
        }
        tau
    }

    /// The derivatives of the inverse dynamics τ = M(θ) w + bias(θ, θ̇) (gravity and friction
    /// included) on link frames `e`: (∂τ/∂θ, ∂τ/∂θ̇), by the Newton–Euler recursion's tangents,
    /// one pass per joint angle and rate. Turning joint j turns every link i ≥ j,
    /// δe_i = perp(e_i) δθ_j, and its rate spins them, δω_i = δθ̇_j. What a pass takes from a
    /// link it turns or spins does not depend on j, so it is taken once per link: the passes are
    /// then sums, in the order of the plain tangent recursion (the test keeps that as the check,
    /// equal to it bit for bit).
    pub fn torque_jacobians_on(
        &self,
        e: &[Vector2<f64>; N],
        v: &SVector<f64, N>,
        w: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let Recursion { rc, rl, omega, alpha, force } = self.recursion(e, v, w);
        // Per link i: its vector from centre of mass to the next joint; a turn's terms
        // (δr = perp(r): the centre's acceleration, the next joint's, the moments of the
        // forces it holds); a spin's (δ(ω²) r = 2ω r).
        let beyond: [Vector2<f64>; N] = std::array::from_fn(|i| rl[i] - rc[i]);
        let turn_alpha: [Vector2<f64>; N] = std::array::from_fn(|i| perp(perp(rc[i])) * alpha[i]);
        let turn_omega: [Vector2<f64>; N] = std::array::from_fn(|i| perp(rc[i]) * (omega[i] * omega[i]));
        let turn_joint: [Vector2<f64>; N] = std::array::from_fn(|i| perp(perp(rl[i])) * alpha[i] - perp(rl[i]) * (omega[i] * omega[i]));
        let turn_moment: [(f64, f64); N] =
            std::array::from_fn(|i| (cross(perp(rc[i]), force[i]), cross(perp(rl[i]) - perp(rc[i]), passed(&force, i))));
        let spin_com: [Vector2<f64>; N] = std::array::from_fn(|i| rc[i] * (2.0 * omega[i]));
        let spin_joint: [Vector2<f64>; N] = std::array::from_fn(|i| rl[i] * (2.0 * omega[i]));
        let mut d_com = [Vector2::zeros(); N];
        let (mut by_angle, mut by_rate) = (SMatrix::<f64, N, N>::zeros(), SMatrix::<f64, N, N>::zeros());
        for j in 0..N {
            // Joint j's angle: outward from link j, then inward over every link.
            let mut d_joint = Vector2::zeros();
            for i in j..N {
                d_com[i] = d_joint + turn_alpha[i] - turn_omega[i];
                d_joint += turn_joint[i];
            }
            let (mut d_next, mut d_n) = (Vector2::zeros(), 0.0);
            for i in (0..N).rev() {
                if i >= j {
                    let d_f = d_com[i] * self.m[i] + d_next;
                    d_n += turn_moment[i].0 + cross(rc[i], d_f) + turn_moment[i].1 + cross(beyond[i], d_next);
                    d_next = d_f;
                } else {
                    d_n += cross(rc[i], d_next) + cross(beyond[i], d_next);
                }
                by_angle[(i, j)] = d_n;
            }
            // Joint j's rate.
            let mut d_joint = Vector2::zeros();
            for i in j..N {
                d_com[i] = d_joint - spin_com[i];
                d_joint -= spin_joint[i];
            }
            let (mut d_next, mut d_n) = (Vector2::zeros(), 0.0);
            for i in (0..N).rev() {
                if i >= j {
                    let d_f = d_com[i] * self.m[i] + d_next;
                    d_n += cross(rc[i], d_f) + cross(beyond[i], d_next);
                    d_next = d_f;
                } else {
                    d_n += cross(rc[i], d_next) + cross(beyond[i], d_next);
                }
                by_rate[(i, j)] = if i == j { d_n + self.friction[i] } else { d_n };
            }
        }
        (by_angle, by_rate)
    }

    /// The Newton–Euler recursion's values at (e, θ̇, w) that its tangents need.
    fn recursion(&self, e: &[Vector2<f64>; N], v: &SVector<f64, N>, w: &SVector<f64, N>) -> Recursion<N> {
        let (rc, rl): ([Vector2<f64>; N], [Vector2<f64>; N]) =
            (std::array::from_fn(|i| e[i] * self.lc[i]), std::array::from_fn(|i| e[i] * self.l[i]));
        let (mut omega, mut alpha, mut a_com) = ([0.0; N], [0.0; N], [Vector2::zeros(); N]);
        let (mut om, mut al, mut a_joint) = (0.0, 0.0, Vector2::new(0.0, self.g));
        for i in 0..N {
            (om, al) = (om + v[i], al + w[i]);
            (omega[i], alpha[i]) = (om, al);
            a_com[i] = a_joint + perp(rc[i]) * al - rc[i] * (om * om);
            a_joint += perp(rl[i]) * al - rl[i] * (om * om);
        }
        // The force link i takes from link i − 1.
        let (mut force, mut next) = ([Vector2::zeros(); N], Vector2::zeros());
        for i in (0..N).rev() {
            force[i] = a_com[i] * self.m[i] + next;
            next = force[i];
        }
        Recursion { rc, rl, omega, alpha, force }
    }

    /// The inverse dynamics τ(θ, θ̇, θ̈) with gravity and friction.
    pub fn torque(&self, q: &SVector<f64, N>, v: &SVector<f64, N>, a: &SVector<f64, N>) -> SVector<f64, N> {
        self.inverse(q, v, a, self.g, true)
    }

    /// The torque along a path θ(s) as a function of the path speed and acceleration:
    /// with θ' = dθ/ds and θ'' = d²θ/ds², the motion θ̇ = θ' ṡ, θ̈ = θ' s̈ + θ'' ṡ² needs
    ///
    ///   τ = a s̈ + b ṡ² + c,   a = M θ',  b = M θ'' + c(θ, θ'),  c = G(θ)
    ///
    /// (velocity terms are quadratic in θ̇). Friction is left out: B θ' ṡ is not of this form.
    /// Returns (a, b, c); one set of link frames serves the three recursions.
    pub fn path_terms(&self, q: &SVector<f64, N>, dq: &SVector<f64, N>, ddq: &SVector<f64, N>) -> [SVector<f64, N>; 3] {
        let e = Self::frames(q);
        let zero = SVector::zeros();
        [
            self.newton_euler(&e, &zero, dq, 0.0, false),
            self.newton_euler(&e, dq, ddq, 0.0, false),
            self.newton_euler(&e, &zero, &zero, self.g, false),
        ]
    }

    /// M on link frames `e`, from the links' Jacobians: joint i turns link k ≥ i about joint
    /// i, so with r_ik the vector from joint i to link k's centre of mass
    ///
    ///   M_ij = Σ_{k ≥ max(i, j)} (I_k + m_k r_ik · r_jk)
    ///
    /// (the composite-body sum; O(N³) flops but no recursion per column: for N ≤ 3 a third of
    /// the N Newton–Euler passes it replaces, which the tests keep as the check).
    pub fn mass_on(&self, e: &[Vector2<f64>; N]) -> SMatrix<f64, N, N> {
        // Joint positions p_i and centres of mass c_k in the base frame.
        let mut joints = [Vector2::zeros(); N];
        let mut centres = [Vector2::zeros(); N];
        let mut p = Vector2::zeros();
        for k in 0..N {
            joints[k] = p;
            centres[k] = p + e[k] * self.lc[k];
            p += e[k] * self.l[k];
        }
        let mut m = SMatrix::<f64, N, N>::zeros();
        for i in 0..N {
            for j in i..N {
                let mut sum = 0.0;
                for k in j..N {
                    sum += self.inertia[k] + self.m[k] * (centres[k] - joints[i]).dot(&(centres[k] - joints[j]));
                }
                (m[(i, j)], m[(j, i)]) = (sum, sum);
            }
        }
        m
    }

    /// The mass matrix M(θ).
    pub fn mass(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.mass_on(&Self::frames(q))
    }

    /// Velocity terms c(θ, θ̇) plus gravity G(θ) plus friction B θ̇.
    pub fn bias(&self, q: &SVector<f64, N>, v: &SVector<f64, N>) -> SVector<f64, N> {
        self.inverse(q, v, &SVector::zeros(), self.g, true)
    }

    /// M(θ) and the bias at (θ, θ̇) on one set of link frames (N sines and cosines, not the
    /// N² + N of `mass` and `bias` apart): what a filter or a controller needs per evaluation.
    pub fn mass_and_bias(&self, q: &SVector<f64, N>, v: &SVector<f64, N>) -> (SMatrix<f64, N, N>, SVector<f64, N>) {
        let e = Self::frames(q);
        (self.mass_on(&e), self.bias_on(&e, v))
    }

    /// The bias on link frames `e` already computed.
    pub fn bias_on(&self, e: &[Vector2<f64>; N], v: &SVector<f64, N>) -> SVector<f64, N> {
        self.newton_euler(e, v, &SVector::zeros(), self.g, true)
    }

    /// θ̈ for torques τ (NaN where M is not positive definite).
    pub fn acceleration(&self, q: &SVector<f64, N>, v: &SVector<f64, N>, tau: &SVector<f64, N>) -> SVector<f64, N> {
        let (mass, bias) = self.mass_and_bias(q, v);
        solve_spd(mass, tau - bias)
    }

    /// The end of the last link in the plane [m].
    pub fn tip(&self, q: &SVector<f64, N>) -> Vector2<f64> {
        Self::frames(q).iter().zip(self.l.iter()).map(|(e, l)| e * *l).sum()
    }

    /// Kinetic plus potential energy [J].
    pub fn energy(&self, q: &SVector<f64, N>, v: &SVector<f64, N>) -> f64 {
        let phi = Self::absolute(q);
        let (mut y, mut height) = (0.0, 0.0);
        for i in 0..N {
            height += self.m[i] * (y + self.lc[i] * phi[i].sin());
            y += self.l[i] * phi[i].sin();
        }
        0.5 * v.dot(&(self.mass(q) * v)) + self.g * height
    }

    /// The parameters as rows (`m_i`, `l_i`, `lc_i`, `I_i`, `b_i`, `g`) for the FMUs that
    /// hold a planar arm.
    pub fn parameters() -> Vec<ParameterRow<Self>> {
        let d = Self::default();
        let mut rows: Vec<ParameterRow<Self>> = Vec::new();
        for i in 0..N {
            let n = i + 1;
            rows.push(row::<Self>(format!("m_{n}"), d.m[i], "kg", format!("mass of link {n}"), range::MASS, move |a| &mut a.m[i]));
            rows.push(row::<Self>(format!("l_{n}"), d.l[i], "m", format!("length of link {n}"), range::LENGTH, move |a| &mut a.l[i]));
            rows.push(row::<Self>(
                format!("lc_{n}"),
                d.lc[i],
                "m",
                format!("centre of mass of link {n} from its joint (ignored for uniform links)"),
                range::CENTRE_OF_MASS,
                move |a| &mut a.lc[i],
            ));
            rows.push(row::<Self>(
                format!("I_{n}"),
                d.inertia[i],
                "kg.m2",
                format!("inertia of link {n} about its centre of mass (ignored for uniform links)"),
                range::INERTIA,
                move |a| &mut a.inertia[i],
            ));
            rows.push(row::<Self>(
                format!("b_{n}"),
                d.friction[i],
                "",
                format!("viscous friction of joint {n} [N.m.s/rad]"),
                range::FRICTION,
                move |a| &mut a.friction[i],
            ));
        }
        rows.push(row::<Self>(
            "g".into(),
            d.g,
            "m/s2",
            "gravity along -y of the plane of motion (0: horizontal plane)".into(),
            range::GRAVITY,
            |a| &mut a.g,
        ));
        rows
    }
}

/// The first N entries of `two` (N = 2) or `three` (N = 3), else `fill` repeated.
const fn default_row<const N: usize>(two: &[f64; 2], three: &[f64; 3], fill: f64) -> [f64; N] {
    let mut out = [fill; N];
    let mut i = 0;
    while i < N {
        out[i] = match N {
            2 => two[i],
            3 => three[i],
            _ => fill,
        };
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigid_two_link::Arm;
    use nalgebra::{Vector2, Vector3};

    #[test]
    fn two_links_are_the_closed_form_arm_of_the_fdi_example() {
        let closed = Arm { g: 9.81, friction: [0.3, 0.2], ..Arm::default() };
        let recursive = PlanarArm::<2> { g: 9.81, friction: Vector2::new(0.3, 0.2), ..Default::default() };
        for (q, v) in [([0.4, -1.1], [0.7, 1.9]), ([2.0, 0.3], [-1.0, 0.2])] {
            let (q, v) = (Vector2::from(q), Vector2::from(v));
            assert!((recursive.mass(&q) - closed.mass(&q)).norm() < 1e-12, "M at {q:?}");
            assert!((recursive.bias(&q, &v) - closed.bias(&q, &v)).norm() < 1e-12, "bias at {q:?}");
            assert!((recursive.energy(&q, &v) - closed.energy(&q, &v)).abs() < 1e-9);
        }
    }

    #[test]
    fn the_power_balance_holds_for_three_links() {
        // d/dt (T + V) = θ̇ᵀ (τ − B θ̇): check with a central difference along a motion.
        let arm = PlanarArm::<3> { g: 9.81, friction: Vector3::new(0.5, 0.2, 0.1), ..Default::default() };
        let (q, v, a) = (Vector3::new(0.3, -0.7, 1.2), Vector3::new(0.9, -0.4, 1.3), Vector3::new(-0.5, 2.0, 0.7));
        let tau = arm.torque(&q, &v, &a);
        let h = 1e-6;
        let energy = |t: f64| arm.energy(&(q + v * t + a * (0.5 * t * t)), &(v + a * t));
        let power = (energy(h) - energy(-h)) / (2.0 * h);
        let expected = v.dot(&tau) - v.dot(&arm.friction.component_mul(&v));
        assert!((power - expected).abs() < 1e-6 * expected.abs().max(1.0), "{power} vs {expected}");
        assert!((arm.acceleration(&q, &v, &tau) - a).norm() < 1e-10, "forward dynamics inverts the inverse");
    }

    #[test]
    fn path_terms_give_the_torque_of_a_path_motion() {
        let arm = PlanarArm::<3> { g: 9.81, ..Default::default() };
        let (q, dq, ddq) = (Vector3::new(0.3, -0.7, 1.2), Vector3::new(0.9, -0.4, 1.3), Vector3::new(-0.5, 2.0, 0.7));
        let (sd, sdd) = (1.7, -0.6);
        let [a, b, c] = arm.path_terms(&q, &dq, &ddq);
        let tau = arm.torque(&q, &(dq * sd), &(dq * sdd + ddq * (sd * sd)));
        assert!((a * sdd + b * (sd * sd) + c - tau).norm() < 1e-10 * tau.norm());
    }

    #[test]
    fn the_mass_matrix_is_the_inverse_dynamics_of_unit_accelerations() {
        // Column c of M is the torque that θ̈ = e_c needs at rest without gravity: the
        // Newton–Euler recursion, independent of the composite-body sum.
        let arm = PlanarArm::<3> { lc: Vector3::new(0.3, 0.5, 0.2), inertia: Vector3::new(0.9, 0.4, 0.2), ..Default::default() };
        for q in [Vector3::new(0.3, -0.7, 1.2), Vector3::new(-2.0, 2.5, 0.1)] {
            let e = PlanarArm::<3>::frames(&q);
            let m = arm.mass_on(&e);
            for c in 0..3 {
                let column = arm.newton_euler(&e, &Vector3::zeros(), &Vector3::from_fn(|k, _| (k == c) as u8 as f64), 0.0, false);
                assert!((m.column(c) - column).norm() < 1e-12 * m.norm(), "column {c} at {q:?}: {} vs {column}", m.column(c));
            }
        }
    }

    /// Three unequal links under gravity, with friction.
    fn unequal_links() -> PlanarArm<3> {
        PlanarArm::<3> {
            lc: Vector3::new(0.3, 0.5, 0.2),
            inertia: Vector3::new(0.9, 0.4, 0.2),
            friction: Vector3::new(3.0, 1.5, 0.7),
            g: 9.81,
            ..Default::default()
        }
    }

    #[test]
    fn the_torque_jacobians_are_the_inverse_dynamics_differenced() {
        // Three unequal links under gravity with friction; τ = M(θ) w + bias(θ, θ̇) differenced
        // centrally with δ = 1e-5: truncation δ² |τ‴| ≈ 1e-8 and round-off 1e-16 |τ| / δ ≈
        // 1e-9, far below 1e-6 of the largest entry, where a missing term is of its order.
        let arm = unequal_links();
        let (q, v, w) = (Vector3::new(0.4, -1.1, 0.7), Vector3::new(0.7, 1.9, -1.3), Vector3::new(-2.0, 5.0, 1.0));
        let (by_angle, by_rate) = arm.torque_jacobians_on(&PlanarArm::frames(&q), &v, &w);
        let delta = 1e-5;
        for j in 0..3 {
            let e = Vector3::from_fn(|i, _| if i == j { delta } else { 0.0 });
            let d_q = (arm.torque(&(q + e), &v, &w) - arm.torque(&(q - e), &v, &w)) / (2.0 * delta);
            let d_v = (arm.torque(&q, &(v + e), &w) - arm.torque(&q, &(v - e), &w)) / (2.0 * delta);
            assert!((by_angle.column(j) - d_q).amax() < 1e-6 * by_angle.amax(), "dtau/dq_{j}: {} vs {d_q}", by_angle.column(j));
            assert!((by_rate.column(j) - d_v).amax() < 1e-6 * by_rate.amax(), "dtau/dv_{j}: {} vs {d_v}", by_rate.column(j));
        }
    }

    /// The tangent recursion written plainly: joint j's angle turns link i ≥ j (δφ_i = 1), its
    /// rate spins it (δω_i = 1), and the recursion's every term is differentiated.
    fn plain_torque_jacobians<const N: usize>(
        arm: &PlanarArm<N>,
        e: &[Vector2<f64>; N],
        v: &SVector<f64, N>,
        w: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let Recursion { rc, rl, omega, alpha, force } = arm.recursion(e, v, w);
        let tangent = |j: usize, angle: bool| -> SVector<f64, N> {
            let (mut d_rc, mut d_rl, mut d_com) = ([Vector2::zeros(); N], [Vector2::zeros(); N], [Vector2::zeros(); N]);
            let mut d_joint = Vector2::zeros();
            for i in j..N {
                let (d_phi, d_omega) = if angle { (1.0, 0.0) } else { (0.0, 1.0) };
                (d_rc[i], d_rl[i]) = (perp(rc[i]) * d_phi, perp(rl[i]) * d_phi);
                let om = omega[i];
                d_com[i] = d_joint + perp(d_rc[i]) * alpha[i] - d_rc[i] * (om * om) - rc[i] * (2.0 * om * d_omega);
                d_joint += perp(d_rl[i]) * alpha[i] - d_rl[i] * (om * om) - rl[i] * (2.0 * om * d_omega);
            }
            let (mut d_next, mut d_n) = (Vector2::zeros(), 0.0);
            let mut d_tau = SVector::zeros();
            for i in (0..N).rev() {
                let d_f = d_com[i] * arm.m[i] + d_next;
                d_n += cross(d_rc[i], force[i])
                    + cross(rc[i], d_f)
                    + cross(d_rl[i] - d_rc[i], passed(&force, i))
                    + cross(rl[i] - rc[i], d_next);
                d_tau[i] = d_n + if !angle && i == j { arm.friction[i] } else { 0.0 };
                d_next = d_f;
            }
            d_tau
        };
        (SMatrix::from_fn(|i, j| tangent(j, true)[i]), SMatrix::from_fn(|i, j| tangent(j, false)[i]))
    }

    #[test]
    fn the_torque_jacobians_are_the_plain_tangent_recursion_bit_for_bit() {
        // The per-link terms taken once are the plain recursion's own products, summed in its
        // order; only its additions of exact zeros are left out (which can change a zero's
        // sign, hence == rather than bits). Two and three links, with and without gravity
        // and friction, over angles, rates and accelerations of mixed signs and magnitudes.
        fn check<const N: usize>(arm: PlanarArm<N>, k: usize) {
            let x = |c: usize| {
                SVector::<f64, N>::from_fn(|i, _| ((k * 7 + i * 3 + c) as f64 * 0.731).sin() * 10f64.powi((i + c) as i32 % 3 - 1))
            };
            let (q, v, w) = (x(0), x(1), x(2));
            let e = PlanarArm::frames(&q);
            let (plain, fast) = (plain_torque_jacobians(&arm, &e, &v, &w), arm.torque_jacobians_on(&e, &v, &w));
            assert!(plain == fast, "{N} links, case {k}: {plain:?} vs {fast:?}");
            assert!(fast.0.amax() > 0.0 && fast.1.amax() > 0.0);
        }
        let heavy = unequal_links();
        for k in 0..200 {
            check(PlanarArm::<3>::default(), k);
            check(heavy, k);
            check(PlanarArm::<2> { g: 9.81, friction: Vector2::new(2.0, 1.0), ..Default::default() }, k);
        }
    }

    #[test]
    fn the_tip_of_a_straight_arm_is_at_its_length() {
        let arm = PlanarArm::<3>::default();
        let tip = arm.tip(&Vector3::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0));
        assert!((tip - Vector2::new(0.0, 2.4)).norm() < 1e-12);
    }
}
