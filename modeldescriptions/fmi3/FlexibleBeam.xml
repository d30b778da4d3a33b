<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlexibleBeam" instantiationToken="{cbd32106-43b6-8a4b-6a71-bed5fc96648e}" description="Slewing flexible link with quadratic modes and centrifugal stiffening (SAND97-0522 Example 2, EQ 21, Appendix A)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleBeam" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="BeamMatrices" description="Where the matrices of EQ 21 come from">
      <Item name="printed" value="1" description="A-12..A-15 as printed, or as the K_lin, K_cent, D and B parameters set them"/>
      <Item name="table4" value="2" description="Appendix A rebuilt from Table 4 (rho, E, w, h, L, zeta) and the clamped-free modes"/>
    </EnumerationType>
    <EnumerationType name="TipNormalisation" description="How the modal coordinates scale the tip deflection">
      <Item name="from_matrices" value="1" description="mode amplitudes derived from the mass matrix the matrices in use imply"/>
      <Item name="unit_modal_mass" value="2" description="A-11 as written: unit modal mass on Table 4's link"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="K_lin_11" valueReference="1" description="K_lin row 1, column 1: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s2" min="-10000000" max="10000000"/>
    <Float64 name="K_lin_12" valueReference="2" description="K_lin row 1, column 2: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="26507.5" unit="1/s2" min="24217.5" max="26526.9"/>
    <Float64 name="K_lin_13" valueReference="3" description="K_lin row 1, column 3: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="165886.7" unit="1/s2" min="164106.7" max="167196.7"/>
    <Float64 name="K_lin_14" valueReference="4" description="K_lin row 1, column 4: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="465452.9" unit="1/s2" min="453152.9" max="476952.9"/>
    <Float64 name="K_lin_21" valueReference="5" description="K_lin row 2, column 1: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s2" min="-10000000" max="10000000"/>
    <Float64 name="K_lin_22" valueReference="6" description="K_lin row 2, column 2: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="26466.4" unit="1/s2" min="26446.9" max="10000000"/>
    <Float64 name="K_lin_23" valueReference="7" description="K_lin row 2, column 3: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="165383.4" unit="1/s2" min="163853.4" max="166913.4"/>
    <Float64 name="K_lin_24" valueReference="8" description="K_lin row 2, column 4: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="464041" unit="1/s2" min="452041" max="476041"/>
    <Float64 name="K_lin_31" valueReference="9" description="K_lin row 3, column 1: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s2" min="-10000000" max="10000000"/>
    <Float64 name="K_lin_32" valueReference="10" description="K_lin row 3, column 2: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="4222.9" unit="1/s2" min="4183.799999999999" max="4262.099999999999"/>
    <Float64 name="K_lin_33" valueReference="11" description="K_lin row 3, column 3: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="27970.6" unit="1/s2" min="27199.6" max="10000000"/>
    <Float64 name="K_lin_34" valueReference="12" description="K_lin row 3, column 4: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="74150.5" unit="1/s2" min="62050.5" max="86250.5"/>
    <Float64 name="K_lin_41" valueReference="13" description="K_lin row 4, column 1: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s2" min="-10000000" max="10000000"/>
    <Float64 name="K_lin_42" valueReference="14" description="K_lin row 4, column 2: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="1505" unit="1/s2" min="1466" max="1544.2"/>
    <Float64 name="K_lin_43" valueReference="15" description="K_lin row 4, column 3: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="9418.6" unit="1/s2" min="7888.6" max="10958.6"/>
    <Float64 name="K_lin_44" valueReference="16" description="K_lin row 4, column 4: mass-normalised linear stiffness (EQ 21, A-12)" causality="parameter" variability="fixed" initial="exact" start="38528.2" unit="1/s2" min="32488.199999999997" max="10000000"/>
    <Float64 name="K_cent_11" valueReference="17" description="K_cent row 1, column 1: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="0" min="-10000" max="10000"/>
    <Float64 name="K_cent_12" valueReference="18" description="K_cent row 1, column 2: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="26.1" min="-10000" max="10000"/>
    <Float64 name="K_cent_13" valueReference="19" description="K_cent row 1, column 3: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="133.3" min="-10000" max="10000"/>
    <Float64 name="K_cent_14" valueReference="20" description="K_cent row 1, column 4: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="131.9" min="-10000" max="10000"/>
    <Float64 name="K_cent_21" valueReference="21" description="K_cent row 2, column 1: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="0" min="-10000" max="10000"/>
    <Float64 name="K_cent_22" valueReference="22" description="K_cent row 2, column 2: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="26.2" min="-10000" max="10000"/>
    <Float64 name="K_cent_23" valueReference="23" description="K_cent row 2, column 3: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="132.2" min="-10000" max="10000"/>
    <Float64 name="K_cent_24" valueReference="24" description="K_cent row 2, column 4: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="130.7" min="-10000" max="10000"/>
    <Float64 name="K_cent_31" valueReference="25" description="K_cent row 3, column 1: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="0" min="-10000" max="10000"/>
    <Float64 name="K_cent_32" valueReference="26" description="K_cent row 3, column 2: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="3.5" min="-10000" max="10000"/>
    <Float64 name="K_cent_33" valueReference="27" description="K_cent row 3, column 3: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="26.7" min="-10000" max="10000"/>
    <Float64 name="K_cent_34" valueReference="28" description="K_cent row 3, column 4: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="21.2" min="-10000" max="10000"/>
    <Float64 name="K_cent_41" valueReference="29" description="K_cent row 4, column 1: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="0" min="-10000" max="10000"/>
    <Float64 name="K_cent_42" valueReference="30" description="K_cent row 4, column 2: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="0.7" min="-10000" max="10000"/>
    <Float64 name="K_cent_43" valueReference="31" description="K_cent row 4, column 3: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="7.7" min="-10000" max="10000"/>
    <Float64 name="K_cent_44" valueReference="32" description="K_cent row 4, column 4: centrifugal stiffening per theta_dot^2 (EQ 21, A-13)" causality="parameter" variability="fixed" initial="exact" start="24.3" min="-10000" max="10000"/>
    <Float64 name="D_11" valueReference="33" description="D row 1, column 1: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_12" valueReference="34" description="D row 1, column 2: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_13" valueReference="35" description="D row 1, column 3: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_14" valueReference="36" description="D row 1, column 4: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_21" valueReference="37" description="D row 2, column 1: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_22" valueReference="38" description="D row 2, column 2: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0.3" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_23" valueReference="39" description="D row 2, column 3: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_24" valueReference="40" description="D row 2, column 4: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_31" valueReference="41" description="D row 3, column 1: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_32" valueReference="42" description="D row 3, column 2: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_33" valueReference="43" description="D row 3, column 3: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="1.6" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_34" valueReference="44" description="D row 3, column 4: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_41" valueReference="45" description="D row 4, column 1: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_42" valueReference="46" description="D row 4, column 2: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_43" valueReference="47" description="D row 4, column 3: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="D_44" valueReference="48" description="D row 4, column 4: mass-normalised material damping (EQ 21, A-14)" causality="parameter" variability="fixed" initial="exact" start="4.4" unit="1/s" min="-1000" max="1000"/>
    <Float64 name="B_1" valueReference="49" description="B row 1: acceleration of theta per unit hub torque (EQ 21, A-15)" causality="parameter" variability="fixed" initial="exact" start="4233.8" min="4230.77" max="100000"/>
    <Float64 name="B_2" valueReference="50" description="B row 2: acceleration of q1 per unit hub torque (EQ 21, A-15)" causality="parameter" variability="fixed" initial="exact" start="4221" min="3857" max="4224.09"/>
    <Float64 name="B_3" valueReference="51" description="B row 3: acceleration of q2 per unit hub torque (EQ 21, A-15)" causality="parameter" variability="fixed" initial="exact" start="674.5" min="667.26" max="679.86"/>
    <Float64 name="B_4" valueReference="52" description="B row 4: acceleration of q3 per unit hub torque (EQ 21, A-15)" causality="parameter" variability="fixed" initial="exact" start="240.4" min="234.05" max="246.35"/>
    <Float64 name="rho" valueReference="53" description="Density of the link (Table 4), for the mode shapes" causality="parameter" variability="fixed" initial="exact" start="2700" unit="kg/m3" min="1" max="100000"/>
    <Float64 name="E" valueReference="54" description="Young's modulus of the link (Table 4), for the rebuild" causality="parameter" variability="fixed" initial="exact" start="70000000000" unit="Pa" min="1000" max="10000000000000"/>
    <Float64 name="w" valueReference="55" description="Width of the link (Table 4)" causality="parameter" variability="fixed" initial="exact" start="0.0762" unit="m" min="0.0001" max="10"/>
    <Float64 name="h" valueReference="56" description="Thickness of the link (Table 4)" causality="parameter" variability="fixed" initial="exact" start="0.0016" unit="m" min="1e-5" max="1"/>
    <Float64 name="L" valueReference="57" description="Length of the link (Table 4)" causality="parameter" variability="fixed" initial="exact" start="1" unit="m" min="0.01" max="100"/>
    <Float64 name="zeta" valueReference="58" description="Modal damping ratio of the rebuild (the report's 0.2 %)" causality="parameter" variability="fixed" initial="exact" start="0.002" min="0" max="1"/>
    <Enumeration name="matrices" valueReference="59" description="Where the matrices of EQ 21 come from" causality="parameter" variability="fixed" initial="exact" declaredType="BeamMatrices" start="1"/>
    <Enumeration name="tip_normalisation" valueReference="60" description="How the modal coordinates scale the tip deflection" causality="parameter" variability="fixed" initial="exact" declaredType="TipNormalisation" start="1"/>
    <Float64 name="theta_0" valueReference="61" description="Initial value of theta" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad" min="-100" max="100"/>
    <Float64 name="q1_0" valueReference="62" description="Initial value of q1" causality="parameter" variability="fixed" initial="exact" start="0" min="-0.1" max="0.1"/>
    <Float64 name="q2_0" valueReference="63" description="Initial value of q2" causality="parameter" variability="fixed" initial="exact" start="0" min="-0.01" max="0.01"/>
    <Float64 name="q3_0" valueReference="64" description="Initial value of q3" causality="parameter" variability="fixed" initial="exact" start="0" min="-0.003" max="0.003"/>
    <Float64 name="theta_dot_0" valueReference="65" description="Initial rate of theta" causality="parameter" variability="fixed" initial="exact" start="0" unit="rad/s" min="-100" max="100"/>
    <Float64 name="q1_dot_0" valueReference="66" description="Initial rate of q1" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-3" max="3"/>
    <Float64 name="q2_dot_0" valueReference="67" description="Initial rate of q2" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-1" max="1"/>
    <Float64 name="q3_dot_0" valueReference="68" description="Initial rate of q3" causality="parameter" variability="fixed" initial="exact" start="0" unit="1/s" min="-0.5" max="0.5"/>
    <Float64 name="rtol" valueReference="69" description="Relative tolerance of the internal integrator (an importer's tolerance within the range replaces it)" causality="parameter" variability="fixed" initial="exact" start="1e-10" min="1e-12" max="0.005"/>
    <Float64 name="tau" valueReference="70" description="Hub torque (EQ 21), held over each communication step" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="theta" valueReference="71" description="Hub angle" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="theta_dot" valueReference="72" description="Hub angular rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="q1" valueReference="73" description="Modal coordinate of flexible mode 1 (A-1)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="q2" valueReference="74" description="Modal coordinate of flexible mode 2 (A-1)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="q3" valueReference="75" description="Modal coordinate of flexible mode 3 (A-1)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="q1_dot" valueReference="76" description="Rate of modal coordinate q1" causality="output" variability="continuous" initial="calculated" unit="1/s"/>
    <Float64 name="q2_dot" valueReference="77" description="Rate of modal coordinate q2" causality="output" variability="continuous" initial="calculated" unit="1/s"/>
    <Float64 name="q3_dot" valueReference="78" description="Rate of modal coordinate q3" causality="output" variability="continuous" initial="calculated" unit="1/s"/>
    <Float64 name="tip_deflection" valueReference="79" description="Tip deflection from the rotating frame, sum of c_i phi_i(L) q_i (corrected A-10; c_i per tip_normalisation)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="tip_deflection_rate" valueReference="80" description="Rate of the tip deflection" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="71" dependencies=""/>
    <Output valueReference="72" dependencies=""/>
    <Output valueReference="73" dependencies=""/>
    <Output valueReference="74" dependencies=""/>
    <Output valueReference="75" dependencies=""/>
    <Output valueReference="76" dependencies=""/>
    <Output valueReference="77" dependencies=""/>
    <Output valueReference="78" dependencies=""/>
    <Output valueReference="79" dependencies=""/>
    <Output valueReference="80" dependencies=""/>
    <InitialUnknown valueReference="71"/>
    <InitialUnknown valueReference="72"/>
    <InitialUnknown valueReference="73"/>
    <InitialUnknown valueReference="74"/>
    <InitialUnknown valueReference="75"/>
    <InitialUnknown valueReference="76"/>
    <InitialUnknown valueReference="77"/>
    <InitialUnknown valueReference="78"/>
    <InitialUnknown valueReference="79"/>
    <InitialUnknown valueReference="80"/>
  </ModelStructure>
</fmiModelDescription>
