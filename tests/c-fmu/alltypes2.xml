<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AllTypes" guid="{8c4e810f-3df3-4a00-8276-176fa3c9f002}"
  description="One input and one output of every FMI 2.0 type; the harness's test FMU"
  generationTool="hand-written (tests/c-fmu)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AllTypes" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Mode">
      <Enumeration>
        <Item name="off" value="1"/>
        <Item name="slow" value="2"/>
        <Item name="fast" value="3"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="Real_input" valueReference="1" causality="input" variability="continuous"><Real start="0.25"/></ScalarVariable>
    <ScalarVariable name="Real_output" valueReference="2" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="Integer_input" valueReference="3" causality="input" variability="discrete"><Integer start="-7"/></ScalarVariable>
    <ScalarVariable name="Integer_output" valueReference="4" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="Boolean_input" valueReference="5" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="Boolean_output" valueReference="6" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="String_input" valueReference="7" causality="input" variability="discrete"><String start="a,&quot;b&quot;"/></ScalarVariable>
    <ScalarVariable name="String_output" valueReference="8" causality="output" variability="discrete"><String/></ScalarVariable>
    <ScalarVariable name="Enumeration_input" valueReference="9" causality="input" variability="discrete"><Enumeration declaredType="Mode" start="2"/></ScalarVariable>
    <ScalarVariable name="Enumeration_output" valueReference="10" causality="output" variability="discrete"><Enumeration declaredType="Mode"/></ScalarVariable>
    <ScalarVariable name="terminate_at" valueReference="11" causality="parameter" variability="fixed"><Real start="1e9" unit="s"/></ScalarVariable>
    <ScalarVariable name="nan_at" valueReference="12" causality="parameter" variability="fixed"><Real start="1e9" unit="s"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1"/>
      <Unknown index="4" dependencies="3"/>
      <Unknown index="6" dependencies="5"/>
      <Unknown index="8" dependencies="7"/>
      <Unknown index="10" dependencies="9"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1"/>
      <Unknown index="4" dependencies="3"/>
      <Unknown index="6" dependencies="5"/>
      <Unknown index="8" dependencies="7"/>
      <Unknown index="10" dependencies="9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
