<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="TwoMass" instantiationToken="{1e456419-6df9-74eb-682d-526bce6d9ca5}" description="Two masses joined by a hardening spring and a damper, force on mass 1 (SAND97-0522 Example 1, EQ 15-18)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="TwoMass" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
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
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="m1" valueReference="1" description="Mass 1, driven by F (Table 2)" causality="parameter" variability="fixed" initial="exact" start="1" unit="kg" min="0.001" max="10000"/>
    <Float64 name="m2" valueReference="2" description="Mass 2 (Table 2)" causality="parameter" variability="fixed" initial="exact" start="0.1" unit="kg" min="0.001" max="10000"/>
    <Float64 name="C" valueReference="3" description="Damping coefficient between the masses (Table 2)" causality="parameter" variability="fixed" initial="exact" start="0.2" unit="kg/s" min="0" max="10000"/>
    <Float64 name="K_l" valueReference="4" description="Linear spring constant (EQ 15, Table 2)" causality="parameter" variability="fixed" initial="exact" start="8" unit="N/m" min="0" max="1000000"/>
    <Float64 name="K_nl" valueReference="5" description="Cubic hardening spring constant (EQ 15, Table 2)" causality="parameter" variability="fixed" initial="exact" start="50" unit="N/m3" min="0" max="100000000"/>
    <Float64 name="z1_0" valueReference="6" description="Initial position of mass 1" causality="parameter" variability="fixed" initial="exact" start="0" unit="m" min="-10" max="10"/>
    <Float64 name="z2_0" valueReference="7" description="Initial position of mass 2" causality="parameter" variability="fixed" initial="exact" start="0" unit="m" min="-10" max="10"/>
    <Float64 name="z1_dot_0" valueReference="8" description="Initial velocity of mass 1" causality="parameter" variability="fixed" initial="exact" start="0" unit="m/s" min="-100" max="100"/>
    <Float64 name="z2_dot_0" valueReference="9" description="Initial velocity of mass 2 (the report's disturbance case)" causality="parameter" variability="fixed" initial="exact" start="0" unit="m/s" min="-100" max="100"/>
    <Float64 name="rtol" valueReference="10" description="Relative tolerance of the internal integrator (an importer's tolerance within the range replaces it)" causality="parameter" variability="fixed" initial="exact" start="1e-10" min="1e-12" max="0.005"/>
    <Float64 name="F" valueReference="11" description="Force on mass 1 (EQ 15), held over each communication step" causality="input" variability="continuous" start="0" unit="N"/>
    <Float64 name="x1" valueReference="12" description="Midpoint (z1 + z2)/2, the report's 'centre of mass' (EQ 16)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x1_dot" valueReference="13" description="Rate of x1" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="x2" valueReference="14" description="Relative motion z1 - z2 (EQ 17)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x2_dot" valueReference="15" description="Rate of x2" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="z1" valueReference="16" description="Position of mass 1" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z2" valueReference="17" description="Position of mass 2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z1_dot" valueReference="18" description="Velocity of mass 1" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="z2_dot" valueReference="19" description="Velocity of mass 2" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
  </ModelStructure>
</fmiModelDescription>
