<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Gain" guid="{50c2dbc4-4867-a0f8-4fc5-e9fac9ce7f99}" description="Test FMU: y = k u with direct feedthrough, and hooks that fail or panic a step" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Gain" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="k" valueReference="1" description="Gain" causality="parameter" variability="tunable" initial="exact">
      <Real start="1" min="-1000000000000" max="1000000000000"/>
    </ScalarVariable>
    <ScalarVariable name="fail_at_time" valueReference="2" description="A step starting at or after this time returns an error; negative: never" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1" unit="s" min="-1000000000" max="1000000000"/>
    </ScalarVariable>
    <ScalarVariable name="panic_at_time" valueReference="3" description="A step starting at or after this time panics in the model; negative: never" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1" unit="s" min="-1000000000" max="1000000000"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="4" description="Input" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="5" description="Output k u" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="exit_at_time" valueReference="6" description="A step starting at or after this time calls exit(0), ending the host; negative: never" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1" unit="s" min="-1000000000" max="1000000000"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="4"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
