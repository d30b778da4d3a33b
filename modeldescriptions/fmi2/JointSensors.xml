<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="JointSensors" guid="{2a0be81f-01a9-8a7a-d48b-ed1938cc93a3}" description="Encoder and tachometer on two joints: seeded noise, quantisation, switchable faults (SAND97-0522 FDI example)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="JointSensors" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="theta_1" valueReference="23" description="True angle of joint 1" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_dot" valueReference="24" description="True rate of joint 1" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2" valueReference="25" description="True angle of joint 2" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_dot" valueReference="26" description="True rate of joint 2" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_1" valueReference="27" description="Encoder reading of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tach_1" valueReference="28" description="Tachometer reading of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_2" valueReference="29" description="Encoder reading of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tach_2" valueReference="30" description="Tachometer reading of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
