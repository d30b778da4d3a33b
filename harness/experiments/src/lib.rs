//! The report's own measures over harness runs, kept out of the vendor-neutral master.
//!
//! - [`Eq22`]: α ∫ (θ_ref − θ)² dt + β ∫ q1² dt over [t0, tf] (Example 2; α = β = 1 in the report);
//! - [`Eq24`]: Σ_i ∫ q_i² dt over [t0, tf] (Example 3).

use harness::observer::MemoryObserver;
use harness::studies::tune::{integrate, Cost};

/// EQ 22 on (reference, angle, mode) columns, weights α and β.
#[derive(Clone, Debug)]
pub struct Eq22 {
    pub reference: String,
    pub angle: String,
    pub mode: String,
    pub alpha: f64,
    pub beta: f64,
    pub t0: f64,
    pub tf: f64,
}

impl Cost for Eq22 {
    fn columns(&self) -> Vec<String> {
        vec![self.reference.clone(), self.angle.clone(), self.mode.clone()]
    }

    fn evaluate(&self, record: &MemoryObserver) -> f64 {
        self.alpha * integrate(record, self.t0, self.tf, |r| (r[0] - r[1]).powi(2))
            + self.beta * integrate(record, self.t0, self.tf, |r| r[2] * r[2])
    }
}

/// EQ 24 on the listed modal-coordinate columns.
#[derive(Clone, Debug)]
pub struct Eq24 {
    pub modes: Vec<String>,
    pub t0: f64,
    pub tf: f64,
}

impl Cost for Eq24 {
    fn columns(&self) -> Vec<String> {
        self.modes.clone()
    }

    fn evaluate(&self, record: &MemoryObserver) -> f64 {
        integrate(record, self.t0, self.tf, |r| r.iter().map(|q| q * q).sum())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_22_integrates_over_its_window_only() {
        let record = MemoryObserver::from_rows(
            vec!["r".into(), "x".into(), "q".into()],
            vec![0.0, 1.0, 2.0, 3.0],
            &[vec![1.0, 0.0, 0.0], vec![1.0, 0.5, 1.0], vec![1.0, 1.0, 2.0], vec![1.0, 1.0, 2.0]],
        );
        let cost = Eq22 { reference: "r".into(), angle: "x".into(), mode: "q".into(), alpha: 1.0, beta: 2.0, t0: 1.0, tf: 3.0 };
        // (r - x)^2: 0.25, 0, 0 over [1, 3] -> 0.125; q^2: 1, 4, 4 -> 2.5 + 4 = 6.5, times 2.
        assert!((cost.evaluate(&record) - (0.125 + 13.0)).abs() < 1e-12);
        let eq24 = Eq24 { modes: vec!["q".into()], t0: 0.0, tf: 1.0 };
        let one = MemoryObserver::from_rows(vec!["q".into()], vec![0.0, 1.0], &[vec![1.0], vec![3.0]]);
        assert!((eq24.evaluate(&one) - 5.0).abs() < 1e-12);
    }
}
