<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Planner" guid="{003ff319-342e-a48e-5230-260bde1a1394}" description="Point-to-point joint references: step, cubic or quintic, two joints" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Planner" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Profile" description="Shape of the point-to-point reference">
      <Enumeration>
        <Item name="step" value="0" description="jump to the goal at t_start"/>
        <Item name="cubic" value="3" description="clamped cubic 3u^2 - 2u^3: zero end rates"/>
        <Item name="quintic" value="5" description="10u^3 - 15u^4 + 6u^5: zero end rates and accelerations"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="start_1" valueReference="1" description="Reference of joint 1 before t_start" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="goal_1" valueReference="2" description="Reference of joint 1 from t_start + duration on" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="start_2" valueReference="3" description="Reference of joint 2 before t_start" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="goal_2" valueReference="4" description="Reference of joint 2 from t_start + duration on" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="t_start" valueReference="5" description="Start of the motion" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="duration" valueReference="6" description="Duration of the motion (ignored by the step)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="profile" valueReference="7" description="Shape of the reference from start to goal" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Profile" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_1" valueReference="8" description="Reference of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_1_dot" valueReference="9" description="Rate of the reference of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_1_ddot" valueReference="10" description="Acceleration of the reference of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_2" valueReference="11" description="Reference of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_2_dot" valueReference="12" description="Rate of the reference of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_r_2_ddot" valueReference="13" description="Acceleration of the reference of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
