<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RigidArm3" guid="{c514bf11-f396-cd7e-9026-aa7254a53ffd}" description="Planar rigid arm, joint torques in, joint angles, rates and tip position out; gravity in the plane as an option" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="RigidArm3" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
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
      <Real start="20" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_1" valueReference="2" description="Arm: length of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="lc_1" valueReference="3" description="Arm: centre of mass of link 1 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="I_1" valueReference="4" description="Arm: inertia of link 1 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0666666666666669" unit="kg.m2" min="1e-6" max="10000"/>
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
    <ScalarVariable name="m_3" valueReference="11" description="Arm: mass of link 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="10" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_3" valueReference="12" description="Arm: length of link 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="lc_3" valueReference="13" description="Arm: centre of mass of link 3 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="I_3" valueReference="14" description="Arm: inertia of link 3 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5333333333333334" unit="kg.m2" min="1e-6" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="b_3" valueReference="15" description="Arm: viscous friction of joint 3 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="16" description="Arm: gravity along -y of the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s2" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="uniform_links" valueReference="17" description="Links are uniform rods: lc_i = l_i/2, I_i = m_i l_i^2/12" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_0" valueReference="18" description="Initial angle of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_dot_0" valueReference="19" description="Initial rate of joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_0" valueReference="20" description="Initial angle of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_dot_0" valueReference="21" description="Initial rate of joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_3_0" valueReference="22" description="Initial angle of joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="theta_3_dot_0" valueReference="23" description="Initial rate of joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="rtol" valueReference="24" description="Relative tolerance of the internal integrator (an importer's tolerance within the range replaces it)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-10" min="1e-12" max="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="tau_1" valueReference="25" description="Torque at joint 1" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_2" valueReference="26" description="Torque at joint 2" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_3" valueReference="27" description="Torque at joint 3" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1" valueReference="28" description="Angle of joint 1 (to the x axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_dot" valueReference="29" description="Rate of joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2" valueReference="30" description="Angle of joint 2 (relative to the previous link)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_dot" valueReference="31" description="Rate of joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="theta_3" valueReference="32" description="Angle of joint 3 (relative to the previous link)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_3_dot" valueReference="33" description="Rate of joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="tip_x" valueReference="34" description="Tip of the last link, x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="tip_y" valueReference="35" description="Tip of the last link, y (gravity along -y)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="36" description="Kinetic plus potential energy [J]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="brake_1" valueReference="37" description="The brake of joint 1 holds it" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="brake_2" valueReference="38" description="The brake of joint 2 holds it" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="brake_3" valueReference="39" description="The brake of joint 3 holds it" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
