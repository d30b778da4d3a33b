<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RigidTwoLink" guid="{8ea72242-c2ef-ae40-1e40-463e3a5079e3}" description="Planar two-link rigid arm, joint torques in, joint angles and rates out (SAND97-0522 FDI example)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="RigidTwoLink" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="m_1" valueReference="1" description="Arm: mass of link 1 (uniform rod)" causality="parameter" variability="fixed" initial="exact">
      <Real start="25" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_1" valueReference="2" description="Arm: length of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="b_1" valueReference="3" description="Arm: viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="m_2" valueReference="4" description="Arm: mass of link 2 (uniform rod)" causality="parameter" variability="fixed" initial="exact">
      <Real start="15" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_2" valueReference="5" description="Arm: length of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="b_2" valueReference="6" description="Arm: viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="7" description="Arm: gravity in the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s2" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_0" valueReference="8" description="Initial angle of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_dot_0" valueReference="9" description="Initial rate of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_0" valueReference="10" description="Initial angle of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_dot_0" valueReference="11" description="Initial rate of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="rtol" valueReference="12" description="Relative tolerance of the internal integrator (an importer's tolerance within the range replaces it)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-10" min="1e-12" max="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="tau_1" valueReference="13" description="Torque at joint 1" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_2" valueReference="14" description="Torque at joint 2" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1" valueReference="15" description="Angle of joint 1 (joint 2 relative to link 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_dot" valueReference="16" description="Rate of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2" valueReference="17" description="Angle of joint 2 (joint 2 relative to link 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_dot" valueReference="18" description="Rate of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="19" description="Kinetic plus potential energy [J]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
