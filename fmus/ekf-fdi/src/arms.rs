//! The rigid-arm models the filters predict with ([`FilterArm`]): the FDI example's two-link arm
//! and the planar N-link arm, apart from the bank that uses them.

use arm_dynamics::planar::{PlanarArm, UNIFORM_LINKS};
use arm_dynamics::rigid_two_link;
use fmu_abi::Variable;
use nalgebra::{SMatrix, SVector, Vector2};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The rigid-arm model the filters predict with: its equations and its parameters. M and the
/// bias are split from the trigonometry they share, so that evaluations at the same θ (the
/// Jacobian's rate columns, the controller's view of a failed tachometer) take it once.
pub trait FilterArm<const N: usize>: Clone + std::fmt::Debug + Default + Serialize + DeserializeOwned + Send + 'static {
    /// The arm's trigonometry at one θ.
    type Frames: Copy + std::fmt::Debug;
    /// The joint angles the frames depend on, so that angles of the same key share them: all of
    /// θ, or all but θ1 in a horizontal plane (g = 0), where M and the bias do not change when
    /// the whole arm turns.
    fn key(&self, q: &SVector<f64, N>) -> SVector<f64, N>;
    /// The model's parameters, for the FMU `M` holding it.
    fn variables<M: 'static>(arm: fn(&mut M) -> &mut Self) -> Vec<Variable<M>>;
    /// Check the parameters and fix the model in use.
    fn initialize(&mut self) -> Result<(), String>;
    fn frames(&self, q: &SVector<f64, N>) -> Self::Frames;
    /// M(θ) on the frames of θ.
    fn mass(&self, e: &Self::Frames) -> SMatrix<f64, N, N>;
    /// c(θ, θ̇) + G(θ) + B θ̇ on the frames of θ.
    fn bias(&self, e: &Self::Frames, v: &SVector<f64, N>) -> SVector<f64, N>;
    /// (∂τ/∂θ, ∂τ/∂θ̇) of the inverse dynamics τ = M(θ) w + bias(θ, θ̇) on the frames of θ, for
    /// the acceleration w, where the model has them in closed form (else the filters difference).
    fn torque_jacobians(
        &self,
        _e: &Self::Frames,
        _v: &SVector<f64, N>,
        _w: &SVector<f64, N>,
    ) -> Option<(SMatrix<f64, N, N>, SMatrix<f64, N, N>)> {
        None
    }
}

/// The FDI example's two-link arm, its parameters as RigidTwoLink's. The evaluations are
/// `#[inline]`: the bank reaches them through the trait, and as calls they were 7 % of its
/// instructions (callgrind, the FDI campaign).
impl FilterArm<2> for rigid_two_link::Arm {
    type Frames = rigid_two_link::Trig;
    /// Without gravity the trigonometry is θ2's alone.
    #[inline]
    fn key(&self, q: &SVector<f64, 2>) -> SVector<f64, 2> {
        if self.g == 0.0 {
            Vector2::new(0.0, q[1])
        } else {
            *q
        }
    }
    fn variables<M: 'static>(arm: fn(&mut M) -> &mut Self) -> Vec<Variable<M>> {
        Variable::parameters_of(rigid_two_link::parameters(), "Filter model", arm)
    }
    fn initialize(&mut self) -> Result<(), String> {
        self.check()
    }
    #[inline]
    fn frames(&self, q: &SVector<f64, 2>) -> Self::Frames {
        self.trig(q)
    }
    #[inline]
    fn mass(&self, e: &Self::Frames) -> SMatrix<f64, 2, 2> {
        self.mass_on(e)
    }
    #[inline]
    fn bias(&self, e: &Self::Frames, v: &SVector<f64, 2>) -> SVector<f64, 2> {
        self.bias_on(e, v)
    }
    #[inline]
    fn torque_jacobians(
        &self,
        e: &Self::Frames,
        v: &SVector<f64, 2>,
        w: &SVector<f64, 2>,
    ) -> Option<(SMatrix<f64, 2, 2>, SMatrix<f64, 2, 2>)> {
        Some(self.torque_jacobians_on(e, v, w))
    }
}

/// The planar N-link arm with RigidArm<N>'s parameters (`uniform_links` too), so one `.ssv`
/// binds the arm and its filters.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct PlanarModel<const N: usize> {
    pub arm: PlanarArm<N>,
    pub uniform_links: bool,
    /// The arm in use, fixed at initialization.
    model: PlanarArm<N>,
}

// The evaluations `#[inline]`, as the two-link arm's.
impl<const N: usize> FilterArm<N> for PlanarModel<N> {
    type Frames = [Vector2<f64>; N];
    #[inline]
    fn key(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        let mut key = *q;
        if self.model.g == 0.0 {
            key[0] = 0.0;
        }
        key
    }
    fn variables<M: 'static>(arm: fn(&mut M) -> &mut Self) -> Vec<Variable<M>> {
        let mut vars = Variable::parameters_of(PlanarArm::<N>::parameters(), "Filter model", move |m: &mut M| &mut arm(m).arm);
        vars.push(Variable::boolean_parameter("uniform_links", true, UNIFORM_LINKS, move |m| &mut arm(m).uniform_links));
        vars
    }
    fn initialize(&mut self) -> Result<(), String> {
        self.arm.check()?;
        self.model = self.arm.in_use(self.uniform_links);
        Ok(())
    }
    /// The frames of the key's angles: without gravity, link 1 along x.
    fn frames(&self, q: &SVector<f64, N>) -> Self::Frames {
        PlanarArm::frames(&self.key(q))
    }
    #[inline]
    fn mass(&self, e: &Self::Frames) -> SMatrix<f64, N, N> {
        self.model.mass_on(e)
    }
    #[inline]
    fn bias(&self, e: &Self::Frames, v: &SVector<f64, N>) -> SVector<f64, N> {
        self.model.bias_on(e, v)
    }
    #[inline]
    fn torque_jacobians(
        &self,
        e: &Self::Frames,
        v: &SVector<f64, N>,
        w: &SVector<f64, N>,
    ) -> Option<(SMatrix<f64, N, N>, SMatrix<f64, N, N>)> {
        Some(self.model.torque_jacobians_on(e, v, w))
    }
}
