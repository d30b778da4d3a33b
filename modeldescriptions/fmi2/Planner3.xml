<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Planner3" guid="{e1972969-1bb1-6099-3806-dbb7cddac1ae}" description="Point-to-point joint references: step, cubic, quintic or time-optimal with replanning" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Planner3" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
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
    <SimpleType name="Profile" description="Shape of the point-to-point reference">
      <Enumeration>
        <Item name="step" value="0" description="jump to the goal at t_start"/>
        <Item name="cubic" value="3" description="clamped cubic 3u^2 - 2u^3: zero end rates"/>
        <Item name="quintic" value="5" description="10u^3 - 15u^4 + 6u^5: zero end rates and accelerations"/>
        <Item name="time_optimal" value="10" description="fastest motion along the path under the torque limits, replanned when they drop"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="PlanStatus" description="State of the time-optimal plan">
      <Enumeration>
        <Item name="tracking" value="0" description="following the first plan"/>
        <Item name="replanned" value="1" description="following a plan made after a limit dropped or a joint locked"/>
        <Item name="cannot_stop" value="2" description="braking: the arm can no longer stop at the goal within the limits"/>
        <Item name="infeasible" value="3" description="no motion keeps the limits: the reference holds where it is"/>
        <Item name="done" value="4" description="at rest at the goal"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="GoalSource" description="Where the time-optimal goal comes from">
      <Enumeration>
        <Item name="joints" value="0" description="the parameters goal_i, one motion"/>
        <Item name="task" value="1" description="tip goals from the inputs goal_x, goal_y, goal_index (a Task FMU), three links"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="start_1" valueReference="1" description="Reference of joint 1 before t_start" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="goal_1" valueReference="2" description="Reference of joint 1 from t_start + duration on" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="start_2" valueReference="3" description="Reference of joint 2 before t_start" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="goal_2" valueReference="4" description="Reference of joint 2 from t_start + duration on" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="start_3" valueReference="5" description="Reference of joint 3 before t_start" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="goal_3" valueReference="6" description="Reference of joint 3 from t_start + duration on" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="t_start" valueReference="7" description="Start of the motion" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="s" min="0" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="duration" valueReference="8" description="Duration of the motion (ignored by the step)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2" unit="s" min="0.001" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="profile" valueReference="9" description="Shape of the reference from start to goal" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Profile" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="m_1" valueReference="10" description="Arm (time_optimal; the RigidArm3 names): mass of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="20" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_1" valueReference="11" description="Arm (time_optimal; the RigidArm3 names): length of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="lc_1" valueReference="12" description="Arm (time_optimal; the RigidArm3 names): centre of mass of link 1 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="I_1" valueReference="13" description="Arm (time_optimal; the RigidArm3 names): inertia of link 1 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0666666666666669" unit="kg.m2" min="1e-6" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="b_1" valueReference="14" description="Arm (time_optimal; the RigidArm3 names): viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="m_2" valueReference="15" description="Arm (time_optimal; the RigidArm3 names): mass of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="15" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_2" valueReference="16" description="Arm (time_optimal; the RigidArm3 names): length of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="lc_2" valueReference="17" description="Arm (time_optimal; the RigidArm3 names): centre of mass of link 2 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="I_2" valueReference="18" description="Arm (time_optimal; the RigidArm3 names): inertia of link 2 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8000000000000002" unit="kg.m2" min="1e-6" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="b_2" valueReference="19" description="Arm (time_optimal; the RigidArm3 names): viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="m_3" valueReference="20" description="Arm (time_optimal; the RigidArm3 names): mass of link 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="10" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_3" valueReference="21" description="Arm (time_optimal; the RigidArm3 names): length of link 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="lc_3" valueReference="22" description="Arm (time_optimal; the RigidArm3 names): centre of mass of link 3 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="I_3" valueReference="23" description="Arm (time_optimal; the RigidArm3 names): inertia of link 3 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5333333333333334" unit="kg.m2" min="1e-6" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="b_3" valueReference="24" description="Arm (time_optimal; the RigidArm3 names): viscous friction of joint 3 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="25" description="Arm (time_optimal; the RigidArm3 names): gravity along -y of the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s2" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="uniform_links" valueReference="26" description="Links are uniform rods: lc_i = l_i/2, I_i = m_i l_i^2/12" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="torque_margin" valueReference="27" description="Fraction of each torque limit the plan may use (the rest is the feedback's)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.9" min="0.01" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="segments" valueReference="28" description="Path segments of the time-optimal plan" causality="parameter" variability="fixed" initial="exact">
      <Integer start="200" min="1" max="100000"/>
    </ScalarVariable>
    <ScalarVariable name="between_grid_safe" valueReference="29" description="Keep the limits between grid points too" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="via_count" valueReference="30" description="Via points of the path (0-2; 0: the straight line)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0" min="0" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="via_1_1" valueReference="31" description="Via point 1, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="via_1_2" valueReference="32" description="Via point 1, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="via_1_3" valueReference="33" description="Via point 1, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="via_2_1" valueReference="34" description="Via point 2, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="via_2_2" valueReference="35" description="Via point 2, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="via_2_3" valueReference="36" description="Via point 2, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max_1" valueReference="37" description="Torque limit of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="1000" unit="N.m" min="0.001" max="10000000"/>
    </ScalarVariable>
    <ScalarVariable name="velocity_max_1" valueReference="38" description="Speed limit of joint 1 (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="0" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="available_torque_1" valueReference="39" description="Torque joint 1 can deliver now (HydraulicJoint.capacity)" causality="input" variability="continuous">
      <Real start="1000000000" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="locked_1" valueReference="40" description="Joint 1 is locked by its brake" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max_2" valueReference="41" description="Torque limit of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="1000" unit="N.m" min="0.001" max="10000000"/>
    </ScalarVariable>
    <ScalarVariable name="velocity_max_2" valueReference="42" description="Speed limit of joint 2 (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="0" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="available_torque_2" valueReference="43" description="Torque joint 2 can deliver now (HydraulicJoint.capacity)" causality="input" variability="continuous">
      <Real start="1000000000" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="locked_2" valueReference="44" description="Joint 2 is locked by its brake" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max_3" valueReference="45" description="Torque limit of joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="1000" unit="N.m" min="0.001" max="10000000"/>
    </ScalarVariable>
    <ScalarVariable name="velocity_max_3" valueReference="46" description="Speed limit of joint 3 (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="0" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="available_torque_3" valueReference="47" description="Torque joint 3 can deliver now (HydraulicJoint.capacity)" causality="input" variability="continuous">
      <Real start="1000000000" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="locked_3" valueReference="48" description="Joint 3 is locked by its brake" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_1" valueReference="49" description="Reference of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_1_dot" valueReference="50" description="Rate of the reference of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_1_ddot" valueReference="51" description="Acceleration of the reference of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="tau_ff_1" valueReference="52" description="Torque of the reference motion at joint 1 (time_optimal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_2" valueReference="53" description="Reference of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_2_dot" valueReference="54" description="Rate of the reference of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_2_ddot" valueReference="55" description="Acceleration of the reference of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="tau_ff_2" valueReference="56" description="Torque of the reference motion at joint 2 (time_optimal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_3" valueReference="57" description="Reference of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_3_dot" valueReference="58" description="Rate of the reference of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_3_ddot" valueReference="59" description="Acceleration of the reference of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="tau_ff_3" valueReference="60" description="Torque of the reference motion at joint 3 (time_optimal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="plan_duration" valueReference="61" description="Duration of the plan in use (time_optimal)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="replans" valueReference="62" description="Replans so far (time_optimal)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="status" valueReference="63" description="State of the time-optimal plan" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="PlanStatus"/>
    </ScalarVariable>
    <ScalarVariable name="replan" valueReference="64" description="Replan when a joint's capacity drops or it locks (off: the plans stay those for the arm as it started)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="goal_source" valueReference="65" description="Where the time-optimal goal comes from" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="GoalSource" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="goal_x" valueReference="66" description="Tip goal, x (goal_source = task; Task.goal_x)" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="goal_y" valueReference="67" description="Tip goal, y (Task.goal_y)" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="goal_index" valueReference="68" description="Which goal (Task.active): a new value starts a motion to it; 0: none" causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y_1" valueReference="69" description="Measured angle of joint 1 (task goals: where it locked)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="y_2" valueReference="70" description="Measured angle of joint 2 (task goals: where it locked)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="y_3" valueReference="71" description="Measured angle of joint 3 (task goals: where it locked)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
