//! The planar two-link rigid arm of the report's FDI example: joint angles q = [θ1, θ2] (θ2
//! relative to link 1), uniform links with their centres of mass at mid-length, optional gravity
//! in the plane (g = 0: the arm moves in a horizontal plane, as the report's example assumes).
//!
//!   M(q) q̈ + c(q, q̇) + G(q) + D q̇ = τ
//!   M11 = I1 + I2 + m1 lc1² + m2 (l1² + lc2² + 2 l1 lc2 cos θ2),  M12 = I2 + m2 (lc2² + l1 lc2 cos θ2),
//!   M22 = I2 + m2 lc2²,  c = h [−(2 θ̇1 θ̇2 + θ̇2²), θ̇1²] with h = m2 l1 lc2 sin θ2.
//!
//! The report gives no arm data. The defaults are sized like a link pair of the 4-DOF hydraulic
//! test-bed (2100 N·m per joint): link 1 25 kg × 1.0 m, link 2 15 kg × 0.8 m; every value is a
//! parameter.

use crate::{range, row, solve_spd, ParameterRow};
use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// The arm's trigonometry at one q ([`Arm::trig`]): what M and the bias share.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trig {
    s2: f64,
    c2: f64,
    /// cos θ1, cos(θ1 + θ2) and their sines; zero when g = 0 (not needed).
    c1: f64,
    c12: f64,
    s1: f64,
    s12: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Arm {
    /// Link masses [kg].
    pub m: [f64; 2],
    /// Link lengths [m].
    pub l: [f64; 2],
    /// Viscous joint friction [N·m·s/rad].
    pub friction: [f64; 2],
    /// Gravity along −y of the plane [m/s²]; 0 for a horizontal plane.
    pub g: f64,
}

impl Default for Arm {
    fn default() -> Self {
        Arm { m: [25.0, 15.0], l: [1.0, 0.8], friction: [0.0; 2], g: 0.0 }
    }
}

// The small functions are `#[inline]`: the plant, the controller and the filters call them from
// their own crates, where thin LTO left them as calls (0.7 % of the FDI campaign's instructions).
impl Arm {
    /// Centre of mass distance and inertia about it of link i (uniform rod).
    #[inline]
    fn link(&self, i: usize) -> (f64, f64) {
        (0.5 * self.l[i], self.m[i] * self.l[i] * self.l[i] / 12.0)
    }

    pub fn check(&self) -> Result<(), String> {
        for i in 0..2 {
            if !(self.m[i] > 0.0 && self.l[i] > 0.0) {
                return Err(format!("link {}: mass {} kg and length {} m must be positive", i + 1, self.m[i], self.l[i]));
            }
        }
        Ok(())
    }

    #[inline]
    pub fn mass(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        self.mass_at(q[1].cos())
    }

    /// M for cos θ2 = `c2`.
    #[inline]
    fn mass_at(&self, c2: f64) -> Matrix2<f64> {
        let ((lc1, i1), (lc2, i2)) = (self.link(0), self.link(1));
        let (m1, m2, l1) = (self.m[0], self.m[1], self.l[0]);
        let m12 = i2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
        Matrix2::new(i1 + i2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2), m12, m12, i2 + m2 * lc2 * lc2)
    }

    /// Velocity terms c(q, q̇) plus gravity G(q) plus friction D q̇.
    #[inline]
    pub fn bias(&self, q: &Vector2<f64>, v: &Vector2<f64>) -> Vector2<f64> {
        self.bias_on(&self.trig(q), v)
    }

    /// The trigonometry M and the bias need at q: one sine and cosine of θ2, and the
    /// gravity's cosines only where there is gravity. Not inlined: where the caller uses a
    /// sine and its cosine in different blocks (the plant's M and bias), LLVM calls `sin` and
    /// `cos` apart rather than one `sincos`, which costs 0.7 of the two (glibc's are one code,
    /// the same numbers bit for bit).
    #[inline(never)]
    pub fn trig(&self, q: &Vector2<f64>) -> Trig {
        let (s2, c2) = q[1].sin_cos();
        let ((s1, c1), (s12, c12)) = if self.g == 0.0 { ((0.0, 0.0), (0.0, 0.0)) } else { (q[0].sin_cos(), (q[0] + q[1]).sin_cos()) };
        Trig { s2, c2, c1, c12, s1, s12 }
    }

    /// M on the trigonometry `t` of q.
    #[inline]
    pub fn mass_on(&self, t: &Trig) -> Matrix2<f64> {
        self.mass_at(t.c2)
    }

    /// The bias on the trigonometry `t` of q.
    #[inline]
    pub fn bias_on(&self, t: &Trig, v: &Vector2<f64>) -> Vector2<f64> {
        let ((lc1, _), (lc2, _)) = (self.link(0), self.link(1));
        let (m1, m2, l1) = (self.m[0], self.m[1], self.l[0]);
        let h = m2 * l1 * lc2 * t.s2;
        let coriolis = Vector2::new(-h * (2.0 * v[0] * v[1] + v[1] * v[1]), h * v[0] * v[0]);
        let friction = Vector2::new(self.friction[0] * v[0], self.friction[1] * v[1]);
        if self.g == 0.0 {
            return coriolis + friction;
        }
        let (c1, c12) = (t.c1, t.c12);
        let gravity = Vector2::new((m1 * lc1 + m2 * l1) * self.g * c1 + m2 * lc2 * self.g * c12, m2 * lc2 * self.g * c12);
        coriolis + gravity + friction
    }

    /// The derivatives of the inverse dynamics τ = M(q) w + bias(q, q̇) on the trigonometry `t`
    /// of q, for the acceleration `w`: (∂τ/∂q, ∂τ/∂q̇). With h = m2 l1 lc2: ∂M/∂θ2 =
    /// −h sin θ2 [[2, 1], [1, 0]], the Coriolis terms' ∂/∂θ2 are h cos θ2 times theirs over
    /// h sin θ2, and gravity's cosines turn into minus sines.
    #[inline]
    pub fn torque_jacobians_on(&self, t: &Trig, v: &Vector2<f64>, w: &Vector2<f64>) -> (Matrix2<f64>, Matrix2<f64>) {
        let ((lc1, _), (lc2, _)) = (self.link(0), self.link(1));
        let (m1, m2, l1) = (self.m[0], self.m[1], self.l[0]);
        let (h0, hs) = (m2 * l1 * lc2, m2 * l1 * lc2 * t.s2);
        let (k1, k2) = ((m1 * lc1 + m2 * l1) * self.g, m2 * lc2 * self.g);
        // Gravity's: G1 = k1 cos θ1 + k2 cos(θ1 + θ2), G2 = k2 cos(θ1 + θ2).
        let (g12, g1) = (-k2 * t.s12, -k1 * t.s1);
        let d_q = Matrix2::new(
            g1 + g12,
            -hs * (2.0 * w[0] + w[1]) - h0 * t.c2 * (2.0 * v[0] * v[1] + v[1] * v[1]) + g12,
            g12,
            -hs * w[0] + h0 * t.c2 * v[0] * v[0] + g12,
        );
        let d_v = Matrix2::new(-2.0 * hs * v[1] + self.friction[0], -2.0 * hs * (v[0] + v[1]), 2.0 * hs * v[0], self.friction[1]);
        (d_q, d_v)
    }

    /// M(q) and the bias at (q, q̇) on one sine and cosine of θ2.
    #[inline]
    pub fn mass_and_bias(&self, q: &Vector2<f64>, v: &Vector2<f64>) -> (Matrix2<f64>, Vector2<f64>) {
        let t = self.trig(q);
        (self.mass_on(&t), self.bias_on(&t, v))
    }

    /// q̈ for torques τ.
    #[inline]
    pub fn acceleration(&self, q: &Vector2<f64>, v: &Vector2<f64>, tau: &Vector2<f64>) -> Vector2<f64> {
        let (mass, bias) = self.mass_and_bias(q, v);
        solve_spd(mass, tau - bias)
    }

    /// Kinetic plus potential energy (on one [`Self::trig`]; the heights only under gravity).
    pub fn energy(&self, q: &Vector2<f64>, v: &Vector2<f64>) -> f64 {
        let t = self.trig(q);
        let kinetic = 0.5 * v.dot(&(self.mass_on(&t) * v));
        if self.g == 0.0 {
            return kinetic;
        }
        let ((lc1, _), (lc2, _)) = (self.link(0), self.link(1));
        let height = self.m[0] * lc1 * t.s1 + self.m[1] * (self.l[0] * t.s1 + lc2 * t.s12);
        kinetic + self.g * height
    }
}

/// The arm's parameters (`m_i`, `l_i`, `b_i`, `g`) as rows for every FMU that holds an [`Arm`]:
/// the plant and the controllers' and filters' own copies.
pub fn parameters() -> Vec<ParameterRow<Arm>> {
    let mut rows: Vec<ParameterRow<Arm>> = Vec::new();
    let defaults = Arm::default();
    for i in 0..2 {
        let n = i + 1;
        rows.push(row::<Arm>(format!("m_{n}"), defaults.m[i], "kg", format!("mass of link {n} (uniform rod)"), range::MASS, move |a| {
            &mut a.m[i]
        }));
        rows.push(row::<Arm>(format!("l_{n}"), defaults.l[i], "m", format!("length of link {n}"), range::LENGTH, move |a| &mut a.l[i]));
        rows.push(row::<Arm>(
            format!("b_{n}"),
            defaults.friction[i],
            "",
            format!("viscous friction of joint {n} [N.m.s/rad]"),
            range::FRICTION,
            move |a| &mut a.friction[i],
        ));
    }
    rows.push(row::<Arm>(
        "g".into(),
        defaults.g,
        "m/s2",
        "gravity in the plane of motion (0: horizontal plane)".into(),
        range::GRAVITY,
        |a| &mut a.g,
    ));
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_torque_jacobians_are_the_inverse_dynamics_differenced() {
        // τ = M(q) w + bias(q, q̇) differenced centrally with δ = 1e-5: truncation δ² |τ‴| ≈ 1e-8
        // and round-off 1e-16 |τ| / δ ≈ 1e-9 (|τ| ~ 100 N·m), far below 1e-6 of the largest
        // entry; a missing or wrong term is of the order of the entries themselves.
        let arm = Arm { friction: [3.0, 1.5], g: 9.81, ..Arm::default() };
        let (q, v, w) = (Vector2::new(0.4, -1.1), Vector2::new(0.7, 1.9), Vector2::new(-2.0, 5.0));
        let tau = |q: &Vector2<f64>, v: &Vector2<f64>| arm.mass(q) * w + arm.bias(q, v);
        let (d_q, d_v) = arm.torque_jacobians_on(&arm.trig(&q), &v, &w);
        let delta = 1e-5;
        for j in 0..2 {
            let e = Vector2::from_fn(|i, _| if i == j { delta } else { 0.0 });
            let by_q = (tau(&(q + e), &v) - tau(&(q - e), &v)) / (2.0 * delta);
            let by_v = (tau(&q, &(v + e)) - tau(&q, &(v - e))) / (2.0 * delta);
            assert!((d_q.column(j) - by_q).amax() < 1e-6 * d_q.amax(), "dtau/dq_{j}: {} vs {by_q}", d_q.column(j));
            assert!((d_v.column(j) - by_v).amax() < 1e-6 * d_v.amax(), "dtau/dv_{j}: {} vs {by_v}", d_v.column(j));
        }
    }

    #[test]
    fn mass_matrix_is_the_kinetic_energy_of_the_rods() {
        // Kinetic energy by integrating the rods' particle velocities must equal ½ q̇ᵀ M q̇.
        let arm = Arm::default();
        let (q, v): (Vector2<f64>, Vector2<f64>) = (Vector2::new(0.4, -1.1), Vector2::new(0.7, 1.9));
        let n = 2000;
        let mut t = 0.0;
        for i in 0..2 {
            let (mu, l) = (arm.m[i] / arm.l[i], arm.l[i]);
            for k in 0..n {
                let s = (k as f64 + 0.5) * l / n as f64;
                let vel = if i == 0 {
                    Vector2::new(-s * q[0].sin(), s * q[0].cos()) * v[0]
                } else {
                    let a = q[0] + q[1];
                    Vector2::new(-arm.l[0] * q[0].sin(), arm.l[0] * q[0].cos()) * v[0]
                        + Vector2::new(-s * a.sin(), s * a.cos()) * (v[0] + v[1])
                };
                t += 0.5 * mu * vel.norm_squared() * l / n as f64;
            }
        }
        assert!((t - 0.5 * v.dot(&(arm.mass(&q) * v))).abs() < 1e-6 * t);
    }
}
