<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Planner" instantiationToken="{bf74f9d1-5143-b187-d0c2-e4d8df50493b}" description="Point-to-point joint references: step, cubic or quintic, two joints" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Planner" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Profile" description="Shape of the point-to-point reference">
      <Item name="step" value="0" description="jump to the goal at t_start"/>
      <Item name="cubic" value="3" description="clamped cubic 3u^2 - 2u^3: zero end rates"/>
      <Item name="quintic" value="5" description="10u^3 - 15u^4 + 6u^5: zero end rates and accelerations"/>
      <Item name="time_optimal" value="10" description="fastest motion along the path under the torque limits, replanned when they drop"/>
    </EnumerationType>
    <EnumerationType name="PlanStatus" description="State of the time-optimal plan">
      <Item name="tracking" value="0" description="following the first plan"/>
      <Item name="replanned" value="1" description="following a plan made after a limit dropped or a joint locked"/>
      <Item name="cannot_stop" value="2" description="braking: the arm can no longer stop at the goal within the limits"/>
      <Item name="infeasible" value="3" description="no motion keeps the limits: the reference holds where it is"/>
      <Item name="done" value="4" description="at rest at the goal"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="start_1" valueReference="1" description="Reference of joint 1 before t_start" causality="parameter" variability="fixed" initial="exact" start="0" min="-100" max="100"/>
    <Float64 name="goal_1" valueReference="2" description="Reference of joint 1 from t_start + duration on" causality="parameter" variability="fixed" initial="exact" start="1" min="-100" max="100"/>
    <Float64 name="start_2" valueReference="3" description="Reference of joint 2 before t_start" causality="parameter" variability="fixed" initial="exact" start="0" min="-100" max="100"/>
    <Float64 name="goal_2" valueReference="4" description="Reference of joint 2 from t_start + duration on" causality="parameter" variability="fixed" initial="exact" start="1" min="-100" max="100"/>
    <Float64 name="t_start" valueReference="5" description="Start of the motion" causality="parameter" variability="fixed" initial="exact" start="0" unit="s" min="0" max="1000000"/>
    <Float64 name="duration" valueReference="6" description="Duration of the motion (ignored by the step)" causality="parameter" variability="fixed" initial="exact" start="2" unit="s" min="0.001" max="1000000"/>
    <Enumeration name="profile" valueReference="7" description="Shape of the reference from start to goal" causality="parameter" variability="fixed" initial="exact" declaredType="Profile" start="5"/>
    <Float64 name="m_1" valueReference="8" description="Arm (time_optimal; the RigidArm2 names): mass of link 1" causality="parameter" variability="fixed" initial="exact" start="25" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_1" valueReference="9" description="Arm (time_optimal; the RigidArm2 names): length of link 1" causality="parameter" variability="fixed" initial="exact" start="1" unit="m" min="0.001" max="100"/>
    <Float64 name="lc_1" valueReference="10" description="Arm (time_optimal; the RigidArm2 names): centre of mass of link 1 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.5" unit="m" min="0" max="100"/>
    <Float64 name="I_1" valueReference="11" description="Arm (time_optimal; the RigidArm2 names): inertia of link 1 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="2.0833333333333335" unit="kg.m2" min="1e-6" max="10000"/>
    <Float64 name="b_1" valueReference="12" description="Arm (time_optimal; the RigidArm2 names): viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="m_2" valueReference="13" description="Arm (time_optimal; the RigidArm2 names): mass of link 2" causality="parameter" variability="fixed" initial="exact" start="15" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_2" valueReference="14" description="Arm (time_optimal; the RigidArm2 names): length of link 2" causality="parameter" variability="fixed" initial="exact" start="0.8" unit="m" min="0.001" max="100"/>
    <Float64 name="lc_2" valueReference="15" description="Arm (time_optimal; the RigidArm2 names): centre of mass of link 2 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.4" unit="m" min="0" max="100"/>
    <Float64 name="I_2" valueReference="16" description="Arm (time_optimal; the RigidArm2 names): inertia of link 2 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.8000000000000002" unit="kg.m2" min="1e-6" max="10000"/>
    <Float64 name="b_2" valueReference="17" description="Arm (time_optimal; the RigidArm2 names): viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="g" valueReference="18" description="Arm (time_optimal; the RigidArm2 names): gravity along -y of the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact" start="0" unit="m/s2" min="-100" max="100"/>
    <Boolean name="uniform_links" valueReference="19" description="Links are uniform rods: lc_i = l_i/2, I_i = m_i l_i^2/12" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="torque_margin" valueReference="20" description="Fraction of each torque limit the plan may use (the rest is the feedback's)" causality="parameter" variability="fixed" initial="exact" start="0.9" min="0.01" max="1"/>
    <Int32 name="segments" valueReference="21" description="Path segments of the time-optimal plan" causality="parameter" variability="fixed" initial="exact" start="200" min="1" max="100000"/>
    <Boolean name="between_grid_safe" valueReference="22" description="Keep the limits between grid points too" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Int32 name="via_count" valueReference="23" description="Via points of the path (0-2; 0: the straight line)" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="2"/>
    <Float64 name="via_1_1" valueReference="24" description="Via point 1, joint 1" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad" min="-100" max="100"/>
    <Float64 name="via_1_2" valueReference="25" description="Via point 1, joint 2" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad" min="-100" max="100"/>
    <Float64 name="via_2_1" valueReference="26" description="Via point 2, joint 1" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad" min="-100" max="100"/>
    <Float64 name="via_2_2" valueReference="27" description="Via point 2, joint 2" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad" min="-100" max="100"/>
    <Float64 name="tau_max_1" valueReference="28" description="Torque limit of joint 1" causality="parameter" variability="fixed" initial="exact" start="1000" unit="N.m" min="0.001" max="10000000"/>
    <Float64 name="velocity_max_1" valueReference="29" description="Speed limit of joint 1 (0: none)" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad/s" min="0" max="1000"/>
    <Float64 name="available_torque_1" valueReference="30" description="Torque joint 1 can deliver now (HydraulicJoint.capacity)" causality="input" variability="continuous" start="1000000000" unit="N.m"/>
    <Boolean name="locked_1" valueReference="31" description="Joint 1 is locked by its brake" causality="input" variability="discrete" start="false"/>
    <Float64 name="tau_max_2" valueReference="32" description="Torque limit of joint 2" causality="parameter" variability="fixed" initial="exact" start="1000" unit="N.m" min="0.001" max="10000000"/>
    <Float64 name="velocity_max_2" valueReference="33" description="Speed limit of joint 2 (0: none)" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad/s" min="0" max="1000"/>
    <Float64 name="available_torque_2" valueReference="34" description="Torque joint 2 can deliver now (HydraulicJoint.capacity)" causality="input" variability="continuous" start="1000000000" unit="N.m"/>
    <Boolean name="locked_2" valueReference="35" description="Joint 2 is locked by its brake" causality="input" variability="discrete" start="false"/>
    <Float64 name="y_r_1" valueReference="36" description="Reference of joint 1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y_r_1_dot" valueReference="37" description="Rate of the reference of joint 1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y_r_1_ddot" valueReference="38" description="Acceleration of the reference of joint 1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="tau_ff_1" valueReference="39" description="Torque of the reference motion at joint 1 (time_optimal)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="y_r_2" valueReference="40" description="Reference of joint 2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y_r_2_dot" valueReference="41" description="Rate of the reference of joint 2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y_r_2_ddot" valueReference="42" description="Acceleration of the reference of joint 2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="tau_ff_2" valueReference="43" description="Torque of the reference motion at joint 2 (time_optimal)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="plan_duration" valueReference="44" description="Duration of the plan in use (time_optimal)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Int32 name="replans" valueReference="45" description="Replans so far (time_optimal)" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="status" valueReference="46" description="State of the time-optimal plan" causality="output" variability="discrete" initial="calculated" declaredType="PlanStatus"/>
    <Boolean name="replan" valueReference="47" description="Replan when a joint's capacity drops or it locks (off: the plans stay those for the arm as it started)" causality="parameter" variability="fixed" initial="exact" start="true"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="43" dependencies=""/>
    <Output valueReference="44" dependencies=""/>
    <Output valueReference="45" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
  </ModelStructure>
</fmiModelDescription>
