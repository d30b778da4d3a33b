<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ComputedTorquePd" instantiationToken="{21eb7e55-5543-56a0-78a5-42f716fa5c14}" description="Computed-torque cancellation of the rigid two-link dynamics plus PD (SAND97-0522 FDI example)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="ComputedTorquePd" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
    <Float64 name="m_1" valueReference="1" description="Controller model: mass of link 1 (uniform rod)" causality="parameter" variability="fixed" initial="exact" start="25" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_1" valueReference="2" description="Controller model: length of link 1" causality="parameter" variability="fixed" initial="exact" start="1" unit="m" min="0.001" max="100"/>
    <Float64 name="b_1" valueReference="3" description="Controller model: viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="m_2" valueReference="4" description="Controller model: mass of link 2 (uniform rod)" causality="parameter" variability="fixed" initial="exact" start="15" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_2" valueReference="5" description="Controller model: length of link 2" causality="parameter" variability="fixed" initial="exact" start="0.8" unit="m" min="0.001" max="100"/>
    <Float64 name="b_2" valueReference="6" description="Controller model: viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="g" valueReference="7" description="Controller model: gravity in the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact" start="0" unit="m/s2" min="-100" max="100"/>
    <Float64 name="Kp_1" valueReference="8" description="Proportional gain of joint 1" causality="parameter" variability="tunable" initial="exact" start="100" unit="1/s2" min="0" max="10000"/>
    <Float64 name="Kd_1" valueReference="9" description="Derivative gain of joint 1" causality="parameter" variability="tunable" initial="exact" start="20" unit="1/s" min="0" max="200"/>
    <Float64 name="Kp_2" valueReference="10" description="Proportional gain of joint 2" causality="parameter" variability="tunable" initial="exact" start="100" unit="1/s2" min="0" max="10000"/>
    <Float64 name="Kd_2" valueReference="11" description="Derivative gain of joint 2" causality="parameter" variability="tunable" initial="exact" start="20" unit="1/s" min="0" max="200"/>
    <Float64 name="y_1" valueReference="12" description="Measured angle of joint 1" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_1_dot" valueReference="13" description="Measured rate of joint 1" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_2" valueReference="14" description="Measured angle of joint 2" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_2_dot" valueReference="15" description="Measured rate of joint 2" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_1" valueReference="16" description="Reference angle of joint 1" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_r_1_dot" valueReference="17" description="Reference rate of joint 1" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_1_ddot" valueReference="18" description="Reference acceleration of joint 1" causality="input" variability="continuous" start="0" unit="rad/s2"/>
    <Float64 name="y_r_2" valueReference="19" description="Reference angle of joint 2" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_r_2_dot" valueReference="20" description="Reference rate of joint 2" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_2_ddot" valueReference="21" description="Reference acceleration of joint 2" causality="input" variability="continuous" start="0" unit="rad/s2"/>
    <Float64 name="tau_1" valueReference="22" description="Torque command of joint 1" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tau_2" valueReference="23" description="Torque command of joint 2" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="22" dependencies="12 13 14 15 16 17 18 19 20 21"/>
    <Output valueReference="23" dependencies="12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
  </ModelStructure>
</fmiModelDescription>
