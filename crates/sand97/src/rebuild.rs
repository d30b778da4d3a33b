//! Appendix A rebuilt from Table 4, and what the printed A-12..A-15 imply about the beam they
//! were computed for.
//!
//! The rebuild: Lagrange's equations A-6..A-9 with the errata (A-2 on first derivatives, A-4's
//! I the area moment w h³/12, A-7 with q̈) for the clamped-free modes of [`crate::modes`]
//! (corrected normalisation m_o ∫ φ_i φ_j = δ_ij), no hub beyond the link itself:
//!
//!   M ẍ + (K_s + K_c θ̇²) x + D_s ẋ = e1 τ,   M = [[m_o L³/3, cᵀ], [c, I]],  c_i = m_o ∫ χ φ_i dχ,
//!   K_s = diag(0, EI ∫ φ_i''²),  D_s = diag(0, 2 ζ ω_i)  (the report's 0.2 % material damping),
//!   K_c,ij = −m_o ∫ (φ_i φ_j + 2 χ g_ij) dχ = −δ_ij + m_o ∫ φ_i' φ_j' (L² − χ²)/2 dχ
//!
//! (g_ij' = −½ φ_i' φ_j', integrated by parts), and EQ 21's mass-normalised form
//! K_lin = M⁻¹ K_s, K_cent = M⁻¹ K_c, D = M⁻¹ D_s, B = M⁻¹ e1.
//!
//! The implied beam: K_lin = M⁻¹ K_s and B = M⁻¹ e1 with K_s diagonal give M (column j of M⁻¹
//! is K_lin[:, j] / k_j, k_j = K_lin[0, j] / B[j]). If the printed q_i multiply shapes
//! ψ_i = c_i φ_i on a link of mass per length s·m_o, then M_00 = s m_o L³/3, M_ii = s c_i² and
//! M_0i = s c_i m_o ∫ χ φ_i. For the printed matrices s = 1.50 and c_i = 0.327 (all three modes;
//! the hub couplings give the same c_i within 1.5 %): the beam of the printed matrices weighs
//! 1.5 × Table 4's, and its q_i are 0.327 × A-11's. The tip deflection of a printed q is
//! therefore 0.327 Σ φ_i(L) q_i, a third of A-11's.

use crate::modes;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

/// EQ 21's matrices for x = [θ, q1, q2, q3].
#[derive(Clone, Debug, PartialEq)]
pub struct BeamMatrices {
    pub k_lin: Matrix4<f64>,
    pub k_cent: Matrix4<f64>,
    pub d: Matrix4<f64>,
    pub b: Vector4<f64>,
}

/// A uniform link: density [kg/m³], Young's modulus [Pa], width, thickness, length [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    pub rho: f64,
    pub e: f64,
    pub w: f64,
    pub h: f64,
    pub l: f64,
}

impl Link {
    /// Table 4's link.
    pub const TABLE_4: Link =
        Link { rho: crate::table4::RHO, e: crate::table4::E, w: crate::table4::W, h: crate::table4::H, l: crate::table4::L };

    /// Mass per length m_o = ρ w h [kg/m].
    pub fn m_o(&self) -> f64 {
        self.rho * self.w * self.h
    }

    /// EI with I = w h³/12 (A-4, errata) [N·m²].
    pub fn ei(&self) -> f64 {
        self.e * self.w * self.h.powi(3) / 12.0
    }

    /// φ_i and its first two derivatives at χ, A-11-normalised (mode 1-based).
    fn mode(&self, mode: usize, chi: f64) -> (f64, f64, f64) {
        let bl = modes::beta_l(mode);
        let norm = (self.m_o() * self.l).sqrt() * modes::shape(bl, self.l, self.l).abs() / 2.0;
        let (d1, d2) = modes::shape_derivatives(bl, self.l, chi);
        (modes::shape(bl, self.l, chi) / norm, d1 / norm, d2 / norm)
    }

    fn integral(&self, f: impl Fn(f64) -> f64) -> f64 {
        // The integrands are products of at most two modes up to 7.85 L⁻¹: 48 nodes are exact
        // to round-off.
        modes::gauss_legendre(48, self.l).iter().map(|(x, w)| w * f(*x)).sum()
    }

    /// Hub couplings c_i = m_o ∫ χ φ_i dχ.
    pub fn couplings(&self) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.m_o() * self.integral(|x| x * self.mode(i + 1, x).0))
    }

    /// ω_i² = EI ∫ φ_i''² dχ [1/s²]: the clamped-free (hub held) frequencies squared.
    pub fn modal_stiffness(&self) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.ei() * self.integral(|x| self.mode(i + 1, x).2.powi(2)))
    }

    /// K_c of the flexible coordinates, per θ̇².
    pub fn centrifugal(&self) -> Matrix3<f64> {
        let l2 = self.l * self.l;
        Matrix3::from_fn(|i, j| {
            let delta = if i == j { 1.0 } else { 0.0 };
            -delta + self.m_o() * self.integral(|x| self.mode(i + 1, x).1 * self.mode(j + 1, x).1 * (l2 - x * x) / 2.0)
        })
    }

    /// φ_i(L) [m per unit q_i].
    pub fn tip_values(&self) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.mode(i + 1, self.l).0)
    }

    /// EQ 21's matrices rebuilt from this link, with modal damping ratio `zeta`.
    pub fn rebuild(&self, zeta: f64) -> Result<BeamMatrices, String> {
        if !(self.m_o() > 0.0 && self.ei() > 0.0 && self.l > 0.0 && zeta >= 0.0) {
            return Err(format!("the link needs positive rho, E, w, h, L and zeta >= 0 (got {self:?}, zeta = {zeta})"));
        }
        let (c, k, kc) = (self.couplings(), self.modal_stiffness(), self.centrifugal());
        let mut m = Matrix4::identity();
        m[(0, 0)] = self.m_o() * self.l.powi(3) / 3.0;
        for i in 0..3 {
            m[(0, i + 1)] = c[i];
            m[(i + 1, 0)] = c[i];
        }
        let (mut ks, mut ds, mut kcs) = (Matrix4::zeros(), Matrix4::zeros(), Matrix4::zeros());
        for i in 0..3 {
            ks[(i + 1, i + 1)] = k[i];
            ds[(i + 1, i + 1)] = 2.0 * zeta * k[i].sqrt();
            for j in 0..3 {
                kcs[(i + 1, j + 1)] = kc[(i, j)];
            }
        }
        let inverse = m.try_inverse().ok_or("the rebuilt mass matrix is singular")?;
        Ok(BeamMatrices { k_lin: inverse * ks, k_cent: inverse * kcs, d: inverse * ds, b: inverse.column(0).into_owned() })
    }
}

/// What the matrices K_lin and B say about the beam, for a link of mass per length `m_o` and
/// length `l` with A-11-normalised modes: the mass matrix M, the mass scale s and the mode
/// amplitudes c_i (from the modal masses), see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct Implied {
    pub m: Matrix4<f64>,
    pub mass_scale: f64,
    pub amplitudes: Vector3<f64>,
}

pub fn implied(k_lin: &Matrix4<f64>, b: &Vector4<f64>, link: &Link) -> Result<Implied, String> {
    let mut m_inv = Matrix4::zeros();
    m_inv.set_column(0, b);
    for j in 1..4 {
        if b[j] == 0.0 || k_lin[(0, j)] == 0.0 {
            return Err(format!("K_lin[1, {}] and B[{}] must be non-zero to recover the mass matrix", j + 1, j + 1));
        }
        m_inv.set_column(j, &(k_lin.column(j) / (k_lin[(0, j)] / b[j])));
    }
    let m = ((m_inv + m_inv.transpose()) * 0.5).try_inverse().ok_or("K_lin and B imply a singular mass matrix")?;
    let mass_scale = m[(0, 0)] / (link.m_o() * link.l.powi(3) / 3.0);
    if !(mass_scale > 0.0) || (1..4).any(|i| !(m[(i, i)] > 0.0)) {
        return Err(format!("K_lin and B imply a mass matrix with a non-positive diagonal: {m}"));
    }
    let amplitudes = Vector3::from_fn(|i, _| (m[(i + 1, i + 1)] / mass_scale).sqrt());
    Ok(Implied { m, mass_scale, amplitudes })
}

/// An entry of EQ 21's K_lin (row, column; 0-based) or B (row) for [`implied_range`].
#[derive(Clone, Copy, Debug)]
pub enum Entry {
    KLin(usize, usize),
    B(usize),
}

/// The range one entry may take, the other entries as in `k_lin` and `b`, over which the
/// matrices still imply a mass matrix with a positive diagonal ([`implied`], which the tip's
/// normalisation needs): the distance to where that first fails each way, halved (a mass
/// matrix near singular gives mode amplitudes of any size), kept to three significant digits
/// and capped at ±`cap`. The printed matrices are rounded near that edge: K_lin[1, 2] may
/// rise by only 0.1 % before the implied modal mass of mode 1 turns negative.
pub fn implied_range(k_lin: &Matrix4<f64>, b: &Vector4<f64>, entry: Entry, cap: f64) -> (f64, f64) {
    let link = Link::TABLE_4;
    let start = match entry {
        Entry::KLin(i, j) => k_lin[(i, j)],
        Entry::B(i) => b[i],
    };
    let valid = |x: f64| {
        let (mut k, mut b) = (*k_lin, *b);
        match entry {
            Entry::KLin(i, j) => k[(i, j)] = x,
            Entry::B(i) => b[i] = x,
        }
        implied(&k, &b, &link).is_ok()
    };
    let end = |sign: f64| {
        let reach = (sign * cap - start).abs();
        // Outward in 10 % steps from a hundred-thousandth of the value to the first failure,
        // then bisected.
        let (mut good, mut d) = (0.0, start.abs().max(1.0) * 1e-5);
        while d < reach && valid(start + sign * d) {
            (good, d) = (d, d * 1.1);
        }
        if d >= reach && valid(start + sign * reach) {
            return sign * cap;
        }
        let mut bad = d.min(reach);
        for _ in 0..60 {
            let mid = 0.5 * (good + bad);
            if valid(start + sign * mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        let half = 0.5 * good;
        let digits = 10f64.powf(half.log10().floor() - 2.0);
        start + sign * (half / digits).floor() * digits
    };
    (end(-1.0), end(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::appendix_a;

    #[test]
    fn an_entry_s_range_keeps_the_implied_mass_matrix_and_its_edge_does_not() {
        let (k, b) = printed();
        for entry in [Entry::KLin(0, 1), Entry::KLin(1, 1), Entry::KLin(2, 3), Entry::B(0), Entry::B(3)] {
            let (lo, hi) = implied_range(&k, &b, entry, 1e7);
            let start = match entry {
                Entry::KLin(i, j) => k[(i, j)],
                Entry::B(i) => b[i],
            };
            assert!(lo < start && start < hi, "{entry:?}: [{lo}, {hi}] around {start}");
            let at = |x: f64| {
                let (mut k, mut b) = (k, b);
                match entry {
                    Entry::KLin(i, j) => k[(i, j)] = x,
                    Entry::B(i) => b[i] = x,
                }
                implied(&k, &b, &Link::TABLE_4).is_ok()
            };
            assert!(at(lo) && at(hi), "{entry:?}: the ends hold");
            // Twice as far out as an end that is not the cap fails (the range is the halved
            // distance to the edge, rounded down).
            for end in [lo, hi] {
                if end.abs() < 1e7 {
                    assert!(!at(start + 2.2 * (end - start)), "{entry:?}: beyond {end}");
                }
            }
        }
        // A zero entry of the rigid mode's column does not enter the mass matrix: the cap.
        assert_eq!(implied_range(&k, &b, Entry::KLin(0, 0), 1e7), (-1e7, 1e7));
    }

    fn printed() -> (Matrix4<f64>, Vector4<f64>) {
        (Matrix4::from_fn(|i, j| appendix_a::K_LIN[i][j]), Vector4::from_column_slice(&appendix_a::B))
    }

    #[test]
    fn the_printed_matrices_are_of_a_beam_one_and_a_half_times_as_heavy() {
        let (k, b) = printed();
        let link = Link::TABLE_4;
        let implied = implied(&k, &b, &link).unwrap();
        assert!((implied.mass_scale - 1.502).abs() < 0.005, "{}", implied.mass_scale);
        // Both ways of reading c_i agree: the modal masses and the hub couplings.
        let couplings = link.couplings();
        for i in 0..3 {
            let from_coupling = implied.m[(0, i + 1)] / (implied.mass_scale * couplings[i]);
            assert!((implied.amplitudes[i] - 0.327).abs() < 0.003, "mode {}: {}", i + 1, implied.amplitudes[i]);
            assert!((from_coupling / implied.amplitudes[i] - 1.0).abs() < 0.03, "mode {}: {from_coupling}", i + 1);
        }
    }

    #[test]
    fn a_rebuilt_beam_implies_itself() {
        let link = Link::TABLE_4;
        let m = link.rebuild(0.002).unwrap();
        let implied = implied(&m.k_lin, &m.b, &link).unwrap();
        assert!((implied.mass_scale - 1.0).abs() < 1e-9);
        assert!((implied.amplitudes - Vector3::repeat(1.0)).amax() < 1e-9);
    }

    #[test]
    fn the_rebuild_has_the_clamped_free_frequencies_and_southwells_coefficient() {
        let link = Link::TABLE_4;
        let k = link.modal_stiffness();
        let scale = (link.ei() / (link.m_o() * link.l.powi(4))).sqrt();
        for i in 0..3 {
            let exact = modes::beta_l(i + 1).powi(2) * scale;
            assert!((k[i].sqrt() / exact - 1.0).abs() < 1e-9, "mode {}", i + 1);
        }
        // The stiffening of the first mode by rotation, K_c,11 + 1, is Southwell's coefficient
        // 1.1933 of a uniform cantilever (the −1 is the in-plane softening).
        assert!((link.centrifugal()[(0, 0)] + 1.0 - 1.1933).abs() < 2e-4, "{}", link.centrifugal()[(0, 0)]);
    }
}
