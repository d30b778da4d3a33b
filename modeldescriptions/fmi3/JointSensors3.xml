<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="JointSensors3" instantiationToken="{6b3d64e4-732a-6a12-75e9-4737b7aa0193}" description="Encoder and tachometer on each joint of the three-link arm: seeded noise, quantisation, switchable faults" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="JointSensors3" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="SensorFault" description="Fault of a joint sensor">
      <Item name="none" value="0" description="healthy"/>
      <Item name="stuck" value="1" description="holds its last reading"/>
      <Item name="zero" value="2" description="reads zero"/>
      <Item name="bias_jump" value="3" description="adds fault_bias to the reading"/>
      <Item name="noise_increase" value="4" description="noise multiplied by fault_noise_gain"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.002"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Int32 name="seed" valueReference="1" description="Seed of the noise generator (same seed, same run)" causality="parameter" variability="fixed" initial="exact" start="1" min="0" max="2147483647"/>
    <Float64 name="resolution" valueReference="2" description="Encoder resolution per count (0: not quantised)" causality="parameter" variability="fixed" initial="exact" start="9.587379924285257e-5" unit="rad" min="0" max="0.1"/>
    <Float64 name="encoder_1_noise" valueReference="3" description="Standard deviation of the encoder 1 noise" causality="parameter" variability="fixed" initial="exact" start="0.0001" unit="rad" min="0" max="1"/>
    <Float64 name="encoder_1_bias" valueReference="4" description="Constant bias of the encoder 1" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    <Float64 name="encoder_1_fault_bias" valueReference="5" description="Bias added by fault 3 of the encoder 1" causality="parameter" variability="tunable" initial="exact" start="0.1" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    <Float64 name="encoder_1_fault_noise_gain" valueReference="6" description="Noise factor of fault 4 of the encoder 1" causality="parameter" variability="tunable" initial="exact" start="10" min="0" max="10000"/>
    <Enumeration name="fault_encoder_1" valueReference="7" description="Fault of the encoder 1" causality="input" variability="discrete" declaredType="SensorFault" start="0"/>
    <Float64 name="tach_1_noise" valueReference="8" description="Standard deviation of the tach 1 noise" causality="parameter" variability="fixed" initial="exact" start="0.001" unit="rad/s" min="0" max="100"/>
    <Float64 name="tach_1_bias" valueReference="9" description="Constant bias of the tach 1" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad/s" min="-100" max="100"/>
    <Float64 name="tach_1_fault_bias" valueReference="10" description="Bias added by fault 3 of the tach 1" causality="parameter" variability="tunable" initial="exact" start="0.1" unit="rad/s" min="-100" max="100"/>
    <Float64 name="tach_1_fault_noise_gain" valueReference="11" description="Noise factor of fault 4 of the tach 1" causality="parameter" variability="tunable" initial="exact" start="10" min="0" max="10000"/>
    <Enumeration name="fault_tach_1" valueReference="12" description="Fault of the tach 1" causality="input" variability="discrete" declaredType="SensorFault" start="0"/>
    <Float64 name="encoder_2_noise" valueReference="13" description="Standard deviation of the encoder 2 noise" causality="parameter" variability="fixed" initial="exact" start="0.0001" unit="rad" min="0" max="1"/>
    <Float64 name="encoder_2_bias" valueReference="14" description="Constant bias of the encoder 2" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    <Float64 name="encoder_2_fault_bias" valueReference="15" description="Bias added by fault 3 of the encoder 2" causality="parameter" variability="tunable" initial="exact" start="0.1" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    <Float64 name="encoder_2_fault_noise_gain" valueReference="16" description="Noise factor of fault 4 of the encoder 2" causality="parameter" variability="tunable" initial="exact" start="10" min="0" max="10000"/>
    <Enumeration name="fault_encoder_2" valueReference="17" description="Fault of the encoder 2" causality="input" variability="discrete" declaredType="SensorFault" start="0"/>
    <Float64 name="tach_2_noise" valueReference="18" description="Standard deviation of the tach 2 noise" causality="parameter" variability="fixed" initial="exact" start="0.001" unit="rad/s" min="0" max="100"/>
    <Float64 name="tach_2_bias" valueReference="19" description="Constant bias of the tach 2" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad/s" min="-100" max="100"/>
    <Float64 name="tach_2_fault_bias" valueReference="20" description="Bias added by fault 3 of the tach 2" causality="parameter" variability="tunable" initial="exact" start="0.1" unit="rad/s" min="-100" max="100"/>
    <Float64 name="tach_2_fault_noise_gain" valueReference="21" description="Noise factor of fault 4 of the tach 2" causality="parameter" variability="tunable" initial="exact" start="10" min="0" max="10000"/>
    <Enumeration name="fault_tach_2" valueReference="22" description="Fault of the tach 2" causality="input" variability="discrete" declaredType="SensorFault" start="0"/>
    <Float64 name="encoder_3_noise" valueReference="23" description="Standard deviation of the encoder 3 noise" causality="parameter" variability="fixed" initial="exact" start="0.0001" unit="rad" min="0" max="1"/>
    <Float64 name="encoder_3_bias" valueReference="24" description="Constant bias of the encoder 3" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    <Float64 name="encoder_3_fault_bias" valueReference="25" description="Bias added by fault 3 of the encoder 3" causality="parameter" variability="tunable" initial="exact" start="0.1" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    <Float64 name="encoder_3_fault_noise_gain" valueReference="26" description="Noise factor of fault 4 of the encoder 3" causality="parameter" variability="tunable" initial="exact" start="10" min="0" max="10000"/>
    <Enumeration name="fault_encoder_3" valueReference="27" description="Fault of the encoder 3" causality="input" variability="discrete" declaredType="SensorFault" start="0"/>
    <Float64 name="tach_3_noise" valueReference="28" description="Standard deviation of the tach 3 noise" causality="parameter" variability="fixed" initial="exact" start="0.001" unit="rad/s" min="0" max="100"/>
    <Float64 name="tach_3_bias" valueReference="29" description="Constant bias of the tach 3" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad/s" min="-100" max="100"/>
    <Float64 name="tach_3_fault_bias" valueReference="30" description="Bias added by fault 3 of the tach 3" causality="parameter" variability="tunable" initial="exact" start="0.1" unit="rad/s" min="-100" max="100"/>
    <Float64 name="tach_3_fault_noise_gain" valueReference="31" description="Noise factor of fault 4 of the tach 3" causality="parameter" variability="tunable" initial="exact" start="10" min="0" max="10000"/>
    <Enumeration name="fault_tach_3" valueReference="32" description="Fault of the tach 3" causality="input" variability="discrete" declaredType="SensorFault" start="0"/>
    <Float64 name="theta_1" valueReference="33" description="True angle of joint 1" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="theta_1_dot" valueReference="34" description="True rate of joint 1" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="theta_2" valueReference="35" description="True angle of joint 2" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="theta_2_dot" valueReference="36" description="True rate of joint 2" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="theta_3" valueReference="37" description="True angle of joint 3" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="theta_3_dot" valueReference="38" description="True rate of joint 3" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="encoder_1" valueReference="39" description="Encoder reading of joint 1" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="tach_1" valueReference="40" description="Tachometer reading of joint 1" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="encoder_2" valueReference="41" description="Encoder reading of joint 2" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="tach_2" valueReference="42" description="Tachometer reading of joint 2" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="encoder_3" valueReference="43" description="Encoder reading of joint 3" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="tach_3" valueReference="44" description="Tachometer reading of joint 3" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="43" dependencies=""/>
    <Output valueReference="44" dependencies=""/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
  </ModelStructure>
</fmiModelDescription>
