//! Choosing controller parameters as the report does (Examples 2 and 3): minimise a cost
//! computed from repeated co-simulations. The instances are reset (fmi2Reset / fmi3Reset)
//! between runs, not reloaded; the search is Nelder-Mead (argmin), derivative-free, with the
//! parameters clamped to their bounds.
//!
//! Built-in costs, integrated by the trapezoid rule over recorded rows in [t0, tf]:
//! - EQ 22: α ∫ (θ_ref − θ)² dt + β ∫ q1² dt (α = β = 1 in the report);
//! - EQ 24: Σ_i ∫ (q_i)² dt.

use crate::algorithm::{Settings, Simulation};
use crate::observer::MemoryObserver;
use crate::system::System;
use crate::Error;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use std::cell::RefCell;

/// One tuned parameter: `instance.variable` in [lower, upper], starting at `start`.
#[derive(Clone, Debug)]
pub struct Parameter {
    pub instance: String,
    pub variable: String,
    pub lower: f64,
    pub upper: f64,
    pub start: f64,
}

impl Parameter {
    /// Parse `instance.variable=start:lower:upper`.
    pub fn parse(text: &str) -> Result<Parameter, String> {
        let (name, range) = text.split_once('=').ok_or("expected instance.variable=start:lower:upper")?;
        let (instance, variable) = name.split_once('.').ok_or("expected instance.variable=start:lower:upper")?;
        let numbers: Vec<f64> = range.split(':').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|e| format!("{range}: {e}"))?;
        let [start, lower, upper] = numbers[..] else {
            return Err(format!("{range}: expected start:lower:upper"));
        };
        if !(lower <= start && start <= upper) {
            return Err(format!("{name}: start {start} is outside [{lower}, {upper}]"));
        }
        Ok(Parameter { instance: instance.into(), variable: variable.into(), lower, upper, start })
    }
}

/// A cost of a recorded run.
#[derive(Clone, Debug)]
pub enum Cost {
    /// EQ 22 on (reference, angle, mode) columns, weights α and β.
    Eq22 { reference: String, angle: String, mode: String, alpha: f64, beta: f64, t0: f64, tf: f64 },
    /// EQ 24 on the listed modal-coordinate columns.
    Eq24 { modes: Vec<String>, t0: f64, tf: f64 },
}

impl Cost {
    /// The columns the cost reads.
    pub fn columns(&self) -> Vec<String> {
        match self {
            Cost::Eq22 { reference, angle, mode, .. } => vec![reference.clone(), angle.clone(), mode.clone()],
            Cost::Eq24 { modes, .. } => modes.clone(),
        }
    }

    /// The cost of a run recorded with `columns()` as its columns.
    pub fn evaluate(&self, record: &MemoryObserver) -> f64 {
        let (t0, tf) = match self {
            Cost::Eq22 { t0, tf, .. } | Cost::Eq24 { t0, tf, .. } => (*t0, *tf),
        };
        let integrate = |f: &dyn Fn(&[f64]) -> f64| -> f64 {
            let mut total = 0.0;
            for k in 1..record.time.len() {
                let (a, b) = (record.time[k - 1], record.time[k]);
                if a >= t0 - 1e-12 && b <= tf + 1e-12 {
                    total += 0.5 * (b - a) * (f(&record.rows[k - 1]) + f(&record.rows[k]));
                }
            }
            total
        };
        match self {
            Cost::Eq22 { alpha, beta, .. } => alpha * integrate(&|r| (r[0] - r[1]).powi(2)) + beta * integrate(&|r| r[2] * r[2]),
            Cost::Eq24 { .. } => integrate(&|r| r.iter().map(|q| q * q).sum()),
        }
    }
}

/// The result of a search.
#[derive(Clone, Debug)]
pub struct Tuned {
    pub start_cost: f64,
    pub cost: f64,
    pub values: Vec<f64>,
    pub evaluations: usize,
}

/// Cost of a failed run (an FMU error, an unstable design): worse than any finished one.
const FAILED: f64 = 1e12;

struct Problem<'a> {
    system: &'a System,
    simulation: RefCell<Simulation>,
    parameters: &'a [Parameter],
    cost: &'a Cost,
    evaluations: RefCell<usize>,
}

impl Problem<'_> {
    fn clamp(&self, values: &[f64]) -> Vec<f64> {
        values.iter().zip(self.parameters).map(|(v, p)| v.clamp(p.lower, p.upper)).collect()
    }

    fn run(&self, values: &[f64]) -> Result<f64, Error> {
        *self.evaluations.borrow_mut() += 1;
        let mut sim = self.simulation.borrow_mut();
        sim.reset(self.system)?;
        for (p, v) in self.parameters.iter().zip(self.clamp(values)) {
            sim.set(&p.instance, &p.variable, v)?;
        }
        let mut record = MemoryObserver::default();
        sim.run(&mut record, |_, _| {})?;
        let cost = self.cost.evaluate(&record);
        Ok(if cost.is_finite() { cost } else { FAILED })
    }
}

/// What argmin owns: a borrow, so that the problem (and its simulation) stays ours.
struct Borrowed<'a, 'b>(&'a Problem<'b>);

impl CostFunction for Borrowed<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, values: &Self::Param) -> Result<f64, argmin::core::Error> {
        Ok(self.0.run(values).unwrap_or(FAILED))
    }
}

/// Minimise `cost` over `parameters` with at most `max_evaluations` runs of `system`.
pub fn tune(system: &System, settings: &Settings, parameters: &[Parameter], cost: &Cost, max_evaluations: usize) -> Result<Tuned, Error> {
    if parameters.is_empty() {
        return Err(Error::Config("tune: no parameters to tune".into()));
    }
    let mut quiet = settings.clone();
    quiet.echo_log = false;
    let simulation = Simulation::new(system, &quiet, Some(&cost.columns()), None)?;
    let problem = Problem { system, simulation: RefCell::new(simulation), parameters, cost, evaluations: RefCell::new(0) };
    let start: Vec<f64> = parameters.iter().map(|p| p.start).collect();
    let start_cost = problem.run(&start)?;
    // Initial simplex: the start and one vertex per parameter, 10 % of its range away.
    let mut simplex = vec![start.clone()];
    for (i, p) in parameters.iter().enumerate() {
        let mut v = start.clone();
        let delta = 0.1 * (p.upper - p.lower);
        v[i] = if p.start + delta <= p.upper { p.start + delta } else { p.start - delta };
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-10)
        .map_err(|e| Error::Config(format!("tune: {e}")))?;
    let iterations = max_evaluations as u64 / 2;
    let result = Executor::new(Borrowed(&problem), solver)
        .configure(|state| state.max_iters(iterations))
        .run()
        .map_err(|e| Error::Config(format!("tune: {e}")))?;
    let best = result.state().get_best_param().cloned().unwrap_or(start);
    let values = problem.clamp(&best);
    let cost = problem.run(&values)?;
    let evaluations = *problem.evaluations.borrow();
    Ok(Tuned { start_cost, cost, values, evaluations })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_parse_with_bounds() {
        let p = Parameter::parse("ofsmc.W_11=8:1:50").unwrap();
        assert_eq!((p.instance.as_str(), p.variable.as_str(), p.start, p.lower, p.upper), ("ofsmc", "W_11", 8.0, 1.0, 50.0));
        assert!(Parameter::parse("ofsmc.W_11=80:1:50").unwrap_err().contains("outside"));
        assert!(Parameter::parse("W=1:0:2").is_err());
    }

    #[test]
    fn eq_22_integrates_over_its_window_only() {
        let record = MemoryObserver {
            columns: vec!["r".into(), "x".into(), "q".into()],
            time: vec![0.0, 1.0, 2.0, 3.0],
            rows: vec![vec![1.0, 0.0, 0.0], vec![1.0, 0.5, 1.0], vec![1.0, 1.0, 2.0], vec![1.0, 1.0, 2.0]],
        };
        let cost = Cost::Eq22 { reference: "r".into(), angle: "x".into(), mode: "q".into(), alpha: 1.0, beta: 2.0, t0: 1.0, tf: 3.0 };
        // (r - x)^2: 0.25, 0, 0 over [1, 3] -> 0.125; q^2: 1, 4, 4 -> 2.5 + 4 = 6.5, times 2.
        assert!((cost.evaluate(&record) - (0.125 + 13.0)).abs() < 1e-12);
        let eq24 = Cost::Eq24 { modes: vec!["q".into()], t0: 0.0, tf: 1.0 };
        assert!((eq24.evaluate(&MemoryObserver { columns: vec!["q".into()], time: vec![0.0, 1.0], rows: vec![vec![1.0], vec![3.0]] }) - 5.0).abs() < 1e-12);
    }
}
