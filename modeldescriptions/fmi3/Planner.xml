<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Planner" instantiationToken="{4e8d938e-9545-e413-5bc4-9906d00238d9}" description="Point-to-point joint references: step, cubic or quintic, two joints" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Planner" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Profile" description="Shape of the point-to-point reference">
      <Item name="step" value="0" description="jump to the goal at t_start"/>
      <Item name="cubic" value="3" description="clamped cubic 3u^2 - 2u^3: zero end rates"/>
      <Item name="quintic" value="5" description="10u^3 - 15u^4 + 6u^5: zero end rates and accelerations"/>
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
    <Float64 name="start_1" valueReference="1" description="Reference of joint 1 before t_start" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Float64 name="goal_1" valueReference="2" description="Reference of joint 1 from t_start + duration on" causality="parameter" variability="fixed" initial="exact" start="1"/>
    <Float64 name="start_2" valueReference="3" description="Reference of joint 2 before t_start" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Float64 name="goal_2" valueReference="4" description="Reference of joint 2 from t_start + duration on" causality="parameter" variability="fixed" initial="exact" start="1"/>
    <Float64 name="t_start" valueReference="5" description="Start of the motion" causality="parameter" variability="fixed" initial="exact" start="0" unit="s"/>
    <Float64 name="duration" valueReference="6" description="Duration of the motion (ignored by the step)" causality="parameter" variability="fixed" initial="exact" start="2" unit="s"/>
    <Enumeration name="profile" valueReference="7" description="Shape of the reference from start to goal" causality="parameter" variability="fixed" initial="exact" declaredType="Profile" start="5"/>
    <Float64 name="y_r_1" valueReference="8" description="Reference of joint 1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y_r_1_dot" valueReference="9" description="Rate of the reference of joint 1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y_r_1_ddot" valueReference="10" description="Acceleration of the reference of joint 1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y_r_2" valueReference="11" description="Reference of joint 2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y_r_2_dot" valueReference="12" description="Rate of the reference of joint 2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="y_r_2_ddot" valueReference="13" description="Acceleration of the reference of joint 2" causality="output" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
  </ModelStructure>
</fmiModelDescription>
