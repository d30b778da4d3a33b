<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlexibleTwoLink" guid="{68c1d124-3e8d-cf60-0aa5-bff35e0568bb}" description="Two-link flexible robot, one clamped-free mode per link, re-derived from Table 6 (SAND97-0522 Example 3, Appendix B)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="FlexibleTwoLink" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
    <ScalarVariable name="rho_1" valueReference="1" description="Density of link 1 (Table 6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2700" unit="kg/m3" min="1" max="100000"/>
    </ScalarVariable>
    <ScalarVariable name="E_1" valueReference="2" description="Young's modulus of link 1 (Table 6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="70000000000" unit="Pa" min="1000" max="10000000000000"/>
    </ScalarVariable>
    <ScalarVariable name="L_1" valueReference="3" description="Length of link 1 (Table 6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.463" unit="m" min="0.01" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="w_1" valueReference="4" description="Width of link 1 (Table 6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.152" unit="m" min="0.0001" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="h_1" valueReference="5" description="Thickness of link 1 (Table 6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00476" unit="m" min="1e-5" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="phi_tip_1" valueReference="6" description="Tip value of link 1's mode shape (normalisation; -1.32 fits the printed M)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.32" min="-10" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="K_1" valueReference="7" description="Modal stiffness of link 1; 0: E I int(phi''^2) from Table 6 (printed: 1271, 20.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="10000000"/>
    </ScalarVariable>
    <ScalarVariable name="d_1" valueReference="8" description="Modal damping of link 1: force -d q_dot" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="rho_2" valueReference="9" description="Density of link 2 (Table 6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2700" unit="kg/m3" min="1" max="100000"/>
    </ScalarVariable>
    <ScalarVariable name="E_2" valueReference="10" description="Young's modulus of link 2 (Table 6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="70000000000" unit="Pa" min="1000" max="10000000000000"/>
    </ScalarVariable>
    <ScalarVariable name="L_2" valueReference="11" description="Length of link 2 (Table 6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.489" unit="m" min="0.01" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="w_2" valueReference="12" description="Width of link 2 (Table 6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0762" unit="m" min="0.0001" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="h_2" valueReference="13" description="Thickness of link 2 (Table 6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00159" unit="m" min="1e-5" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="phi_tip_2" valueReference="14" description="Tip value of link 2's mode shape (normalisation; -1.32 fits the printed M)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1.32" min="-10" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="K_2" valueReference="15" description="Modal stiffness of link 2; 0: E I int(phi''^2) from Table 6 (printed: 1271, 20.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="10000000"/>
    </ScalarVariable>
    <ScalarVariable name="d_2" valueReference="16" description="Modal damping of link 2: force -d q_dot" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_0" valueReference="17" description="Initial value of theta_1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="q1_0" valueReference="18" description="Initial value of q1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="-1" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_0" valueReference="19" description="Initial value of theta_2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="q2_0" valueReference="20" description="Initial value of q2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="-1" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_dot_0" valueReference="21" description="Initial rate of theta_1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="q1_dot_0" valueReference="22" description="Initial rate of q1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1/s" min="-1000" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_dot_0" valueReference="23" description="Initial rate of theta_2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="q2_dot_0" valueReference="24" description="Initial rate of q2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1/s" min="-1000" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="rtol" valueReference="25" description="Relative tolerance of the internal integrator (an importer's tolerance within the range replaces it)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-10" min="1e-12" max="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="tau_1" valueReference="26" description="Torque at joint 1" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_2" valueReference="27" description="Torque at joint 2" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1" valueReference="28" description="Joint angle theta_1 (EQ 23)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_1_dot" valueReference="29" description="Rate of theta_1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="q1" valueReference="30" description="Modal coordinate q1 (EQ 23)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="q1_dot" valueReference="31" description="Rate of q1" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2" valueReference="32" description="Joint angle theta_2 (EQ 23)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_2_dot" valueReference="33" description="Rate of theta_2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="q2" valueReference="34" description="Modal coordinate q2 (EQ 23)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="q2_dot" valueReference="35" description="Rate of q2" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="elbow_deflection" valueReference="36" description="Deflection of link 1's tip, phi_1(L_1) q1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="tip_deflection" valueReference="37" description="Deflection of link 2's tip from its axis, phi_2(L_2) q2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="38" description="Kinetic plus elastic energy [J]" causality="output" variability="continuous" initial="calculated">
      <Real/>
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
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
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
      <Unknown index="37"/>
      <Unknown index="38"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
