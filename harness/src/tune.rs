//! Choosing parameters by minimising a cost computed from repeated co-simulations. The
//! instances are reset (fmi2Reset / fmi3Reset) between runs, not reloaded; the search is
//! Nelder-Mead (argmin), derivative-free, with the parameters clamped to their bounds. The cost
//! is any function of the recorded columns (the report's EQ 22 and EQ 24 live in the
//! `experiments` crate).

use crate::execution::{Settings, Simulation};
use crate::observer::MemoryObserver;
use crate::system::{ParameterValue, System};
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
        let numbers: Vec<f64> =
            range.split(':').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|e| format!("{range}: {e}"))?;
        let [start, lower, upper] = numbers[..] else {
            return Err(format!("{range}: expected start:lower:upper"));
        };
        if !(lower <= start && start <= upper) {
            return Err(format!("{name}: start {start} is outside [{lower}, {upper}]"));
        }
        Ok(Parameter { instance: instance.into(), variable: variable.into(), lower, upper, start })
    }
}

/// A cost of a recorded run: the columns it reads and how.
pub trait Cost {
    /// The recorded columns the cost reads ("instance.variable").
    fn columns(&self) -> Vec<String>;
    /// The cost of a run recorded with `columns()` as its columns.
    fn evaluate(&self, record: &MemoryObserver) -> f64;
}

/// ∫ f(row) dt over the rows whose interval lies in [t0, tf], by the trapezoid rule.
pub fn integrate(record: &MemoryObserver, t0: f64, tf: f64, f: impl Fn(&[f64]) -> f64) -> f64 {
    let mut total = 0.0;
    for k in 1..record.time.len() {
        let (a, b) = (record.time[k - 1], record.time[k]);
        if a >= t0 - 1e-12 && b <= tf + 1e-12 {
            total += 0.5 * (b - a) * (f(&record.rows[k - 1]) + f(&record.rows[k]));
        }
    }
    total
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
    cost: &'a dyn Cost,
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
            sim.set(&p.instance, &p.variable, &ParameterValue::Real(v))?;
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
pub fn tune(
    system: &System,
    settings: &Settings,
    parameters: &[Parameter],
    cost: &dyn Cost,
    max_evaluations: usize,
) -> Result<Tuned, Error> {
    if parameters.is_empty() {
        return Err(Error::Tune("no parameters to tune".into()));
    }
    let simulation = Simulation::new(system, settings, Some(&cost.columns()), None)?;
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
    let solver = NelderMead::new(simplex).with_sd_tolerance(1e-10).map_err(|e| Error::Tune(e.to_string()))?;
    let iterations = max_evaluations as u64 / 2;
    let result = Executor::new(Borrowed(&problem), solver)
        .configure(|state| state.max_iters(iterations))
        .run()
        .map_err(|e| Error::Tune(e.to_string()))?;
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
    fn the_trapezoid_rule_keeps_to_its_window() {
        let record = MemoryObserver {
            columns: vec!["q".into()],
            time: vec![0.0, 1.0, 2.0, 3.0],
            rows: vec![vec![0.0], vec![1.0], vec![2.0], vec![2.0]],
        };
        // q over [1, 3]: (1 + 2)/2 + (2 + 2)/2 = 3.5; over [0, 1]: 0.5.
        assert!((integrate(&record, 1.0, 3.0, |r| r[0]) - 3.5).abs() < 1e-12);
        assert!((integrate(&record, 0.0, 1.0, |r| r[0]) - 0.5).abs() < 1e-12);
    }
}
