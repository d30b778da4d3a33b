<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Pd" instantiationToken="{97efd856-e7b2-7b28-f06e-e6f24f67ecdc}" description="Proportional-derivative controller, two channels (SAND97-0522 EQ 20)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Pd" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="Kp_1" valueReference="1" description="Proportional gain of channel 1 (EQ 20; Table 3: 5 kg/s2)" causality="parameter" variability="tunable" initial="exact" start="5" min="0" max="10000"/>
    <Float64 name="Kd_1" valueReference="2" description="Derivative gain of channel 1 (EQ 20; Table 3: 7 kg/s)" causality="parameter" variability="tunable" initial="exact" start="7" min="0" max="10000"/>
    <Float64 name="y_1" valueReference="3" description="Measured output y of channel 1" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_1_dot" valueReference="4" description="Rate of y of channel 1" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_r_1" valueReference="5" description="Reference y_r of channel 1" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_r_1_dot" valueReference="6" description="Rate of the reference of channel 1" causality="input" variability="continuous" start="0"/>
    <Float64 name="Kp_2" valueReference="7" description="Proportional gain of channel 2 (EQ 20; Table 3: 5 kg/s2)" causality="parameter" variability="tunable" initial="exact" start="5" min="0" max="10000"/>
    <Float64 name="Kd_2" valueReference="8" description="Derivative gain of channel 2 (EQ 20; Table 3: 7 kg/s)" causality="parameter" variability="tunable" initial="exact" start="7" min="0" max="10000"/>
    <Float64 name="y_2" valueReference="9" description="Measured output y of channel 2" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_2_dot" valueReference="10" description="Rate of y of channel 2" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_r_2" valueReference="11" description="Reference y_r of channel 2" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_r_2_dot" valueReference="12" description="Rate of the reference of channel 2" causality="input" variability="continuous" start="0"/>
    <Float64 name="u_1" valueReference="13" description="Actuator command of channel 1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="u_2" valueReference="14" description="Actuator command of channel 2" causality="output" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="13" dependencies="3 4 5 6"/>
    <Output valueReference="14" dependencies="9 10 11 12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
  </ModelStructure>
</fmiModelDescription>
