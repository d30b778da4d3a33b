//! The global search: many seeded starts of Nelder-Mead (argmin) on each elbow branch of the
//! free variables of [`Problem::design`], the local minima polished to the tolerance, mirror
//! images and repeats counted once, best first.

use crate::problem::{Design, Evaluation, Problem};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Uniform};
use std::f64::consts::PI;

/// A local minimum found.
#[derive(Clone, Debug)]
pub struct Minimum {
    pub design: Design,
    pub evaluation: Evaluation,
    /// How many starts ended here (or at its mirror image).
    pub hits: usize,
}

/// A cost function of the free variables, for argmin (which owns its problem: it gets a
/// reference, so that one closure serves every restart).
struct Closure<F>(F);

/// Minimise `f` from `start` until it stops moving: restarts of Nelder-Mead with simplices
/// shrinking from `step` by four each round, which get past its early collapse.
fn nelder_mead(f: impl Fn(&[f64]) -> f64, start: Vec<f64>, step: f64) -> Vec<f64> {
    let cost = Closure(f);
    let mut x = start;
    for round in 0..6 {
        let mut simplex = vec![x.clone()];
        for i in 0..x.len() {
            let mut v = x.clone();
            v[i] += step / 4f64.powi(round);
            simplex.push(v);
        }
        let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-15) else { return x };
        let best =
            Executor::new(&cost, solver).configure(|s| s.max_iters(600)).run().ok().and_then(|r| r.state().get_best_param().cloned());
        x = best.unwrap_or(x);
    }
    x
}

impl<F: Fn(&[f64]) -> f64> CostFunction for &Closure<F> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, free: &Self::Param) -> Result<f64, argmin::core::Error> {
        Ok((self.0)(free))
    }
}

/// The local minimum of the design cost from a start on one elbow branch.
pub fn minimise(problem: &Problem, start: Vec<f64>, branch: f64) -> Vec<f64> {
    nelder_mead(|x| problem.objective(x, branch), start, 0.1 * problem.total_length)
}

fn same(a: &Design, b: &Design) -> bool {
    let close = |x: &[f64], y: &[f64]| x.iter().zip(y).all(|(p, q)| (crate::problem::wrap(p - q)).abs() < 1e-5);
    close(&a.lengths, &b.lengths) && close(&a.theta, &b.theta)
}

/// `starts` seeded starts (half on each elbow branch): the distinct local minima, best first.
pub fn search(problem: &Problem, starts: usize, seed: u64) -> Vec<Minimum> {
    let n = problem.links;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let unit = Uniform::new(0.0, 1.0).unwrap_or_else(|_| unreachable!("0 < 1"));
    let mut found: Vec<Minimum> = Vec::new();
    for k in 0..starts {
        let branch = if k % 2 == 0 { 1.0 } else { -1.0 };
        // Lengths uniform on the simplex Σ l = total (with the minimum), angles uniform.
        let mut cuts: Vec<f64> = (0..n - 1).map(|_| unit.sample(&mut rng)).collect();
        cuts.sort_by(f64::total_cmp);
        let spare = problem.total_length - problem.min_length * n as f64;
        let mut start: Vec<f64> =
            (0..n - 1).map(|i| problem.min_length + spare * (cuts[i] - if i == 0 { 0.0 } else { cuts[i - 1] })).collect();
        start.extend((0..n - 2).map(|_| (2.0 * unit.sample(&mut rng) - 1.0) * problem.max_angle.min(PI)));
        let best = minimise(problem, start, branch);
        let Ok(design) = problem.design(&best, branch) else { continue };
        let evaluation = problem.evaluate(&design);
        if !evaluation.feasible(1e-9) {
            continue;
        }
        let mirror = problem.mirror(&design);
        match found.iter_mut().find(|m| same(&m.design, &design) || same(&m.design, &mirror)) {
            Some(m) => {
                m.hits += 1;
                if evaluation.cost < m.evaluation.cost {
                    (m.design, m.evaluation) = (design, evaluation);
                }
            }
            None => found.push(Minimum { design, evaluation, hits: 1 }),
        }
    }
    found.sort_by(|a, b| a.evaluation.cost.total_cmp(&b.evaluation.cost));
    found
}

/// The feasible design nearest to `d` (in θ and l, Euclidean): a printed row that misses the
/// constraints, moved onto them.
pub fn nearest_feasible(problem: &Problem, d: &Design) -> Option<Design> {
    let distance = |x: &Design| {
        x.theta.iter().zip(&d.theta).map(|(a, b)| crate::problem::wrap(a - b).powi(2)).sum::<f64>()
            + x.lengths.iter().zip(&d.lengths).map(|(a, b)| (a - b).powi(2)).sum::<f64>()
    };
    let (start, _) = problem.free(d);
    [1.0, -1.0]
        .into_iter()
        .filter_map(|branch| {
            // Minimise the distance (not the cost) with the same constraints and bounds.
            let objective = |free: &[f64]| match problem.design(free, branch) {
                Ok(x) => distance(&x),
                Err(v) => 1e3 * (1.0 + v),
            };
            problem.design(&nelder_mead(objective, start.clone(), 0.05), branch).ok()
        })
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_search_finds_feasible_minima_and_counts_mirrors_once() {
        let p = Problem::new(3, 2.4, 2.0, 45f64.to_radians(), 1.0).unwrap();
        let minima = search(&p, 16, 1);
        assert!(!minima.is_empty());
        let best = &minima[0];
        assert!(best.evaluation.feasible(1e-9), "{:?}", best.evaluation);
        for pair in minima.windows(2) {
            assert!(pair[0].evaluation.cost <= pair[1].evaluation.cost);
        }
        for (i, a) in minima.iter().enumerate() {
            for b in &minima[i + 1..] {
                assert!(!same(&a.design, &b.design) && !same(&p.mirror(&a.design), &b.design));
            }
        }
    }
}
