<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TwoMass" guid="{d5b8ce0d-85da-60fc-8fd1-a6984e841a7e}" description="Two masses joined by a hardening spring and a damper, force on mass 1 (SAND97-0522 Example 1, EQ 15-18)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="TwoMass" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/s">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N/m3">
      <BaseUnit kg="1" m="-2" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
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
    <ScalarVariable name="m1" valueReference="1" description="Mass 1, driven by F (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="m2" valueReference="2" description="Mass 2 (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="C" valueReference="3" description="Damping coefficient between the masses (Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="kg/s" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="K_l" valueReference="4" description="Linear spring constant (EQ 15, Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="8" unit="N/m" min="0" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="K_nl" valueReference="5" description="Cubic hardening spring constant (EQ 15, Table 2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="50" unit="N/m3" min="0" max="100000000"/>
    </ScalarVariable>
    <ScalarVariable name="z1_0" valueReference="6" description="Initial position of mass 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m" min="-10" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="z2_0" valueReference="7" description="Initial position of mass 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m" min="-10" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="z1_dot_0" valueReference="8" description="Initial velocity of mass 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="z2_dot_0" valueReference="9" description="Initial velocity of mass 2 (the report's disturbance case)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="rtol" valueReference="10" description="Relative tolerance of the internal integrator (an importer's tolerance within the range replaces it)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-10" min="1e-12" max="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="F" valueReference="11" description="Force on mass 1 (EQ 15), held over each communication step" causality="input" variability="continuous">
      <Real start="0" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="x1" valueReference="12" description="Midpoint (z1 + z2)/2, the report's 'centre of mass' (EQ 16)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="x1_dot" valueReference="13" description="Rate of x1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="x2" valueReference="14" description="Relative motion z1 - z2 (EQ 17)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="x2_dot" valueReference="15" description="Rate of x2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="z1" valueReference="16" description="Position of mass 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="z2" valueReference="17" description="Position of mass 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="z1_dot" valueReference="18" description="Velocity of mass 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="z2_dot" valueReference="19" description="Velocity of mass 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
