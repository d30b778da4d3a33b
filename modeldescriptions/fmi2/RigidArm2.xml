<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RigidArm2" guid="{445881d9-5299-2dca-cb50-50949d8cf107}" description="Planar rigid arm, joint torques in, joint angles, rates and tip position out; gravity in the plane as an option" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="RigidArm2" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
    <ScalarVariable name="m_1" valueReference="1" description="Arm: mass of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="25" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_1" valueReference="2" description="Arm: length of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="lc_1" valueReference="3" description="Arm: centre of mass of link 1 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="I_1" valueReference="4" description="Arm: inertia of link 1 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2.0833333333333335" unit="kg.m2" min="1e-6" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="b_1" valueReference="5" description="Arm: viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="m_2" valueReference="6" description="Arm: mass of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="15" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_2" valueReference="7" description="Arm: length of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="lc_2" valueReference="8" description="Arm: centre of mass of link 2 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="I_2" valueReference="9" description="Arm: inertia of link 2 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8000000000000002" unit="kg.m2" min="1e-6" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="b_2" valueReference="10" description="Arm: viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="11" description="Arm: gravity along -y of the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s2" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="uniform_links" valueReference="12" description="Links are uniform rods: lc_i = l_i/2, I_i = m_i l_i^2/12" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_0" valueReference="13" description="Initial angle of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_dot_0" valueReference="14" description="Initial rate of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_0" valueReference="15" description="Initial angle of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_dot_0" valueReference="16" description="Initial rate of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="rtol" valueReference="17" description="Relative tolerance of the internal integrator (an importer's tolerance within the range replaces it)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-10" min="1e-12" max="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="tau_1" valueReference="18" description="Torque at joint 1" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_2" valueReference="19" description="Torque at joint 2" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1" valueReference="20" description="Angle of joint 1 (to the x axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_dot" valueReference="21" description="Rate of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2" valueReference="22" description="Angle of joint 2 (relative to the previous link)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_dot" valueReference="23" description="Rate of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="tip_x" valueReference="24" description="Tip of the last link, x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="tip_y" valueReference="25" description="Tip of the last link, y (gravity along -y)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="26" description="Kinetic plus potential energy [J]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="brake_1" valueReference="27" description="The brake of joint 1 holds it" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="brake_2" valueReference="28" description="The brake of joint 2 holds it" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
