<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Gain" instantiationToken="{5a51623c-dcbe-0cd3-aa60-6c93cd0621aa}" description="Test FMU: y = k u with direct feedthrough, and hooks that fail or panic a step" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Gain" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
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
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="k" valueReference="1" description="Gain" causality="parameter" variability="tunable" initial="exact" start="1" min="-1000000000000" max="1000000000000"/>
    <Float64 name="fail_at_time" valueReference="2" description="A step starting at or after this time returns an error; negative: never" causality="parameter" variability="fixed" initial="exact" start="-1" unit="s" min="-1000000000" max="1000000000"/>
    <Float64 name="panic_at_time" valueReference="3" description="A step starting at or after this time panics in the model; negative: never" causality="parameter" variability="fixed" initial="exact" start="-1" unit="s" min="-1000000000" max="1000000000"/>
    <Float64 name="u" valueReference="4" description="Input" causality="input" variability="continuous" start="0"/>
    <Float64 name="y" valueReference="5" description="Output k u" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="exit_at_time" valueReference="6" description="A step starting at or after this time calls exit(0), ending the host; negative: never" causality="parameter" variability="fixed" initial="exact" start="-1" unit="s" min="-1000000000" max="1000000000"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="4"/>
    <InitialUnknown valueReference="5"/>
  </ModelStructure>
</fmiModelDescription>
