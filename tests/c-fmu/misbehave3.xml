<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Misbehave" instantiationToken="{5d1c0b0e-7a51-4a39-9c67-misbehave003}"
  description="y = u + t until the step at `at`, which misbehaves as `mode` says; the harness's isolation test FMU"
  generationTool="hand-written (tests/c-fmu)">
  <CoSimulation modelIdentifier="Misbehave" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Misbehavior">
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
    </EnumerationType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" start="0"/>
    <Float64 name="y" valueReference="2" causality="output"/>
    <Float64 name="at" valueReference="3" causality="parameter" variability="fixed" start="0.5" unit="s"/>
    <Enumeration name="mode" declaredType="Misbehavior" valueReference="4" causality="parameter" variability="fixed" start="1"/>
    <Enumeration name="fault" declaredType="Misbehavior" valueReference="5" causality="input" variability="discrete" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="2" dependencies="1"/>
  </ModelStructure>
</fmiModelDescription>
