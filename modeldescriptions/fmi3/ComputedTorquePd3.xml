<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ComputedTorquePd3" instantiationToken="{9ce9888a-b892-2396-6033-6ba28fe0ad90}" description="Computed-torque cancellation of the planar rigid arm's dynamics plus PD, planner feed-forward as an option" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="ComputedTorquePd3" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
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
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="m_1" valueReference="1" description="Controller model: mass of link 1" causality="parameter" variability="fixed" initial="exact" start="20" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_1" valueReference="2" description="Controller model: length of link 1" causality="parameter" variability="fixed" initial="exact" start="0.8" unit="m" min="0.001" max="100"/>
    <Float64 name="lc_1" valueReference="3" description="Controller model: centre of mass of link 1 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.4" unit="m" min="0" max="100"/>
    <Float64 name="I_1" valueReference="4" description="Controller model: inertia of link 1 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="1.0666666666666669" unit="kg.m2" min="1e-6" max="10000"/>
    <Float64 name="b_1" valueReference="5" description="Controller model: viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="m_2" valueReference="6" description="Controller model: mass of link 2" causality="parameter" variability="fixed" initial="exact" start="15" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_2" valueReference="7" description="Controller model: length of link 2" causality="parameter" variability="fixed" initial="exact" start="0.8" unit="m" min="0.001" max="100"/>
    <Float64 name="lc_2" valueReference="8" description="Controller model: centre of mass of link 2 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.4" unit="m" min="0" max="100"/>
    <Float64 name="I_2" valueReference="9" description="Controller model: inertia of link 2 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.8000000000000002" unit="kg.m2" min="1e-6" max="10000"/>
    <Float64 name="b_2" valueReference="10" description="Controller model: viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="m_3" valueReference="11" description="Controller model: mass of link 3" causality="parameter" variability="fixed" initial="exact" start="10" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_3" valueReference="12" description="Controller model: length of link 3" causality="parameter" variability="fixed" initial="exact" start="0.8" unit="m" min="0.001" max="100"/>
    <Float64 name="lc_3" valueReference="13" description="Controller model: centre of mass of link 3 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.4" unit="m" min="0" max="100"/>
    <Float64 name="I_3" valueReference="14" description="Controller model: inertia of link 3 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.5333333333333334" unit="kg.m2" min="1e-6" max="10000"/>
    <Float64 name="b_3" valueReference="15" description="Controller model: viscous friction of joint 3 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="g" valueReference="16" description="Controller model: gravity along -y of the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact" start="0" unit="m/s2" min="-100" max="100"/>
    <Boolean name="uniform_links" valueReference="17" description="Links are uniform rods: lc_i = l_i/2, I_i = m_i l_i^2/12" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Boolean name="feedforward" valueReference="18" description="Take the planner's torque tau_ff_i instead of the model's for the reference motion" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="y_1" valueReference="19" description="Measured angle of joint 1" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_1_dot" valueReference="20" description="Measured rate of joint 1" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_1" valueReference="21" description="Reference angle of joint 1" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_r_1_dot" valueReference="22" description="Reference rate of joint 1" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_1_ddot" valueReference="23" description="Reference acceleration of joint 1" causality="input" variability="continuous" start="0" unit="rad/s2"/>
    <Float64 name="tau_ff_1" valueReference="24" description="Planner's torque of the reference motion at joint 1" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="y_2" valueReference="25" description="Measured angle of joint 2" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_2_dot" valueReference="26" description="Measured rate of joint 2" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_2" valueReference="27" description="Reference angle of joint 2" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_r_2_dot" valueReference="28" description="Reference rate of joint 2" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_2_ddot" valueReference="29" description="Reference acceleration of joint 2" causality="input" variability="continuous" start="0" unit="rad/s2"/>
    <Float64 name="tau_ff_2" valueReference="30" description="Planner's torque of the reference motion at joint 2" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="y_3" valueReference="31" description="Measured angle of joint 3" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_3_dot" valueReference="32" description="Measured rate of joint 3" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_3" valueReference="33" description="Reference angle of joint 3" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_r_3_dot" valueReference="34" description="Reference rate of joint 3" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_3_ddot" valueReference="35" description="Reference acceleration of joint 3" causality="input" variability="continuous" start="0" unit="rad/s2"/>
    <Float64 name="tau_ff_3" valueReference="36" description="Planner's torque of the reference motion at joint 3" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="Kp_1" valueReference="37" description="Proportional gain of joint 1" causality="parameter" variability="tunable" initial="exact" start="100" unit="1/s2" min="0" max="10000"/>
    <Float64 name="Kd_1" valueReference="38" description="Derivative gain of joint 1" causality="parameter" variability="tunable" initial="exact" start="20" unit="1/s" min="0" max="200"/>
    <Float64 name="Kp_2" valueReference="39" description="Proportional gain of joint 2" causality="parameter" variability="tunable" initial="exact" start="100" unit="1/s2" min="0" max="10000"/>
    <Float64 name="Kd_2" valueReference="40" description="Derivative gain of joint 2" causality="parameter" variability="tunable" initial="exact" start="20" unit="1/s" min="0" max="200"/>
    <Float64 name="Kp_3" valueReference="41" description="Proportional gain of joint 3" causality="parameter" variability="tunable" initial="exact" start="100" unit="1/s2" min="0" max="10000"/>
    <Float64 name="Kd_3" valueReference="42" description="Derivative gain of joint 3" causality="parameter" variability="tunable" initial="exact" start="20" unit="1/s" min="0" max="200"/>
    <Float64 name="tau_1" valueReference="43" description="Torque command of joint 1" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tau_2" valueReference="44" description="Torque command of joint 2" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tau_3" valueReference="45" description="Torque command of joint 3" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="43" dependencies="19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36"/>
    <Output valueReference="44" dependencies="19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36"/>
    <Output valueReference="45" dependencies="19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
    <InitialUnknown valueReference="45"/>
  </ModelStructure>
</fmiModelDescription>
