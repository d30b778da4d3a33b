<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Misbehave" guid="{5d1c0b0e-7a51-4a39-9c67-misbehave002}"
  description="y = u + t until the step at `at`, which misbehaves as `mode` says; the harness's isolation test FMU"
  generationTool="hand-written (tests/c-fmu)" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Misbehave" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Misbehavior">
      <Enumeration>
        <Item name="none" value="1"/>
        <Item name="segfault" value="2"/>
        <Item name="abort" value="3"/>
        <Item name="stack_overflow" value="4"/>
        <Item name="exit0" value="5"/>
        <Item name="exit3" value="6"/>
        <Item name="hang" value="7"/>
        <Item name="error" value="8"/>
        <Item name="fatal" value="9"/>
        <Item name="discard" value="10"/>
        <Item name="log_flood" value="11"/>
        <Item name="forge_stderr" value="12"/>
        <Item name="endless_stderr" value="13"/>
        <Item name="double_free" value="14"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="at" valueReference="3" causality="parameter" variability="fixed"><Real start="0.5" unit="s"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="4" causality="parameter" variability="fixed"><Enumeration declaredType="Misbehavior" start="1"/></ScalarVariable>
    <ScalarVariable name="fault" valueReference="5" causality="input" variability="discrete"><Enumeration declaredType="Misbehavior" start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1"/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies="1"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
