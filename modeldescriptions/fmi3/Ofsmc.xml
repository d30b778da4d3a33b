<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Ofsmc" instantiationToken="{1ce51ac8-4992-4e57-86ee-f9e286fa0358}" description="Output feedback sliding mode controller (SAND97-0522 EQ 4-14, corrected EQ 9)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Ofsmc" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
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
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="OfsmcDesign" description="The design model (N, B, C of EQ 3) the OFSMC law cancels">
      <Item name="two_mass" value="1" description="Example 1: the two masses (EQ 16-18, corrected)"/>
      <Item name="beam_one_mode" value="2" description="Example 2: the flexible beam truncated to its first mode (EQ 21)"/>
      <Item name="two_link" value="3" description="Example 3: the two-link flexible robot re-derived from Table 6"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Enumeration name="design" valueReference="1" description="The design model the law cancels (Examples 1, 2, 3)" causality="parameter" variability="fixed" initial="exact" declaredType="OfsmcDesign" start="1"/>
    <Float64 name="W_11" valueReference="2" description="W row 1, column 1: sliding-surface matrix of EQ 4 [1/s]" causality="parameter" variability="tunable" initial="exact" start="1.9" min="-10000" max="10000"/>
    <Float64 name="W_12" valueReference="3" description="W row 1, column 2: sliding-surface matrix of EQ 4 [1/s]" causality="parameter" variability="tunable" initial="exact" start="0" min="-10000" max="10000"/>
    <Float64 name="W_21" valueReference="4" description="W row 2, column 1: sliding-surface matrix of EQ 4 [1/s]" causality="parameter" variability="tunable" initial="exact" start="0" min="-10000" max="10000"/>
    <Float64 name="W_22" valueReference="5" description="W row 2, column 2: sliding-surface matrix of EQ 4 [1/s]" causality="parameter" variability="tunable" initial="exact" start="1.9" min="-10000" max="10000"/>
    <Float64 name="A_11" valueReference="6" description="A row 1, column 1: reaching matrix of EQ 9, positive for stability (errata) [1/s]" causality="parameter" variability="tunable" initial="exact" start="0.4" min="-10000" max="10000"/>
    <Float64 name="A_12" valueReference="7" description="A row 1, column 2: reaching matrix of EQ 9, positive for stability (errata) [1/s]" causality="parameter" variability="tunable" initial="exact" start="0" min="-10000" max="10000"/>
    <Float64 name="A_21" valueReference="8" description="A row 2, column 1: reaching matrix of EQ 9, positive for stability (errata) [1/s]" causality="parameter" variability="tunable" initial="exact" start="0" min="-10000" max="10000"/>
    <Float64 name="A_22" valueReference="9" description="A row 2, column 2: reaching matrix of EQ 9, positive for stability (errata) [1/s]" causality="parameter" variability="tunable" initial="exact" start="0.4" min="-10000" max="10000"/>
    <Float64 name="phi" valueReference="10" description="Boundary-layer width: sat(s/phi) replaces sgn(s); 0 is the pure sign" causality="parameter" variability="tunable" initial="exact" start="0" min="0" max="1000"/>
    <Boolean name="use_pinv" valueReference="11" description="C* is the pseudo-inverse of C (EQ 7); false: the C_star parameters" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="C_star_11" valueReference="12" description="C* row 1, column 1: x_hat_1 gets C*_11 y_1 (EQ 7, Tables 5 and 7)" causality="parameter" variability="fixed" initial="exact" start="0" min="-1000" max="1000"/>
    <Float64 name="C_star_12" valueReference="13" description="C* row 1, column 2: x_hat_1 gets C*_12 y_2 (EQ 7, Tables 5 and 7)" causality="parameter" variability="fixed" initial="exact" start="0" min="-1000" max="1000"/>
    <Float64 name="C_star_21" valueReference="14" description="C* row 2, column 1: x_hat_2 gets C*_21 y_1 (EQ 7, Tables 5 and 7)" causality="parameter" variability="fixed" initial="exact" start="0" min="-1000" max="1000"/>
    <Float64 name="C_star_22" valueReference="15" description="C* row 2, column 2: x_hat_2 gets C*_22 y_2 (EQ 7, Tables 5 and 7)" causality="parameter" variability="fixed" initial="exact" start="0" min="-1000" max="1000"/>
    <Float64 name="C_star_31" valueReference="16" description="C* row 3, column 1: x_hat_3 gets C*_31 y_1 (EQ 7, Tables 5 and 7)" causality="parameter" variability="fixed" initial="exact" start="0" min="-1000" max="1000"/>
    <Float64 name="C_star_32" valueReference="17" description="C* row 3, column 2: x_hat_3 gets C*_32 y_2 (EQ 7, Tables 5 and 7)" causality="parameter" variability="fixed" initial="exact" start="0" min="-1000" max="1000"/>
    <Float64 name="C_star_41" valueReference="18" description="C* row 4, column 1: x_hat_4 gets C*_41 y_1 (EQ 7, Tables 5 and 7)" causality="parameter" variability="fixed" initial="exact" start="0" min="-1000" max="1000"/>
    <Float64 name="C_star_42" valueReference="19" description="C* row 4, column 2: x_hat_4 gets C*_42 y_2 (EQ 7, Tables 5 and 7)" causality="parameter" variability="fixed" initial="exact" start="0" min="-1000" max="1000"/>
    <Float64 name="m1" valueReference="20" description="Two-mass design: mass 1 (Table 2)" causality="parameter" variability="fixed" initial="exact" start="1" unit="kg" min="0.001" max="10000"/>
    <Float64 name="m2" valueReference="21" description="Two-mass design: mass 2 (Table 2)" causality="parameter" variability="fixed" initial="exact" start="0.1" unit="kg" min="0.001" max="10000"/>
    <Float64 name="C" valueReference="22" description="Two-mass design: damping (Table 2)" causality="parameter" variability="fixed" initial="exact" start="0.2" unit="kg/s" min="0" max="10000"/>
    <Float64 name="K_l" valueReference="23" description="Two-mass design: linear spring (Table 2)" causality="parameter" variability="fixed" initial="exact" start="8" unit="N/m" min="0" max="1000000"/>
    <Float64 name="K_nl" valueReference="24" description="Two-mass design: cubic spring (Table 2)" causality="parameter" variability="fixed" initial="exact" start="50" unit="N/m3" min="0" max="100000000"/>
    <Float64 name="cb_override" valueReference="25" description="Beam design: C B used instead of the model's B[1] when positive" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="1000000"/>
    <Boolean name="rigid_cb" valueReference="26" description="Two-link design: C B and C N from the rigid-body joint inertia (modes held)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="y_1" valueReference="27" description="Measured output y_1" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_1_dot" valueReference="28" description="Rate of y_1" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_r_1" valueReference="29" description="Reference y_r_1" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_r_1_dot" valueReference="30" description="Rate of the reference y_r_1" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_r_1_ddot" valueReference="31" description="Acceleration of the reference y_r_1" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_2" valueReference="32" description="Measured output y_2" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_2_dot" valueReference="33" description="Rate of y_2" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_r_2" valueReference="34" description="Reference y_r_2" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_r_2_dot" valueReference="35" description="Rate of the reference y_r_2" causality="input" variability="continuous" start="0"/>
    <Float64 name="y_r_2_ddot" valueReference="36" description="Acceleration of the reference y_r_2" causality="input" variability="continuous" start="0"/>
    <Float64 name="u_1" valueReference="37" description="Actuator command U_1 (EQ 9)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="s_1" valueReference="38" description="Sliding variable s_1 (EQ 4)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="u_2" valueReference="39" description="Actuator command U_2 (EQ 9)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="s_2" valueReference="40" description="Sliding variable s_2 (EQ 4)" causality="output" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="37" dependencies="27 28 29 30 31 32 33 34 35 36"/>
    <Output valueReference="38" dependencies="27 28 29 30 31 32 33 34 35 36"/>
    <Output valueReference="39" dependencies="27 28 29 30 31 32 33 34 35 36"/>
    <Output valueReference="40" dependencies="27 28 29 30 31 32 33 34 35 36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
  </ModelStructure>
</fmiModelDescription>
