<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="JointSensors3" guid="{803d0716-d09e-c4b0-2889-62cd4144ce1d}" description="Encoder and tachometer on each joint of the three-link arm: seeded noise, quantisation, switchable faults" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="JointSensors3" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="SensorFault" description="Fault of a joint sensor">
      <Enumeration>
        <Item name="none" value="0" description="healthy"/>
        <Item name="stuck" value="1" description="holds its last reading"/>
        <Item name="zero" value="2" description="reads zero"/>
        <Item name="bias_jump" value="3" description="adds fault_bias to the reading"/>
        <Item name="noise_increase" value="4" description="noise multiplied by fault_noise_gain"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.002"/>
  <ModelVariables>
    <ScalarVariable name="seed" valueReference="1" description="Seed of the noise generator (same seed, same run)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <ScalarVariable name="resolution" valueReference="2" description="Encoder resolution per count (0: not quantised)" causality="parameter" variability="fixed" initial="exact">
      <Real start="9.587379924285257e-5" unit="rad" min="0" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_1_noise" valueReference="3" description="Standard deviation of the encoder 1 noise" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="rad" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_1_bias" valueReference="4" description="Constant bias of the encoder 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_1_fault_bias" valueReference="5" description="Bias added by fault 3 of the encoder 1" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_1_fault_noise_gain" valueReference="6" description="Noise factor of fault 4 of the encoder 1" causality="parameter" variability="tunable" initial="exact">
      <Real start="10" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="fault_encoder_1" valueReference="7" description="Fault of the encoder 1" causality="input" variability="discrete">
      <Enumeration declaredType="SensorFault" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tach_1_noise" valueReference="8" description="Standard deviation of the tach 1 noise" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="rad/s" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="tach_1_bias" valueReference="9" description="Constant bias of the tach 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="tach_1_fault_bias" valueReference="10" description="Bias added by fault 3 of the tach 1" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="tach_1_fault_noise_gain" valueReference="11" description="Noise factor of fault 4 of the tach 1" causality="parameter" variability="tunable" initial="exact">
      <Real start="10" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="fault_tach_1" valueReference="12" description="Fault of the tach 1" causality="input" variability="discrete">
      <Enumeration declaredType="SensorFault" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_2_noise" valueReference="13" description="Standard deviation of the encoder 2 noise" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="rad" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_2_bias" valueReference="14" description="Constant bias of the encoder 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_2_fault_bias" valueReference="15" description="Bias added by fault 3 of the encoder 2" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_2_fault_noise_gain" valueReference="16" description="Noise factor of fault 4 of the encoder 2" causality="parameter" variability="tunable" initial="exact">
      <Real start="10" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="fault_encoder_2" valueReference="17" description="Fault of the encoder 2" causality="input" variability="discrete">
      <Enumeration declaredType="SensorFault" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tach_2_noise" valueReference="18" description="Standard deviation of the tach 2 noise" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="rad/s" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="tach_2_bias" valueReference="19" description="Constant bias of the tach 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="tach_2_fault_bias" valueReference="20" description="Bias added by fault 3 of the tach 2" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="tach_2_fault_noise_gain" valueReference="21" description="Noise factor of fault 4 of the tach 2" causality="parameter" variability="tunable" initial="exact">
      <Real start="10" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="fault_tach_2" valueReference="22" description="Fault of the tach 2" causality="input" variability="discrete">
      <Enumeration declaredType="SensorFault" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_3_noise" valueReference="23" description="Standard deviation of the encoder 3 noise" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="rad" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_3_bias" valueReference="24" description="Constant bias of the encoder 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_3_fault_bias" valueReference="25" description="Bias added by fault 3 of the encoder 3" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_3_fault_noise_gain" valueReference="26" description="Noise factor of fault 4 of the encoder 3" causality="parameter" variability="tunable" initial="exact">
      <Real start="10" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="fault_encoder_3" valueReference="27" description="Fault of the encoder 3" causality="input" variability="discrete">
      <Enumeration declaredType="SensorFault" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tach_3_noise" valueReference="28" description="Standard deviation of the tach 3 noise" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="rad/s" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="tach_3_bias" valueReference="29" description="Constant bias of the tach 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="tach_3_fault_bias" valueReference="30" description="Bias added by fault 3 of the tach 3" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.1" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="tach_3_fault_noise_gain" valueReference="31" description="Noise factor of fault 4 of the tach 3" causality="parameter" variability="tunable" initial="exact">
      <Real start="10" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="fault_tach_3" valueReference="32" description="Fault of the tach 3" causality="input" variability="discrete">
      <Enumeration declaredType="SensorFault" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1" valueReference="33" description="True angle of joint 1" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_dot" valueReference="34" description="True rate of joint 1" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2" valueReference="35" description="True angle of joint 2" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_dot" valueReference="36" description="True rate of joint 2" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="theta_3" valueReference="37" description="True angle of joint 3" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_3_dot" valueReference="38" description="True rate of joint 3" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_1" valueReference="39" description="Encoder reading of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tach_1" valueReference="40" description="Tachometer reading of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_2" valueReference="41" description="Encoder reading of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tach_2" valueReference="42" description="Tachometer reading of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_3" valueReference="43" description="Encoder reading of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tach_3" valueReference="44" description="Tachometer reading of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
