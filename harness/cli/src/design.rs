//! `harness design`: the optimal fault-tolerant design of a redundant planar arm (the `design`
//! crate): solve it, evaluate a given design (Table 1's rows), draw Figures 1-2, write the result
//! as an SSP parameter file for the RigidArm<n> FMU.

use anyhow::{bail, Context, Result};
use design::{nearest_feasible, search, Design, Evaluation, Problem};
use harness::system::ParameterValue;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct DesignArgs {
    /// Number of links (3 is the report's case)
    #[arg(long, default_value_t = 3)]
    links: usize,
    /// Total length of the links (the report: 2.4)
    #[arg(long, default_value_t = 2.4)]
    total_length: f64,
    /// End effector target: radius,angle [deg] (the report: 2.0 at 45)
    #[arg(long, value_delimiter = ',', default_values_t = [2.0, 45.0])]
    target: Vec<f64>,
    /// Weight w_d of the holes (the report's case 1: 0, case 2: 1)
    #[arg(long, default_value_t = 1.0)]
    hole_weight: f64,
    /// Weights w_c of the sub-Jacobians, one per lock set (default: all 1)
    #[arg(long, value_delimiter = ',')]
    weights: Option<Vec<f64>>,
    /// Joints locked together (1: the report's single failures)
    #[arg(long, default_value_t = 1)]
    locked: usize,
    /// Shortest link (default 1 % of the total)
    #[arg(long)]
    min_length: Option<f64>,
    /// Largest |joint angle| [deg]
    #[arg(long, default_value_t = 180.0)]
    max_angle: f64,
    /// Starts of the global search
    #[arg(long, default_value_t = 200, value_parser = crate::count())]
    starts: usize,
    /// Seed of the starts (the same seed, the same minima)
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Minima to print
    #[arg(long, default_value_t = 5, value_parser = crate::count())]
    best: usize,
    /// Evaluate this design instead of searching: theta_1,...,theta_n [deg] then l_1,...,l_n
    #[arg(long, value_delimiter = ',')]
    evaluate: Option<Vec<f64>>,
    /// Draw the arm and each locked joint's workspace (Figures 1-2) into this PNG
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Write the design as an SSP parameter file for RigidArm<n> (l_i, theta_i_0)
    #[arg(long)]
    ssv: Option<PathBuf>,
    /// Print JSON instead of tables
    #[arg(long)]
    json: bool,
}

fn problem(args: &DesignArgs) -> Result<Problem> {
    let [r, angle] = args.target[..] else { bail!("--target needs radius,angle") };
    // Every option applied before the one check, so that a default (the 1 % shortest link)
    // is not held against options that change it.
    let mut p = Problem::unchecked(args.links, args.total_length, r, angle.to_radians(), args.hole_weight);
    p.locked = args.locked;
    p.max_angle = args.max_angle.to_radians();
    if let Some(m) = args.min_length {
        p.min_length = m;
    }
    p.weights = match &args.weights {
        Some(w) => w.clone(),
        None => vec![1.0; p.lock_set_count().map_err(anyhow::Error::msg).context("the design problem")?],
    };
    p.check().map_err(anyhow::Error::msg).context("the design problem")?;
    Ok(p)
}

fn row(p: &Problem, d: &Design, e: &Evaluation) -> String {
    let deg: Vec<String> = d.theta.iter().map(|t| format!("{:8.3}", t.to_degrees())).collect();
    let l: Vec<String> = d.lengths.iter().map(|x| format!("{x:.4}")).collect();
    let sigma: Vec<String> = e.sigma.iter().map(|x| format!("{x:.4}")).collect();
    let holes: Vec<String> = e.holes.iter().map(|x| format!("{x:.4}")).collect();
    let _ = p;
    format!(
        "theta [deg] {}  l {}  sigma {}  d {}  S {:.6}  D {:.6}  cost {:.9}  |x - target| {:.1e}  sum l - L {:.1e}",
        deg.join(" "),
        l.join(" "),
        sigma.join(" "),
        holes.join(" "),
        e.s,
        e.d,
        e.cost,
        e.position_residual,
        e.length_residual
    )
}

pub fn run(args: DesignArgs) -> Result<()> {
    let p = problem(&args)?;
    let n = p.links;
    let chosen = match &args.evaluate {
        Some(values) => {
            if values.len() != 2 * n || values.iter().any(|v| !v.is_finite()) {
                bail!("--evaluate needs {n} angles [deg] then {n} lengths, all finite ({} given)", values.len());
            }
            let d = Design { theta: values[..n].iter().map(|t| t.to_radians()).collect(), lengths: values[n..].to_vec() };
            if d.lengths.iter().any(|l| !(*l > 0.0)) {
                bail!("--evaluate: link lengths must be positive, not {:?}", d.lengths);
            }
            let e = p.evaluate(&d);
            let nearest = nearest_feasible(&p, &d);
            if args.json {
                let n_e = nearest.as_ref().map(|x| (x.clone(), p.evaluate(x)));
                println!("{}", serde_json::json!({ "design": d, "evaluation": e, "nearest_feasible": n_e }));
            } else {
                println!("given:            {}", row(&p, &d, &e));
                match &nearest {
                    Some(x) => println!("nearest feasible: {}", row(&p, x, &p.evaluate(x))),
                    None => println!("nearest feasible: none found"),
                }
            }
            d
        }
        None => {
            let clock = std::time::Instant::now();
            let minima = search(&p, args.starts, args.seed);
            let elapsed = clock.elapsed().as_secs_f64();
            let Some(best) = minima.first() else { bail!("no feasible design found in {} starts (widen the bounds?)", args.starts) };
            if args.json {
                let list: Vec<_> = minima
                    .iter()
                    .take(args.best)
                    .map(|m| serde_json::json!({ "design": m.design, "evaluation": m.evaluation, "hits": m.hits }))
                    .collect();
                println!(
                    "{}",
                    serde_json::json!({ "minima": list, "distinct_minima": minima.len(), "starts": args.starts, "seconds": elapsed })
                );
            } else {
                println!(
                    "{} distinct minima (mirror images counted once) from {} starts in {elapsed:.3} s; best:",
                    minima.len(),
                    args.starts
                );
                for (i, m) in minima.iter().take(args.best).enumerate() {
                    println!("{:2} ({} starts) {}", i + 1, m.hits, row(&p, &m.design, &m.evaluation));
                }
            }
            best.design.clone()
        }
    };
    if let Some(path) = &args.plot {
        let title = format!("{n}-link arm, sum l = {}, w_d = {}", p.total_length, p.hole_weight);
        design::figure::draw(path, &p, &chosen, &title).map_err(anyhow::Error::msg)?;
    }
    if let Some(path) = &args.ssv {
        let mut parameters: Vec<(String, ParameterValue)> = Vec::new();
        for i in 0..n {
            parameters.push((format!("l_{}", i + 1), ParameterValue::Real(chosen.lengths[i])));
        }
        for i in 0..n {
            parameters.push((format!("theta_{}_0", i + 1), ParameterValue::Real(chosen.theta[i])));
        }
        harness::system::write_ssv(path, &format!("RigidArm{n}"), &parameters)?;
        eprintln!("{} written (parameters of RigidArm{n}: l_i and the nominal angles theta_i_0 [rad])", path.display());
    }
    Ok(())
}
