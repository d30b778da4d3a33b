//! Choosing parameters by minimising a cost computed from repeated co-simulations. The
//! instances are reset (fmi2Reset / fmi3Reset) between runs, not reloaded; the search is
//! Nelder-Mead (argmin), derivative-free, with the parameters clamped to their bounds. The cost
//! is any function of the recorded columns (the report's EQ 22 and EQ 24 live in the
//! `experiments` crate).
//!
//! Equality constraints on the run ([`Constraint`]: a recorded column at a time equals a
//! target, as Example 3's joint angles θ_i(T) = goal) are met by an augmented Lagrangian: the
//! search minimises J/J₀ + Σ λ_i r_i + ½ μ Σ r_i², r_i = (value − target)/tolerance, in rounds;
//! after each round λ_i += μ r_i, and μ grows tenfold while the constraints do not shrink to a
//! quarter.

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

/// An equality constraint on a run: the recorded `column` at time `at` equals `target`, met
/// when within `tolerance`.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    pub column: String,
    pub at: f64,
    pub target: f64,
    pub tolerance: f64,
}

impl Constraint {
    /// Parse `instance.variable@time=target`, optionally `~tolerance` after the target (1e-3
    /// by default).
    pub fn parse(text: &str) -> Result<Constraint, String> {
        let form = "expected instance.variable@time=target[~tolerance]";
        let (column, rest) = text.split_once('@').ok_or(form)?;
        let (at, goal) = rest.split_once('=').ok_or(form)?;
        let (target, tolerance) = goal.split_once('~').unwrap_or((goal, "1e-3"));
        let number = |x: &str| x.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or(format!("{x:?} is not a number ({form})"));
        let (at, target, tolerance) = (number(at)?, number(target)?, number(tolerance)?);
        if !(tolerance > 0.0) || !column.contains('.') {
            return Err(format!("{text}: {form}, with a positive tolerance"));
        }
        Ok(Constraint { column: column.to_string(), at, target, tolerance })
    }

    /// The recorded value at the row nearest `at`, less the target.
    fn violation(&self, record: &MemoryObserver) -> f64 {
        let Some(series) = record.series(&self.column) else { return f64::INFINITY };
        let nearest = record.time.iter().enumerate().min_by(|a, b| (a.1 - self.at).abs().total_cmp(&(b.1 - self.at).abs()));
        nearest.map_or(f64::INFINITY, |(i, _)| series[i] - self.target)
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
            total += 0.5 * (b - a) * (f(record.row(k - 1)) + f(record.row(k)));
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
    /// Each constraint's value less its target, at the start and at the end.
    pub start_violations: Vec<f64>,
    pub violations: Vec<f64>,
}

impl Tuned {
    /// Whether every constraint is met (within its tolerance).
    pub fn feasible(&self, constraints: &[Constraint]) -> bool {
        self.violations.iter().zip(constraints).all(|(v, c)| v.abs() <= c.tolerance)
    }
}

/// Cost of a failed run (an FMU error, an unstable design): worse than any finished one.
const FAILED: f64 = 1e12;

struct Problem<'a> {
    system: &'a System,
    simulation: RefCell<Simulation>,
    parameters: &'a [Parameter],
    cost: &'a dyn Cost,
    constraints: &'a [Constraint],
    evaluations: RefCell<usize>,
    /// The round's multipliers and penalty, and the scale of the cost (its start value).
    lambda: RefCell<Vec<f64>>,
    mu: RefCell<f64>,
    scale: f64,
}

impl Problem<'_> {
    fn clamp(&self, values: &[f64]) -> Vec<f64> {
        values.iter().zip(self.parameters).map(|(v, p)| v.clamp(p.lower, p.upper)).collect()
    }

    /// The cost and the constraint violations of one run.
    fn run(&self, values: &[f64]) -> Result<(f64, Vec<f64>), Error> {
        *self.evaluations.borrow_mut() += 1;
        let mut sim = self.simulation.borrow_mut();
        sim.reset(self.system)?;
        for (p, v) in self.parameters.iter().zip(self.clamp(values)) {
            sim.set(&p.instance, &p.variable, &ParameterValue::Real(v))?;
        }
        let mut record = MemoryObserver::default();
        sim.run(&mut record, |_, _| {})?;
        let violations = self.constraints.iter().map(|c| c.violation(&record)).collect();
        // The cost sees its own columns only, in its order.
        let cost = if self.constraints.is_empty() {
            self.cost.evaluate(&record)
        } else {
            self.cost.evaluate(&record.select(&self.cost.columns())?)
        };
        Ok((if cost.is_finite() { cost } else { FAILED }, violations))
    }

    /// The round's augmented Lagrangian of a run.
    fn lagrangian(&self, values: &[f64]) -> f64 {
        let Ok((cost, violations)) = self.run(values) else { return FAILED };
        let (lambda, mu) = (self.lambda.borrow(), *self.mu.borrow());
        let mut total = cost / self.scale;
        for ((v, c), l) in violations.iter().zip(self.constraints).zip(lambda.iter()) {
            let r = v / c.tolerance;
            total += l * r + 0.5 * mu * r * r;
        }
        if total.is_finite() {
            total
        } else {
            FAILED
        }
    }
}

/// What argmin owns: a borrow, so that the problem (and its simulation) stays ours.
struct Borrowed<'a, 'b>(&'a Problem<'b>);

impl CostFunction for Borrowed<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, values: &Self::Param) -> Result<f64, argmin::core::Error> {
        Ok(self.0.lagrangian(values))
    }
}

/// Rounds of the augmented Lagrangian when there are constraints.
const ROUNDS: usize = 5;

/// Minimise `cost` over `parameters`, subject to `constraints`, with at most about
/// `max_evaluations` runs of `system`.
pub fn tune(
    system: &System,
    settings: &Settings,
    parameters: &[Parameter],
    cost: &dyn Cost,
    constraints: &[Constraint],
    max_evaluations: usize,
) -> Result<Tuned, Error> {
    if parameters.is_empty() {
        return Err(Error::Tune("no parameters to tune".into()));
    }
    let mut columns = cost.columns();
    for c in constraints {
        if !columns.contains(&c.column) {
            columns.push(c.column.clone());
        }
    }
    let simulation = Simulation::new(system, settings, Some(&columns), None)?;
    let mut problem = Problem {
        system,
        simulation: RefCell::new(simulation),
        parameters,
        cost,
        constraints,
        evaluations: RefCell::new(0),
        lambda: RefCell::new(vec![0.0; constraints.len()]),
        mu: RefCell::new(10.0),
        scale: 1.0,
    };
    let start: Vec<f64> = parameters.iter().map(|p| p.start).collect();
    let (start_cost, start_violations) = problem.run(&start)?;
    problem.scale = if start_cost > 0.0 && start_cost < FAILED { start_cost } else { 1.0 };
    let rounds = if constraints.is_empty() { 1 } else { ROUNDS };
    let mut best = start;
    let mut worst = f64::INFINITY;
    for round in 0..rounds {
        // Initial simplex: the best so far and one vertex per parameter, 10 % of its range
        // away (less in later rounds, which refine).
        let mut simplex = vec![best.clone()];
        for (i, p) in parameters.iter().enumerate() {
            let mut v = best.clone();
            let delta = 0.1 * (p.upper - p.lower) / (round + 1) as f64;
            v[i] = if v[i] + delta <= p.upper { v[i] + delta } else { v[i] - delta };
            simplex.push(v);
        }
        let solver = NelderMead::new(simplex).with_sd_tolerance(1e-10).map_err(|e| Error::Tune(e.to_string()))?;
        let iterations = (max_evaluations / rounds) as u64 / 2;
        let result = Executor::new(Borrowed(&problem), solver)
            .configure(|state| state.max_iters(iterations))
            .run()
            .map_err(|e| Error::Tune(e.to_string()))?;
        best = problem.clamp(&result.state().get_best_param().cloned().unwrap_or(best));
        if constraints.is_empty() {
            break;
        }
        let (_, violations) = problem.run(&best)?;
        let scaled: Vec<f64> = violations.iter().zip(constraints).map(|(v, c)| v / c.tolerance).collect();
        let largest = scaled.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        let mu = *problem.mu.borrow();
        problem.lambda.borrow_mut().iter_mut().zip(&scaled).for_each(|(l, r)| *l += mu * r);
        if largest > 0.25 * worst {
            *problem.mu.borrow_mut() *= 10.0;
        }
        worst = largest;
    }
    let (cost, violations) = problem.run(&best)?;
    let evaluations = *problem.evaluations.borrow();
    Ok(Tuned { start_cost, cost, values: best, evaluations, start_violations, violations })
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
    fn constraints_parse_with_a_default_tolerance() {
        let c = Constraint::parse("plant.theta_1@4=1").unwrap();
        assert_eq!((c.column.as_str(), c.at, c.target, c.tolerance), ("plant.theta_1", 4.0, 1.0, 1e-3));
        assert_eq!(Constraint::parse("a.b@2.5=-0.5~1e-6").unwrap().tolerance, 1e-6);
        for bad in ["a.b=1", "a.b@x=1", "a.b@1=1~0", "b@1=1", "a.b@1=nan"] {
            assert!(Constraint::parse(bad).is_err(), "{bad}");
        }
        let record = MemoryObserver::from_rows(vec!["a.b".into()], vec![0.0, 1.0, 2.0], &[vec![0.0], vec![0.9], vec![1.5]]);
        assert!((Constraint::parse("a.b@1.1=1").unwrap().violation(&record) + 0.1).abs() < 1e-12);
    }

    #[test]
    fn the_trapezoid_rule_keeps_to_its_window() {
        let record = MemoryObserver::from_rows(vec!["q".into()], vec![0.0, 1.0, 2.0, 3.0], &[vec![0.0], vec![1.0], vec![2.0], vec![2.0]]);
        // q over [1, 3]: (1 + 2)/2 + (2 + 2)/2 = 3.5; over [0, 1]: 0.5.
        assert!((integrate(&record, 1.0, 3.0, |r| r[0]) - 3.5).abs() < 1e-12);
        assert!((integrate(&record, 0.0, 1.0, |r| r[0]) - 0.5).abs() < 1e-12);
    }
}
