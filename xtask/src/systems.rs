//! The report's experiments as SSP systems: `cargo run -p xtask -- systems` writes
//! `systems/<name>.ssd` from these definitions, with the master's own writer (connectors from
//! the FMUs' descriptions, so `make fmus` first). Sources are the packaged FMI 2.0 FMUs that
//! `xtask package` also puts into `systems/fmus/`, so that each system's sources stay inside
//! its folder (the harness refuses sources outside it unless told otherwise). Every system
//! names the algorithm it was tested with (Gauss-Seidel: the hydraulic joints' stiff torque
//! loops are not stable under Jacobi at 1 ms).

use harness::system::{ParameterValue as P, System};
use std::path::Path;

/// `("name", value)` pairs of a component's parameter bindings.
type Bindings<'a> = &'a [(&'a str, P)];

fn fmu(model: &str) -> String {
    format!("fmus/{model}.fmu")
}

fn real(x: f64) -> P {
    P::Real(x)
}

fn item(name: &str) -> P {
    P::Enumeration(name.into())
}

/// Reference → controller, plant output → controller, controller → plant.
fn feedback(
    system: System,
    controller: &str,
    output: &str,
    velocity: &str,
    command: &str,
    plant_input: &str,
    references: &[&str],
) -> System {
    let mut system = system;
    for r in references {
        system = system.connect(&format!("reference.{r}"), &format!("{controller}.{r}"));
    }
    system
        .connect(&format!("plant.{output}"), &format!("{controller}.y_1"))
        .connect(&format!("plant.{velocity}"), &format!("{controller}.y_1_dot"))
        .connect(&format!("{controller}.{command}"), &format!("plant.{plant_input}"))
}

struct Experiment {
    system: System,
    comment: &'static str,
}

fn experiment(name: &str, comment: &'static str, stop: f64, step: f64, components: &[(&str, &str, Bindings)], dir: &Path) -> Experiment {
    let mut system = System::new(name, dir);
    for (instance, model, bindings) in components {
        system = system.component(instance, &fmu(model), bindings);
    }
    system.start_time = Some(0.0);
    system.stop_time = Some(stop);
    system.step_size = Some(step);
    system.algorithm = Some("gauss-seidel".into());
    Experiment { system, comment }
}

/// The joint-space loop of the two-link examples: reference → controller ← plant, controller → plant.
fn two_joint_loop(system: System, controller: &str) -> System {
    let mut s = system;
    for j in 1..=2 {
        for d in ["", "_dot", "_ddot"] {
            s = s.connect(&format!("reference.y_r_{j}{d}"), &format!("{controller}.y_r_{j}{d}"));
        }
    }
    s
}

fn all(dir: &Path) -> Vec<Experiment> {
    // Example 1's step of the reference to 1 m at t = 0 is the controller's unconnected reference
    // input bound to 1 (its rates stay 0): bit for bit the run of a Planner with profile =
    // step, and one that libcosim and ecos can run, which set no FMI 2 enumeration.
    let step_reference = [("y_r_1", real(1.0))];
    // Example 2's reference "is generated from a spline fit" of 0 to 1 rad: the clamped cubic
    // (zero end rates) is that spline; the quintic is the smoother option (--set
    // reference.profile=quintic), which the consistent design uses.
    let spline = [("profile", item("cubic")), ("goal_1", real(1.0)), ("duration", real(2.0))];
    let slew = [("profile", item("quintic")), ("goal_1", real(1.0)), ("duration", real(2.0))];
    let two_joints = [("profile", item("quintic")), ("goal_1", real(1.0)), ("goal_2", real(1.0)), ("duration", real(2.0))];
    let slew23 =
        [("profile", item("quintic")), ("goal_1", real(23f64.to_radians())), ("goal_2", real(23f64.to_radians())), ("duration", real(3.0))];
    let mut out = Vec::new();

    let mut e = experiment(
        "example1_pd",
        "SAND97-0522 Example 1: PD (EQ 20, Table 3) on the two masses, step of the midpoint reference x1 to 1 m",
        20.0,
        1e-3,
        &[("plant", "TwoMass", &[]), ("pd", "Pd", &step_reference)],
        dir,
    );
    e.system = feedback(e.system, "pd", "x1", "x1_dot", "u_1", "F", &[]);
    out.push(e);

    let mut e = experiment(
        "example1_ofsmc",
        "SAND97-0522 Example 1: OFSMC (EQ 4, 9 corrected; Table 3 with A positive) on the two masses, boundary layer phi = 0.5",
        20.0,
        1e-3,
        &[("plant", "TwoMass", &[]), ("ofsmc", "Ofsmc", &[("design", item("two_mass")), ("phi", real(0.5)), step_reference[0].clone()])],
        dir,
    );
    e.system = feedback(e.system, "ofsmc", "x1", "x1_dot", "u_1", "F", &[]);
    out.push(e);

    let table5 = [
        ("design", item("beam_one_mode")),
        ("W_11", real(100.07)),
        ("A_11", real(100.04)),
        ("use_pinv", P::Boolean(false)),
        ("C_star_11", real(0.694)),
        ("C_star_21", real(-0.00651)),
    ];
    let mut e = experiment(
        "example2_ofsmc",
        "SAND97-0522 Example 2: OFSMC with the report's Table 5 (W, A, free C*), one-mode design model, slew 0 to 1 rad in 2 s along the clamped cubic spline",
        4.0,
        1e-3,
        &[("reference", "Planner", &spline), ("plant", "FlexibleBeam", &[]), ("ofsmc", "Ofsmc", &table5)],
        dir,
    );
    e.system = feedback(e.system, "ofsmc", "theta", "theta_dot", "u_1", "tau", &["y_r_1", "y_r_1_dot", "y_r_1_ddot"]);
    out.push(e);

    // A consistent design: C B from the rigid-body inertia the printed matrices imply (1/0.1648),
    // x_hat = C* y with the pseudo-inverse, re-tuned W, A, phi; 0.1 ms steps, because the printed
    // B[1] = 4233.8 rad/s2 per N.m makes any useful gain unstable when sampled at 1 ms.
    let consistent =
        [("design", item("beam_one_mode")), ("W_11", real(8.0)), ("A_11", real(4.0)), ("phi", real(0.3)), ("cb_override", real(6.068))];
    let mut e = experiment(
        "example2_consistent",
        "SAND97-0522 Example 2 with a consistent OFSMC design: CB = 1/J of the rigid body, pseudo-inverse C*, W = 8, A = 4, phi = 0.3",
        4.0,
        1e-4,
        &[("reference", "Planner", &slew), ("plant", "FlexibleBeam", &[]), ("ofsmc", "Ofsmc", &consistent)],
        dir,
    );
    e.system = feedback(e.system, "ofsmc", "theta", "theta_dot", "u_1", "tau", &["y_r_1", "y_r_1_dot", "y_r_1_ddot"]);
    out.push(e);

    // Example 3: both joints 0 -> 1 rad (joint 2 relative to joint 1), quintic over 2 s.
    let flexible_loop = |s: System| {
        let mut s = two_joint_loop(s, "ofsmc");
        for j in 1..=2 {
            s = s.connect(&format!("plant.theta_{j}"), &format!("ofsmc.y_{j}"));
        }
        for j in 1..=2 {
            s = s.connect(&format!("plant.theta_{j}_dot"), &format!("ofsmc.y_{j}_dot"));
        }
        for j in 1..=2 {
            s = s.connect(&format!("ofsmc.u_{j}"), &format!("plant.tau_{j}"));
        }
        s
    };
    // Table 7 lists C* as 2 x 4; EQ 7's C* is 4 x 2, its transpose (errata).
    let table7 = [
        ("design", item("two_link")),
        ("W_11", real(10.0)),
        ("W_22", real(10.0)),
        ("A_11", real(10.0)),
        ("A_22", real(10.0)),
        ("use_pinv", P::Boolean(false)),
        ("C_star_11", real(1.153)),
        ("C_star_21", real(2.83e-06)),
        ("C_star_32", real(1.105)),
        ("C_star_42", real(1.06e-04)),
    ];
    let mut e = experiment(
        "example3_ofsmc",
        "SAND97-0522 Example 3: OFSMC with Table 7 (C* transposed) on the re-derived two-link flexible robot, both joints 0 to 1 rad",
        4.0,
        1e-3,
        &[("reference", "Planner", &two_joints), ("plant", "FlexibleTwoLink", &[]), ("ofsmc", "Ofsmc", &table7)],
        dir,
    );
    e.system = flexible_loop(e.system);
    out.push(e);

    // A consistent design for Example 3: pseudo-inverse C*, C B and C N from the rigid-body joint
    // inertia (the modes held), W = 4, A = 2, phi = 0.5.
    let consistent3 = [
        ("design", item("two_link")),
        ("W_11", real(4.0)),
        ("W_22", real(4.0)),
        ("A_11", real(2.0)),
        ("A_22", real(2.0)),
        ("phi", real(0.5)),
        ("rigid_cb", P::Boolean(true)),
    ];
    let mut e = experiment(
        "example3_consistent",
        "SAND97-0522 Example 3 with a consistent OFSMC design: rigid-body C B, pseudo-inverse C*, W = 4, A = 2, phi = 0.5",
        4.0,
        1e-3,
        &[("reference", "Planner", &two_joints), ("plant", "FlexibleTwoLink", &[]), ("ofsmc", "Ofsmc", &consistent3)],
        dir,
    );
    e.system = flexible_loop(e.system);
    out.push(e);

    // The FDI example's manoeuvre: both joints 0 -> 23 degrees, computed torque + PD on the rigid arm.
    let mut e = experiment(
        "fdi_ctpd_rigid",
        "SAND97-0522 FDI example, healthy: computed torque + PD (Kp = 100, Kd = 20) on the rigid two-link arm, both joints 0 to 23 degrees",
        4.0,
        1e-3,
        &[("reference", "Planner", &slew23), ("plant", "RigidTwoLink", &[]), ("ctpd", "ComputedTorquePd", &[])],
        dir,
    );
    let mut s = two_joint_loop(e.system, "ctpd");
    for j in 1..=2 {
        for d in ["", "_dot"] {
            s = s.connect(&format!("plant.theta_{j}{d}"), &format!("ctpd.y_{j}{d}"));
        }
    }
    for j in 1..=2 {
        s = s.connect(&format!("ctpd.tau_{j}"), &format!("plant.tau_{j}"));
    }
    e.system = s;
    out.push(e);

    // The whole FDI-example loop: planner -> CT-PD -> hydraulic joint x 2 -> rigid arm, measured
    // by encoders and tachometers (which feed the CT-PD directly, or the EKF bank first).
    let hydraulic = |name: &str, comment: &'static str, with_fdi: bool| {
        let mut components: Vec<(&str, &str, Bindings)> = vec![
            ("reference", "Planner", &slew23),
            ("plant", "RigidTwoLink", &[]),
            ("ctpd", "ComputedTorquePd", &[]),
            ("joint1", "HydraulicJoint", &[("J_load", P::Real(38.5))]),
            ("joint2", "HydraulicJoint", &[("J_load", P::Real(3.2))]),
            ("sensors", "JointSensors", &[("seed", P::Integer(1))]),
        ];
        if with_fdi {
            components.push(("fdi", "EkfFdi", &[]));
        }
        let mut e = experiment(name, comment, 4.0, 1e-3, &components, dir);
        let mut s = two_joint_loop(e.system, "ctpd");
        for j in 1..=2 {
            s = s.connect(&format!("ctpd.tau_{j}"), &format!("joint{j}.torque_command"));
        }
        for j in 1..=2 {
            s = s.connect(&format!("joint{j}.torque"), &format!("plant.tau_{j}"));
        }
        for j in 1..=2 {
            s = s.connect(&format!("plant.theta_{j}_dot"), &format!("joint{j}.theta_dot"));
        }
        for j in 1..=2 {
            for d in ["", "_dot"] {
                s = s.connect(&format!("plant.theta_{j}{d}"), &format!("sensors.theta_{j}{d}"));
            }
        }
        if with_fdi {
            for j in 1..=2 {
                for sensor in ["encoder", "tach"] {
                    s = s.connect(&format!("sensors.{sensor}_{j}"), &format!("fdi.{sensor}_{j}"));
                }
            }
            // The filters see what the arm's computer has: the reference and the commanded
            // torque (not the delivered one: the arm has no torque sensor).
            for j in 1..=2 {
                s = s.connect(&format!("ctpd.tau_{j}"), &format!("fdi.tau_{j}"));
            }
            for j in 1..=2 {
                for d in ["", "_dot", "_ddot"] {
                    s = s.connect(&format!("reference.y_r_{j}{d}"), &format!("fdi.y_r_{j}{d}"));
                }
            }
            for j in 1..=2 {
                s = s.connect(&format!("fdi.use_encoder_{j}"), &format!("ctpd.y_{j}"));
            }
            for j in 1..=2 {
                s = s.connect(&format!("fdi.use_tach_{j}"), &format!("ctpd.y_{j}_dot"));
            }
        } else {
            for j in 1..=2 {
                s = s.connect(&format!("sensors.encoder_{j}"), &format!("ctpd.y_{j}"));
            }
            for j in 1..=2 {
                s = s.connect(&format!("sensors.tach_{j}"), &format!("ctpd.y_{j}_dot"));
            }
        }
        e.system = s;
        e
    };
    out.push(hydraulic(
        "fdi_hydraulic",
        "SAND97-0522 FDI example without FDI: CT-PD, two redundant hydraulic joints, rigid arm, encoders and tachometers; both joints 0 to 23 degrees",
        false,
    ));
    out.push(hydraulic(
        "fdi_ekf",
        "SAND97-0522 FDI example with the EKF bank in the loop: sensors -> EkfFdi -> CT-PD, two hydraulic joints, rigid arm; both joints 0 to 23 degrees",
        true,
    ));
    out.push(planner_replan(dir, &slew23));
    out.push(rigid3(
        dir,
        "ctpd3_rigid",
        "ComputedTorquePd3",
        "Computed-torque PD on the rigid three-link arm with gravity; references are the controller's inputs",
    ));
    out.push(rigid3(
        dir,
        "ofsmc3_rigid",
        "Ofsmc3",
        "OFSMC (EQ 4-14) on the rigid three-link arm with gravity; references are the controller's inputs",
    ));
    out.push(fdi3_rigid(dir));
    out.push(self_repair(dir, "self_repair", "ComputedTorquePd3"));
    out.push(self_repair(dir, "self_repair_ofsmc", "Ofsmc3"));
    out.push(self_repair_flexible(dir, &two_joints, &consistent3));
    out
}

/// The timeline of a self-repairing loop of `joints` joints: the faults as injected (sensors,
/// actuators) and what the FDI bank and the joints' monitors decided.
fn fault_timeline(joints: usize) -> Vec<String> {
    let mut events: Vec<String> =
        (1..=joints).flat_map(|j| [format!("sensors.fault_encoder_{j}"), format!("sensors.fault_tach_{j}")]).collect();
    events.push("fdi.isolated".into());
    for j in 1..=joints {
        events.extend(["fault_A", "fault_B", "diagnosis_A", "diagnosis_B", "locked"].map(|v| format!("joint{j}.{v}")));
    }
    events
}

/// A HydraulicJoint scaled to the Example-3 robot (its torques stay below 0.3 N.m): displacement,
/// valve width and leakage times SCALE give 1 N.m per actuator at the same pressures, the same
/// normalised pressure loop and the same valve-flow margin. The oil volume is ten times the
/// scaled one: on the 0.013 kg.m2 of link 2 the scaled volume's hydraulic natural frequency is
/// too fast for the 1 ms coupling with the arm (the loop diverges), a hundred times is too soft.
const SCALE: f64 = 1.0 / 2100.0;

/// The self-repairing loop on the flexible two-link robot of Example 3 (issue #19's variant):
/// the consistent OFSMC design with joint sensors only, two scaled hydraulic joints, the
/// two-joint FDI bank on the rigid-body model of the links (their masses and lengths, Table 6).
fn self_repair_flexible(dir: &Path, two_joints: &[(&str, P)], ofsmc: &[(&str, P)]) -> Experiment {
    let mass = |i: usize| sand97::table6::RHO[i] * sand97::table6::L[i] * sand97::table6::W[i] * sand97::table6::H[i];
    let fdi = [("m_1", real(mass(0))), ("m_2", real(mass(1))), ("l_1", real(sand97::table6::L[0])), ("l_2", real(sand97::table6::L[1]))];
    let joint = [
        ("D_m", real(1e-4 * SCALE)),
        ("V_t", real(2e-4 * SCALE * 10.0)),
        ("w", real(2.09e-3 * SCALE)),
        ("C_tp", real(1e-12 * SCALE)),
        ("C_bypass", real(1e-9 * SCALE)),
        ("J_load", real(0.1)),
    ];
    let mut reference = two_joints.to_vec();
    reference.push(("t_start", real(0.5)));
    let components: Vec<(&str, &str, Bindings)> = vec![
        ("reference", "Planner", &reference),
        ("ofsmc", "Ofsmc", ofsmc),
        ("joint1", "HydraulicJoint", &joint),
        ("joint2", "HydraulicJoint", &joint),
        ("plant", "FlexibleTwoLink", &[]),
        ("sensors", "JointSensors", &[("seed", P::Integer(1))]),
        ("fdi", "EkfFdi", &fdi),
    ];
    let mut e = experiment(
        "self_repair_flexible",
        "The self-repairing loop on Example 3's flexible two-link robot: Planner -> OFSMC (consistent design, joint sensors only) -> two scaled hydraulic joints -> FlexibleTwoLink; encoders and tachometers -> EkfFdi (rigid-body model) -> OFSMC",
        4.0,
        1e-3,
        &components,
        dir,
    );
    let mut s = two_joint_loop(e.system, "ofsmc");
    for j in 1..=2 {
        for d in ["", "_dot", "_ddot"] {
            s = s.connect(&format!("reference.y_r_{j}{d}"), &format!("fdi.y_r_{j}{d}"));
        }
        for d in ["", "_dot"] {
            s = s.connect(&format!("plant.theta_{j}{d}"), &format!("sensors.theta_{j}{d}"));
        }
        for sensor in ["encoder", "tach"] {
            s = s.connect(&format!("sensors.{sensor}_{j}"), &format!("fdi.{sensor}_{j}"));
        }
        s = s
            .connect(&format!("fdi.use_encoder_{j}"), &format!("ofsmc.y_{j}"))
            .connect(&format!("fdi.use_tach_{j}"), &format!("ofsmc.y_{j}_dot"))
            .connect(&format!("ofsmc.u_{j}"), &format!("fdi.tau_{j}"))
            .connect(&format!("ofsmc.u_{j}"), &format!("joint{j}.torque_command"))
            .connect(&format!("joint{j}.torque"), &format!("plant.tau_{j}"))
            .connect(&format!("plant.theta_{j}_dot"), &format!("joint{j}.theta_dot"));
    }
    s.events = fault_timeline(2);
    e.system = s;
    e
}

/// The optimal fault-tolerant three-link arm (the design section, w_d = 1): link lengths and
/// nominal angles [rad], by the same search as `harness design --hole-weight 1` (defaults: 2.4 m
/// of links, the target 2.0 m at 45°, 200 starts, seed 1).
pub fn design_wd1() -> ([f64; 3], [f64; 3]) {
    let problem = design::Problem::new(3, 2.4, 2.0, 45f64.to_radians(), 1.0).expect("the report's design problem is valid");
    let best = &design::search(&problem, 200, 1)[0].design;
    (std::array::from_fn(|i| best.lengths[i]), std::array::from_fn(|i| best.theta[i]))
}

/// The self-repairing arm's task: tip goals [m] near the design's target (1.414, 1.414), each
/// reachable by the arm with any one joint locked at its nominal angle; deadlines [s] are the
/// healthy run's arrival plus DEADLINE_MARGIN (README: the healthy times).
pub const SELF_REPAIR_GOALS: [[f64; 2]; 4] = [[1.0, 1.7], [1.7, 0.9], [1.3, 1.15], [0.8, 1.6]];
pub const SELF_REPAIR_HEALTHY_ARRIVALS: [f64; 4] = [1.555, 3.274, 4.891, 6.275];
pub const DEADLINE_MARGIN: f64 = 2.0;

/// The self-repairing arm (issue #19): the design's three-link arm with gravity (masses 60, 40,
/// 30 kg, uniform rods), three HydraulicJoints with their own monitors and brakes, JointSensors3,
/// EkfFdi3, a three-joint controller, Planner3 (time-optimal, tip goals from the Task) fed the
/// joints' capacities, lock flags and the measured angles, and the Task judging the tip.
fn self_repair(dir: &Path, name: &str, controller: &str) -> Experiment {
    let (l, theta0) = design_wd1();
    let mut arm = vec![("m_1", real(60.0)), ("m_2", real(40.0)), ("m_3", real(30.0)), ("g", real(9.81))];
    let lengths = ["l_1", "l_2", "l_3"];
    arm.extend(lengths.iter().zip(l).map(|(n, v)| (*n, real(v))));
    let starts = ["start_1", "start_2", "start_3"];
    let mut reference = arm.clone();
    reference.extend(starts.iter().zip(theta0).map(|(n, v)| (*n, real(v))));
    reference.extend([
        ("profile", item("time_optimal")),
        ("goal_source", item("task")),
        ("t_start", real(0.5)),
        ("between_grid_safe", P::Boolean(true)),
        ("segments", P::Integer(200)),
        // The drives' ratings: joint 1's (2500 N.m) is above one actuator's 2100, so that an
        // actuator's loss re-times the plan; each well above the worst gravity load (1330, 431
        // and 127 N.m).
        ("tau_max_1", real(2500.0)),
        ("tau_max_2", real(1000.0)),
        ("tau_max_3", real(400.0)),
        // Slow enough that the hydraulic joints' lag keeps the healthy tracking error small.
        ("velocity_max_1", real(0.3)),
        ("velocity_max_2", real(0.3)),
        ("velocity_max_3", real(0.3)),
    ]);
    // The bank's thresholds are the FDI example's but for the tachometers': the time-optimal
    // reference's bang-bang accelerations, lagged by the hydraulic pressure loops, raise the
    // healthy tach metrics to 0.035 rad/s (the rigid example's 2e-2 would flag them).
    let mut fdi = arm.clone();
    fdi.push(("threshold_tach", real(0.1)));
    let mut plant = arm.clone();
    plant.extend(["theta_1_0", "theta_2_0", "theta_3_0"].iter().zip(theta0).map(|(n, v)| (*n, real(v))));
    // The tip holds each goal half a second (the task's work there).
    let mut task = vec![("goal_count", P::Integer(4)), ("tolerance", real(5e-3)), ("dwell", real(0.5))];
    let names: Vec<[String; 3]> = (1..=4).map(|k| [format!("goal_{k}_x"), format!("goal_{k}_y"), format!("deadline_{k}")]).collect();
    for (k, n) in names.iter().enumerate() {
        let [x, y] = SELF_REPAIR_GOALS[k];
        task.extend([
            (n[0].as_str(), real(x)),
            (n[1].as_str(), real(y)),
            (n[2].as_str(), real(SELF_REPAIR_HEALTHY_ARRIVALS[k] + DEADLINE_MARGIN)),
        ]);
    }
    // The joints' own inertia for the omega_h output only: joint 1 carries the whole arm.
    let (joint1, joint2, joint3) = ([("J_load", real(120.0))], [("J_load", real(30.0))], [("J_load", real(7.5))]);
    let components: Vec<(&str, &str, Bindings)> = vec![
        ("task", "Task", &task),
        ("reference", "Planner3", &reference),
        ("ctpd", controller, &arm),
        ("joint1", "HydraulicJoint", &joint1),
        ("joint2", "HydraulicJoint", &joint2),
        ("joint3", "HydraulicJoint", &joint3),
        ("plant", "RigidArm3", &plant),
        ("sensors", "JointSensors3", &[("seed", P::Integer(1))]),
        ("fdi", "EkfFdi3", &fdi),
    ];
    let mut e = experiment(
        name,
        "The self-repairing arm: Task -> Planner3 (time-optimal, tip goals) -> controller -> three hydraulic joints (own monitors, brakes) -> rigid three-link arm of the optimal fault-tolerant design; encoders and tachometers -> EkfFdi3 -> controller; capacities, locks and measured angles back to the planner",
        9.0,
        1e-3,
        &components,
        dir,
    );
    let mut s = e
        .system
        .connect("task.goal_x", "reference.goal_x")
        .connect("task.goal_y", "reference.goal_y")
        .connect("task.active", "reference.goal_index");
    s = s.connect("plant.tip_x", "task.tip_x").connect("plant.tip_y", "task.tip_y");
    for j in 1..=3 {
        s = sensed_joint(s, j)
            .connect(&format!("fdi.use_encoder_{j}"), &format!("reference.y_{j}"))
            .connect(&format!("ctpd.tau_{j}"), &format!("joint{j}.torque_command"))
            .connect(&format!("joint{j}.torque"), &format!("plant.tau_{j}"))
            .connect(&format!("plant.theta_{j}_dot"), &format!("joint{j}.theta_dot"))
            .connect(&format!("joint{j}.capacity"), &format!("reference.available_torque_{j}"))
            .connect(&format!("joint{j}.locked"), &format!("reference.locked_{j}"))
            .connect(&format!("joint{j}.locked"), &format!("plant.brake_{j}"));
    }
    // The timeline `harness run` prints: faults as injected, what each part decided, the task.
    s.events = fault_timeline(3);
    s.events.extend(["reference.status", "reference.replans", "task.active", "task.status"].map(String::from));
    e.system = s;
    e
}

/// Joint j of a sensed three-joint loop: the reference into the controller `ctpd` and the FDI
/// bank `fdi`, the arm's joint into its `sensors`, the readings through the bank into the
/// controller, and the commanded torque into the bank (what the arm's computer has).
fn sensed_joint(system: System, j: usize) -> System {
    let mut s = system;
    for d in ["", "_dot", "_ddot"] {
        for to in ["ctpd", "fdi"] {
            s = s.connect(&format!("reference.y_r_{j}{d}"), &format!("{to}.y_r_{j}{d}"));
        }
    }
    for d in ["", "_dot"] {
        s = s.connect(&format!("plant.theta_{j}{d}"), &format!("sensors.theta_{j}{d}"));
    }
    for sensor in ["encoder", "tach"] {
        s = s.connect(&format!("sensors.{sensor}_{j}"), &format!("fdi.{sensor}_{j}"));
    }
    s.connect(&format!("fdi.use_encoder_{j}"), &format!("ctpd.y_{j}"))
        .connect(&format!("fdi.use_tach_{j}"), &format!("ctpd.y_{j}_dot"))
        .connect(&format!("ctpd.tau_{j}"), &format!("fdi.tau_{j}"))
}

/// The three-joint FDI bank in the loop (issue #18): Planner3 (quintic) → CT-PD → RigidArm3 with
/// gravity, measured by JointSensors3 whose readings reach the controller through EkfFdi3. One
/// binding list for the arm, the controller's model and the filters' model. The slew keeps every
/// joint at least 0.2 rad from zero in mid-motion, so that a sensor reading zero is a fault the
/// arm can feel.
fn fdi3_rigid(dir: &Path) -> Experiment {
    let arm = [("g", real(9.81))];
    let (start, goal) = ([0.2, 0.5, 0.6], [0.8, 1.1, -0.2]);
    let mut reference = vec![("profile", item("quintic")), ("t_start", real(0.5)), ("duration", real(2.5))];
    let names = [["start_1", "start_2", "start_3"], ["goal_1", "goal_2", "goal_3"]];
    for (row, values) in names.iter().zip([start, goal]) {
        reference.extend(row.iter().zip(values).map(|(n, v)| (*n, real(v))));
    }
    let mut plant = arm.to_vec();
    plant.extend([("theta_1_0", real(start[0])), ("theta_2_0", real(start[1])), ("theta_3_0", real(start[2]))]);
    let components: Vec<(&str, &str, Bindings)> = vec![
        ("reference", "Planner3", &reference),
        ("plant", "RigidArm3", &plant),
        ("ctpd", "ComputedTorquePd3", &arm),
        ("sensors", "JointSensors3", &[("seed", P::Integer(1))]),
        ("fdi", "EkfFdi3", &arm),
    ];
    let mut e = experiment(
        "fdi3_rigid",
        "The three-joint FDI bank in the loop: Planner3 (quintic) -> CT-PD -> rigid three-link arm with gravity, encoders and tachometers -> EkfFdi3 -> CT-PD",
        4.0,
        1e-3,
        &components,
        dir,
    );
    let mut s = e.system;
    for j in 1..=3 {
        s = sensed_joint(s, j).connect(&format!("ctpd.tau_{j}"), &format!("plant.tau_{j}"));
    }
    e.system = s;
    e
}

/// The three-link arm (RigidArm3 defaults: 20, 15, 10 kg × 0.8 m, here with gravity) under a
/// three-joint controller (instance `ctpd`) toward constant references set on its inputs
/// (`--set ctpd.y_r_1=...`): the three-joint controllers' closed loops (issue #18).
fn rigid3(dir: &Path, name: &str, controller: &str, comment: &'static str) -> Experiment {
    let arm = [("g", real(9.81))];
    let components: Vec<(&str, &str, Bindings)> = vec![("plant", "RigidArm3", &arm), ("ctpd", controller, &arm)];
    let mut e = experiment(name, comment, 2.0, 1e-3, &components, dir);
    let mut s = e.system;
    for j in 1..=3 {
        s = s
            .connect(&format!("plant.theta_{j}"), &format!("ctpd.y_{j}"))
            .connect(&format!("plant.theta_{j}_dot"), &format!("ctpd.y_{j}_dot"))
            .connect(&format!("ctpd.tau_{j}"), &format!("plant.tau_{j}"));
    }
    e.system = s;
    e
}

/// The time-optimal plan replanned when a joint loses capacity (issue #17): the two-link arm
/// with gravity (one binding list for the arm, the controller's model and the planner), CT-PD,
/// two hydraulic joints (2100 N.m per actuator), their capacity and lock flags into the planner. `quintic` is the fixed-duration reference of the same length, for the
/// comparison run (`--set reference.profile=quintic`).
fn planner_replan(dir: &Path, slew23: &[(&str, P)]) -> Experiment {
    // Four times the FDI example's links (100 kg x 1 m, 60 kg x 0.8 m): holding it level takes
    // 1314 N.m at joint 1, within one 2100 N.m actuator.
    let arm = [("m_1", real(100.0)), ("m_2", real(60.0)), ("g", real(9.81))];
    let mut reference: Vec<(&str, P)> = slew23.iter().filter(|(n, _)| *n != "profile" && *n != "duration").cloned().collect();
    reference.extend(arm.iter().cloned());
    reference.extend([
        ("profile", item("time_optimal")),
        ("duration", real(PLANNER_REPLAN_QUINTIC)),
        ("t_start", real(0.5)),
        ("between_grid_safe", P::Boolean(true)),
        ("segments", P::Integer(400)),
        // The drives' ratings above one actuator's 2100 N.m: the hydraulic capacity binds.
        ("tau_max_1", real(3000.0)),
        ("tau_max_2", real(600.0)),
        // The valves' flow: D_m θ̇ within what a valve passes against the load pressure.
        ("velocity_max_1", real(0.8)),
        ("velocity_max_2", real(0.8)),
    ]);

    let (joint1, joint2) = ([("J_load", real(154.0))], [("J_load", real(12.8))]);
    let components: Vec<(&str, &str, Bindings)> = vec![
        ("reference", "Planner", &reference),
        ("plant", "RigidArm2", &arm),
        ("ctpd", "ComputedTorquePd", &arm),
        ("joint1", "HydraulicJoint", &joint1),
        ("joint2", "HydraulicJoint", &joint2),
    ];
    let mut e = experiment(
        "planner_replan",
        "Time-optimal plan replanned when joint 1 loses an actuator: Planner (time_optimal) -> CT-PD -> two hydraulic joints (420 N.m per actuator) -> rigid two-link arm with gravity; capacity and lock flags back to the planner",
        3.0,
        1e-3,
        &components,
        dir,
    );
    let mut s = two_joint_loop(e.system, "ctpd");
    for j in 1..=2 {
        s = s
            .connect(&format!("ctpd.tau_{j}"), &format!("joint{j}.torque_command"))
            .connect(&format!("joint{j}.torque"), &format!("plant.tau_{j}"))
            .connect(&format!("plant.theta_{j}_dot"), &format!("joint{j}.theta_dot"))
            .connect(&format!("plant.theta_{j}"), &format!("ctpd.y_{j}"))
            .connect(&format!("plant.theta_{j}_dot"), &format!("ctpd.y_{j}_dot"))
            .connect(&format!("joint{j}.capacity"), &format!("reference.available_torque_{j}"))
            .connect(&format!("joint{j}.locked"), &format!("reference.locked_{j}"));
    }
    e.system = s;
    e
}

/// The quintic of the comparison run lasts as long as the healthy time-optimal plan [s].
const PLANNER_REPLAN_QUINTIC: f64 = 0.59;

/// Write every experiment's SSD into `dir`; with `check`, only compare and list what differs.
pub fn write(dir: &Path, check: bool) -> anyhow::Result<Vec<String>> {
    let mut differing = Vec::new();
    for e in all(dir) {
        let text = e.system.to_ssd()?;
        // The comment goes after the XML declaration.
        let (declaration, rest) = text.split_once('\n').unwrap_or((&text, ""));
        let text = format!("{declaration}\n<!-- {} -->\n{rest}", e.comment);
        let path = dir.join(format!("{}.ssd", e.system.name));
        if check {
            if std::fs::read_to_string(&path).unwrap_or_default() != text {
                differing.push(path.display().to_string());
            }
        } else {
            std::fs::write(&path, text)?;
            println!("{}", path.display());
        }
    }
    Ok(differing)
}
