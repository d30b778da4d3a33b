"""Writes the report's experiments as SSP 1.0 system files (run: python systems/make_systems.py).
The FMU sources are the packaged FMI 2.0 FMUs (`make fmus`), relative to this folder."""
from pathlib import Path

HERE = Path(__file__).resolve().parent
ANNOTATION = "org.self-repairing-arm.harness"


def component(name, fmu, params):
    text = f'      <ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" source="../dist/fmi2/{fmu}.fmu">\n'
    if params:
        text += ('        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>'
                 f'<ssv:ParameterSet version="1.0" name="{name}"><ssv:Parameters>\n')
        for key, value in params.items():
            kind = "Integer" if isinstance(value, int) and not isinstance(value, bool) else "Boolean" if isinstance(value, bool) else "Real"
            literal = str(value).lower() if isinstance(value, bool) else repr(value)
            text += f'          <ssv:Parameter name="{key}"><ssv:{kind} value="{literal}"/></ssv:Parameter>\n'
        text += '        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>\n'
    return text + "      </ssd:Component>\n"


def write(name, comment, components, connections, stop, step=1e-3):
    text = ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
            'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
            f'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="{name}">\n'
            f"  <!-- {comment} -->\n  <ssd:System name=\"{name}\">\n    <ssd:Elements>\n")
    text += "".join(component(*c) for c in components)
    text += "    </ssd:Elements>\n    <ssd:Connections>\n"
    for start, end in connections:
        (e1, c1), (e2, c2) = start.split("."), end.split(".")
        text += f'      <ssd:Connection startElement="{e1}" startConnector="{c1}" endElement="{e2}" endConnector="{c2}"/>\n'
    text += ("    </ssd:Connections>\n  </ssd:System>\n"
             f'  <ssd:DefaultExperiment startTime="0" stopTime="{stop}">\n'
             f'    <ssd:Annotations><ssc:Annotation type="{ANNOTATION}"><Harness stepSize="{step}"/></ssc:Annotation></ssd:Annotations>\n'
             "  </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n")
    (HERE / f"{name}.ssd").write_text(text)


def feedback(controller, output, velocity, command, plant_input, references):
    """Reference -> controller, plant output -> controller, controller -> plant."""
    links = [(f"reference.{r}", f"{controller}.{r}") for r in references]
    links += [(f"plant.{output}", f"{controller}.y_1"), (f"plant.{velocity}", f"{controller}.y_1_dot"), (f"{controller}.{command}", f"plant.{plant_input}")]
    return links


step_reference = ("reference", "Planner", {"profile": 0, "goal_1": 1.0})
write("example1_pd", "SAND97-0522 Example 1: PD (EQ 20, Table 3) on the two masses, step of the midpoint reference x1 to 1 m",
      [step_reference, ("plant", "TwoMass", {}), ("pd", "Pd", {})],
      feedback("pd", "x1", "x1_dot", "u_1", "F", ["y_r_1", "y_r_1_dot"]), 20)
write("example1_ofsmc", "SAND97-0522 Example 1: OFSMC (EQ 4, 9 corrected; Table 3 with A positive) on the two masses, boundary layer phi = 0.5",
      [step_reference, ("plant", "TwoMass", {}), ("ofsmc", "Ofsmc", {"design": 1, "phi": 0.5})],
      feedback("ofsmc", "x1", "x1_dot", "u_1", "F", ["y_r_1", "y_r_1_dot", "y_r_1_ddot"]), 20)
slew = ("reference", "Planner", {"profile": 5, "goal_1": 1.0, "duration": 2.0})
write("example2_ofsmc", "SAND97-0522 Example 2: OFSMC with the report's Table 5 (W, A, free C*), one-mode design model, slew 0 to 1 rad in 2 s",
      [slew, ("plant", "FlexibleBeam", {}),
       ("ofsmc", "Ofsmc", {"design": 2, "W_11": 100.07, "A_11": 100.04, "use_pinv": False, "C_star_11": 0.694, "C_star_21": -0.00651})],
      feedback("ofsmc", "theta", "theta_dot", "u_1", "tau", ["y_r_1", "y_r_1_dot", "y_r_1_ddot"]), 4)
# A consistent design: C B from the rigid-body inertia the printed matrices imply (1/0.1648),
# x_hat = C* y with the pseudo-inverse, re-tuned W, A, phi; 0.1 ms steps, because the printed
# B[1] = 4233.8 rad/s2 per N.m makes any useful gain unstable when sampled at 1 ms.
write("example2_consistent", "SAND97-0522 Example 2 with a consistent OFSMC design: CB = 1/J of the rigid body, pseudo-inverse C*, W = 8, A = 4, phi = 0.3",
      [slew, ("plant", "FlexibleBeam", {}),
       ("ofsmc", "Ofsmc", {"design": 2, "W_11": 8.0, "A_11": 4.0, "phi": 0.3, "cb_override": 6.068})],
      feedback("ofsmc", "theta", "theta_dot", "u_1", "tau", ["y_r_1", "y_r_1_dot", "y_r_1_ddot"]), 4, step=1e-4)
# Example 3: both joints 0 -> 1 rad (joint 2 relative to joint 1), quintic over 2 s.
two_joints = ("reference", "Planner", {"profile": 5, "goal_1": 1.0, "goal_2": 1.0, "duration": 2.0})
two_link_loop = [(f"reference.y_r_{j}{d}", f"ofsmc.y_r_{j}{d}") for j in (1, 2) for d in ("", "_dot", "_ddot")]
two_link_loop += [(f"plant.theta_{j}", f"ofsmc.y_{j}") for j in (1, 2)] + [(f"plant.theta_{j}_dot", f"ofsmc.y_{j}_dot") for j in (1, 2)]
two_link_loop += [(f"ofsmc.u_{j}", f"plant.tau_{j}") for j in (1, 2)]
# Table 7 lists C* as 2 x 4; EQ 7's C* is 4 x 2, its transpose (errata).
table7 = {"design": 3, "W_11": 10.0, "W_22": 10.0, "A_11": 10.0, "A_22": 10.0, "use_pinv": False,
          "C_star_11": 1.153, "C_star_21": 2.83e-06, "C_star_32": 1.105, "C_star_42": 1.06e-04}
write("example3_ofsmc", "SAND97-0522 Example 3: OFSMC with Table 7 (C* transposed) on the re-derived two-link flexible robot, both joints 0 to 1 rad",
      [two_joints, ("plant", "FlexibleTwoLink", {}), ("ofsmc", "Ofsmc", table7)], two_link_loop, 4)
# A consistent design for Example 3: pseudo-inverse C*, C B and C N from the rigid-body joint
# inertia (the modes held), W = 4, A = 2, phi = 0.5.
write("example3_consistent", "SAND97-0522 Example 3 with a consistent OFSMC design: rigid-body C B, pseudo-inverse C*, W = 4, A = 2, phi = 0.5",
      [two_joints, ("plant", "FlexibleTwoLink", {}),
       ("ofsmc", "Ofsmc", {"design": 3, "W_11": 4.0, "W_22": 4.0, "A_11": 2.0, "A_22": 2.0, "phi": 0.5, "rigid_cb": True})],
      two_link_loop, 4)
# The FDI example's manoeuvre: both joints 0 -> 23 degrees, computed torque + PD on the rigid arm
# (sensors, hydraulic joints and the EKF bank join in issues #5 and #6).
slew23 = ("reference", "Planner", {"profile": 5, "goal_1": 0.4014257279586958, "goal_2": 0.4014257279586958, "duration": 3.0})
ct_loop = [(f"reference.y_r_{j}{d}", f"ctpd.y_r_{j}{d}") for j in (1, 2) for d in ("", "_dot", "_ddot")]
ct_loop += [(f"plant.theta_{j}{d}", f"ctpd.y_{j}{d}") for j in (1, 2) for d in ("", "_dot")]
ct_loop += [(f"ctpd.tau_{j}", f"plant.tau_{j}") for j in (1, 2)]
write("fdi_ctpd_rigid", "SAND97-0522 FDI example, healthy: computed torque + PD (Kp = 100, Kd = 20) on the rigid two-link arm, both joints 0 to 23 degrees",
      [slew23, ("plant", "RigidTwoLink", {}), ("ctpd", "ComputedTorquePd", {})], ct_loop, 4)
# The whole FDI-example loop (no FDI yet): planner -> CT-PD -> hydraulic joint x 2 -> rigid arm,
# measured by encoders and tachometers that feed the CT-PD.
hydraulic_loop = [(f"reference.y_r_{j}{d}", f"ctpd.y_r_{j}{d}") for j in (1, 2) for d in ("", "_dot", "_ddot")]
hydraulic_loop += [(f"ctpd.tau_{j}", f"joint{j}.torque_command") for j in (1, 2)]
hydraulic_loop += [(f"joint{j}.torque", f"plant.tau_{j}") for j in (1, 2)]
hydraulic_loop += [(f"plant.theta_{j}_dot", f"joint{j}.theta_dot") for j in (1, 2)]
hydraulic_loop += [(f"plant.theta_{j}{d}", f"sensors.theta_{j}{d}") for j in (1, 2) for d in ("", "_dot")]
hydraulic_loop += [(f"sensors.encoder_{j}", f"ctpd.y_{j}") for j in (1, 2)] + [(f"sensors.tach_{j}", f"ctpd.y_{j}_dot") for j in (1, 2)]
write("fdi_hydraulic", "SAND97-0522 FDI example without FDI: CT-PD, two redundant hydraulic joints, rigid arm, encoders and tachometers; both joints 0 to 23 degrees",
      [slew23, ("plant", "RigidTwoLink", {}), ("ctpd", "ComputedTorquePd", {}),
       ("joint1", "HydraulicJoint", {"J_load": 38.5}), ("joint2", "HydraulicJoint", {"J_load": 3.2}), ("sensors", "JointSensors", {"seed": 1})],
      hydraulic_loop, 4)
# With the EKF bank in the loop: the sensors feed the FDI, the FDI's signals to use feed the
# controller, the joints' delivered torques drive the filters' model.
fdi_loop = [c for c in hydraulic_loop if not c[0].startswith("sensors.")]
fdi_loop += [(f"sensors.{s}_{j}", f"fdi.{s}_{j}") for j in (1, 2) for s in ("encoder", "tach")]
fdi_loop += [(f"joint{j}.torque", f"fdi.tau_{j}") for j in (1, 2)]
fdi_loop += [(f"fdi.use_encoder_{j}", f"ctpd.y_{j}") for j in (1, 2)] + [(f"fdi.use_tach_{j}", f"ctpd.y_{j}_dot") for j in (1, 2)]
write("fdi_ekf", "SAND97-0522 FDI example with the EKF bank in the loop: sensors -> EkfFdi -> CT-PD, two hydraulic joints, rigid arm; both joints 0 to 23 degrees",
      [slew23, ("plant", "RigidTwoLink", {}), ("ctpd", "ComputedTorquePd", {}),
       ("joint1", "HydraulicJoint", {"J_load": 38.5}), ("joint2", "HydraulicJoint", {"J_load": 3.2}), ("sensors", "JointSensors", {"seed": 1}),
       ("fdi", "EkfFdi", {})],
      fdi_loop, 4)

if __name__ == "__main__":
    print("written:", ", ".join(sorted(p.name for p in HERE.glob("*.ssd"))))
