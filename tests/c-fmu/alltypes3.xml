<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AllTypes" instantiationToken="{8c4e810f-3df3-4a00-8276-176fa3c9f003}"
  description="One input and one output of every FMI 3.0 type, an array pair sized by a structural parameter; the harness's test FMU"
  generationTool="hand-written (tests/c-fmu)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="AllTypes" canHandleVariableCommunicationStepSize="true" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Mode">
      <Item name="off" value="1"/>
      <Item name="slow" value="2"/>
      <Item name="fast" value="3"/>
    </EnumerationType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float32 name="Float32_input" valueReference="1" causality="input" start="1.5"/>
    <Float32 name="Float32_output" valueReference="2" causality="output"/>
    <Float64 name="Float64_input" valueReference="3" causality="input" start="0.25"/>
    <Float64 name="Float64_output" valueReference="4" causality="output"/>
    <Int8 name="Int8_input" valueReference="5" causality="input" variability="discrete" start="-3"/>
    <Int8 name="Int8_output" valueReference="6" causality="output" variability="discrete"/>
    <UInt8 name="UInt8_input" valueReference="7" causality="input" variability="discrete" start="250"/>
    <UInt8 name="UInt8_output" valueReference="8" causality="output" variability="discrete"/>
    <Int16 name="Int16_input" valueReference="9" causality="input" variability="discrete" start="-300"/>
    <Int16 name="Int16_output" valueReference="10" causality="output" variability="discrete"/>
    <UInt16 name="UInt16_input" valueReference="11" causality="input" variability="discrete" start="65000"/>
    <UInt16 name="UInt16_output" valueReference="12" causality="output" variability="discrete"/>
    <Int32 name="Int32_input" valueReference="13" causality="input" variability="discrete" start="-7"/>
    <Int32 name="Int32_output" valueReference="14" causality="output" variability="discrete"/>
    <UInt32 name="UInt32_input" valueReference="15" causality="input" variability="discrete" start="4000000000"/>
    <UInt32 name="UInt32_output" valueReference="16" causality="output" variability="discrete"/>
    <Int64 name="Int64_input" valueReference="17" causality="input" variability="discrete" start="9007199254740993"/>
    <Int64 name="Int64_output" valueReference="18" causality="output" variability="discrete"/>
    <UInt64 name="UInt64_input" valueReference="19" causality="input" variability="discrete" start="18446744073709551615"/>
    <UInt64 name="UInt64_output" valueReference="20" causality="output" variability="discrete"/>
    <Boolean name="Boolean_input" valueReference="21" causality="input" variability="discrete" start="true"/>
    <Boolean name="Boolean_output" valueReference="22" causality="output" variability="discrete"/>
    <String name="String_input" valueReference="23" causality="input" variability="discrete">
      <Start value="a,&quot;b&quot;"/>
    </String>
    <String name="String_output" valueReference="24" causality="output" variability="discrete"/>
    <Binary name="Binary_input" valueReference="25" causality="input" variability="discrete">
      <Start value="0aff"/>
    </Binary>
    <Binary name="Binary_output" valueReference="26" causality="output" variability="discrete"/>
    <Enumeration name="Enumeration_input" declaredType="Mode" valueReference="27" causality="input" variability="discrete" start="2"/>
    <Enumeration name="Enumeration_output" declaredType="Mode" valueReference="28" causality="output" variability="discrete"/>
    <UInt64 name="n" valueReference="29" causality="structuralParameter" variability="fixed" start="3"/>
    <Float64 name="u" valueReference="30" causality="input" start="1 2 3">
      <Dimension valueReference="29"/>
    </Float64>
    <Float64 name="y" valueReference="31" causality="output">
      <Dimension valueReference="29"/>
    </Float64>
    <Float64 name="terminate_at" valueReference="32" causality="parameter" variability="fixed" start="1e9" unit="s"/>
    <Float64 name="nan_at" valueReference="33" causality="parameter" variability="fixed" start="1e9" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1"/>
    <Output valueReference="4" dependencies="3"/>
    <Output valueReference="6" dependencies="5"/>
    <Output valueReference="8" dependencies="7"/>
    <Output valueReference="10" dependencies="9"/>
    <Output valueReference="12" dependencies="11"/>
    <Output valueReference="14" dependencies="13"/>
    <Output valueReference="16" dependencies="15"/>
    <Output valueReference="18" dependencies="17"/>
    <Output valueReference="20" dependencies="19"/>
    <Output valueReference="22" dependencies="21"/>
    <Output valueReference="24" dependencies="23"/>
    <Output valueReference="26" dependencies="25"/>
    <Output valueReference="28" dependencies="27"/>
    <Output valueReference="31" dependencies="30"/>
    <InitialUnknown valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="4" dependencies="3"/>
    <InitialUnknown valueReference="6" dependencies="5"/>
    <InitialUnknown valueReference="8" dependencies="7"/>
    <InitialUnknown valueReference="10" dependencies="9"/>
    <InitialUnknown valueReference="12" dependencies="11"/>
    <InitialUnknown valueReference="14" dependencies="13"/>
    <InitialUnknown valueReference="16" dependencies="15"/>
    <InitialUnknown valueReference="18" dependencies="17"/>
    <InitialUnknown valueReference="20" dependencies="19"/>
    <InitialUnknown valueReference="22" dependencies="21"/>
    <InitialUnknown valueReference="24" dependencies="23"/>
    <InitialUnknown valueReference="26" dependencies="25"/>
    <InitialUnknown valueReference="28" dependencies="27"/>
    <InitialUnknown valueReference="31" dependencies="30"/>
  </ModelStructure>
</fmiModelDescription>
