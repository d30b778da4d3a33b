//! Point-to-point joint references, the planner's first capability: from `start_i` at `t_start`
//! to `goal_i` at `t_start + duration` along a step, a cubic (zero end rates) or a quintic
//! (zero end rates and accelerations) profile. Outputs y_r, ẏ_r, ÿ_r per joint, as the OFSMC
//! (EQ 4-9) and computed-torque controllers need. Path planning (dynamic programming, replanning)
//! comes later.

use fmu_abi::{DefaultExperiment, Model, Variable};
use serde::{Deserialize, Serialize};

fmu_abi::enumeration! {
    /// The shape of a point-to-point reference; the values are the polynomial degrees (the
    /// numbers of the first interface, still valid).
    pub enum Profile: "Profile", "Shape of the point-to-point reference" {
        Step = 0 => "step", "jump to the goal at t_start",
        Cubic = 3 => "cubic", "clamped cubic 3u^2 - 2u^3: zero end rates",
        #[default]
        Quintic = 5 => "quintic", "10u^3 - 15u^4 + 6u^5: zero end rates and accelerations",
    }
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Planner {
    pub start: [f64; 2],
    pub goal: [f64; 2],
    pub t_start: f64,
    pub duration: f64,
    pub profile: Profile,
    time: f64,
    pub y_r: [f64; 2],
    pub y_r_dot: [f64; 2],
    pub y_r_ddot: [f64; 2],
}

/// Normalised profile s(τ), ds/dτ, d²s/dτ² for τ in [0, 1].
pub fn profile(kind: Profile, tau: f64) -> (f64, f64, f64) {
    let t = tau.clamp(0.0, 1.0);
    match kind {
        Profile::Cubic if tau < 1.0 => (t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t), 6.0 - 12.0 * t),
        Profile::Quintic if tau < 1.0 => {
            (t.powi(3) * (10.0 - 15.0 * t + 6.0 * t * t), 30.0 * t * t * (1.0 - t).powi(2), 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t))
        }
        _ => (if tau >= 0.0 { 1.0 } else { 0.0 }, 0.0, 0.0),
    }
}

impl Model for Planner {
    const NAME: &'static str = "Planner";
    const DESCRIPTION: &'static str = "Point-to-point joint references: step, cubic or quintic, two joints";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { start_time: 0.0, stop_time: 4.0, step_size: 1e-3 };

    fn variables() -> Vec<Variable<Self>> {
        type V = Variable<Planner>;
        let mut vars = Vec::new();
        for i in 0..2 {
            let n = i + 1;
            vars.push(V::parameter(format!("start_{n}"), 0.0, "", format!("Reference of joint {n} before t_start"), move |m| {
                &mut m.start[i]
            }));
            vars.push(V::parameter(format!("goal_{n}"), 1.0, "", format!("Reference of joint {n} from t_start + duration on"), move |m| {
                &mut m.goal[i]
            }));
        }
        vars.push(V::parameter("t_start", 0.0, "s", "Start of the motion", |m| &mut m.t_start));
        vars.push(V::parameter("duration", 2.0, "s", "Duration of the motion (ignored by the step)", |m| &mut m.duration));
        vars.push(V::enumeration_parameter("profile", Profile::Quintic, "Shape of the reference from start to goal", |m| &mut m.profile));
        for i in 0..2 {
            let n = i + 1;
            vars.push(V::output(format!("y_r_{n}"), "", format!("Reference of joint {n}"), move |m| &mut m.y_r[i]));
            vars.push(V::output(format!("y_r_{n}_dot"), "", format!("Rate of the reference of joint {n}"), move |m| &mut m.y_r_dot[i]));
            vars.push(V::output(format!("y_r_{n}_ddot"), "", format!("Acceleration of the reference of joint {n}"), move |m| {
                &mut m.y_r_ddot[i]
            }));
        }
        vars
    }

    fn initialize(&mut self) -> Result<(), String> {
        if self.profile != Profile::Step && !(self.duration > 0.0) {
            return Err(format!("duration = {} s must be positive for a smooth profile", self.duration));
        }
        Ok(())
    }

    fn set_start_time(&mut self, time: f64) {
        self.time = time;
    }

    fn update_outputs(&mut self) {
        let step = self.profile == Profile::Step;
        let tau = if step { self.time - self.t_start } else { (self.time - self.t_start) / self.duration };
        let (s, ds, dds) = profile(self.profile, tau);
        let rate = if step { 0.0 } else { 1.0 / self.duration };
        for i in 0..2 {
            let span = self.goal[i] - self.start[i];
            self.y_r[i] = self.start[i] + span * s;
            self.y_r_dot[i] = span * ds * rate;
            self.y_r_ddot[i] = span * dds * rate * rate;
        }
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        self.time = time + step;
        Ok(())
    }
}

fmu_abi::export_fmu!(Planner);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_meet_their_boundary_conditions_and_derivatives_are_consistent() {
        for kind in [Profile::Cubic, Profile::Quintic] {
            assert_eq!(profile(kind, 0.0).0, 0.0);
            assert_eq!(profile(kind, 1.0), (1.0, 0.0, 0.0));
            assert!(profile(kind, 0.0).1.abs() < 1e-15);
            let h = 1e-6;
            for tau in [0.1, 0.37, 0.5, 0.9] {
                let (s0, d0, a0) = profile(kind, tau);
                let (s1, d1, _) = profile(kind, tau + h);
                assert!(((s1 - s0) / h - d0).abs() < 1e-4, "kind {kind} tau {tau}");
                assert!(((d1 - d0) / h - a0).abs() < 1e-3, "kind {kind} tau {tau}");
            }
        }
        assert_eq!(profile(Profile::Quintic, 0.0).2, 0.0, "the quintic starts without a jerk in acceleration");
        assert_eq!(profile(Profile::Step, -0.1).0, 0.0);
        assert_eq!(profile(Profile::Step, 0.0).0, 1.0);
    }

    #[test]
    fn planner_slews_both_joints_in_the_given_time() {
        let mut p = Planner { goal: [1.0, -0.5], duration: 2.0, ..Planner::new() };
        p.initialize().unwrap();
        p.do_step(0.0, 1.0).unwrap();
        p.update_outputs();
        assert!((p.y_r[0] - 0.5).abs() < 1e-15 && (p.y_r[1] + 0.25).abs() < 1e-15, "midway");
        assert!((p.y_r_dot[0] - 30.0 / 16.0 / 2.0).abs() < 1e-12, "peak rate 15/8 over the 2 s");
        p.do_step(1.0, 1.5).unwrap();
        p.update_outputs();
        assert_eq!((p.y_r, p.y_r_dot), ([1.0, -0.5], [0.0, 0.0]));
    }
}
