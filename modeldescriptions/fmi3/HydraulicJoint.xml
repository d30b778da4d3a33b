<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="HydraulicJoint" instantiationToken="{b8fc08a3-e1e8-e6db-ec8d-3541f8c39904}" description="One joint, two redundant servo-hydraulic rotary actuators of 2100 N.m each, with faults and redundancy management" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="HydraulicJoint" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="ActuatorFault" description="Fault of a servo-hydraulic actuator">
      <Item name="none" value="0" description="healthy"/>
      <Item name="supply_loss" value="1" description="supply pressure lost"/>
      <Item name="leakage" value="2" description="internal leakage multiplied by leak_factor"/>
      <Item name="valve_stuck" value="3" description="servo-valve spool stuck where it is"/>
      <Item name="hard_over" value="4" description="servo-valve spool driven fully open"/>
    </EnumerationType>
    <EnumerationType name="ActuatorHealth" description="The joint monitor's decision about one actuator">
      <Item name="healthy" value="0" description="no fault seen"/>
      <Item name="supply_lost" value="1" description="supply pressure below the threshold"/>
      <Item name="leakage" value="2" description="flow unbalance of internal leakage"/>
      <Item name="valve_stuck" value="3" description="spool does not follow its command"/>
      <Item name="hard_over" value="4" description="spool at its positive stop against its command"/>
    </EnumerationType>
    <EnumerationType name="Integration" description="Embedded Runge-Kutta pair of the joint's integrator">
      <Item name="dormand_prince_5" value="0" description="Dormand-Prince 5(4): about 2 steps of 6 evaluations a millisecond at rtol 1e-8"/>
      <Item name="verner_7" value="1" description="Verner's 7(6): one step of 10 evaluations a millisecond at rtol 1e-8, and closer to a tight reference"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="P_s" valueReference="1" description="Supply pressure (21 MPa: 2100 N.m per actuator with D_m)" causality="parameter" variability="fixed" initial="exact" start="21000000" unit="Pa" min="100000" max="100000000"/>
    <Float64 name="D_m" valueReference="2" description="Volumetric displacement per radian of each actuator [m3/rad]" causality="parameter" variability="fixed" initial="exact" start="0.0001" unit="m3" min="1e-9" max="0.01"/>
    <Float64 name="V_t" valueReference="3" description="Total trapped volume of each actuator" causality="parameter" variability="fixed" initial="exact" start="0.0002" unit="m3" min="1e-8" max="0.1"/>
    <Float64 name="beta_e" valueReference="4" description="Effective bulk modulus of the oil" causality="parameter" variability="fixed" initial="exact" start="1400000000" unit="Pa" min="10000000" max="10000000000"/>
    <Float64 name="C_tp" valueReference="5" description="Total leakage coefficient [m3/(s.Pa)]" causality="parameter" variability="fixed" initial="exact" start="1e-12" min="0" max="1e-9"/>
    <Float64 name="leak_factor" valueReference="6" description="Leakage multiplier of fault 2" causality="parameter" variability="fixed" initial="exact" start="20" min="0" max="1000"/>
    <Float64 name="C_bypass" valueReference="7" description="Leakage of a failed actuator's open bypass [m3/(s.Pa)]" causality="parameter" variability="fixed" initial="exact" start="1e-9" min="0" max="1e-6"/>
    <Float64 name="C_d" valueReference="8" description="Orifice discharge coefficient" causality="parameter" variability="fixed" initial="exact" start="0.61" min="0.01" max="1"/>
    <Float64 name="w" valueReference="9" description="Orifice area gradient of the spool" causality="parameter" variability="fixed" initial="exact" start="0.00209" unit="m" min="1e-8" max="0.1"/>
    <Float64 name="x_max" valueReference="10" description="Spool stroke at full command" causality="parameter" variability="fixed" initial="exact" start="0.001" unit="m" min="1e-5" max="0.01"/>
    <Float64 name="rho" valueReference="11" description="Oil density" causality="parameter" variability="fixed" initial="exact" start="850" unit="kg/m3" min="100" max="2000"/>
    <Float64 name="omega_v" valueReference="12" description="Servo-valve natural frequency [rad/s]" causality="parameter" variability="fixed" initial="exact" start="314.1592653589793" unit="1/s" min="1" max="10000"/>
    <Float64 name="zeta_v" valueReference="13" description="Servo-valve damping ratio" causality="parameter" variability="fixed" initial="exact" start="0.7" min="0" max="10"/>
    <Float64 name="k_p" valueReference="14" description="Pressure-loop proportional gain (valve fraction per supply pressure of error)" causality="parameter" variability="tunable" initial="exact" start="0.5" min="0" max="10"/>
    <Float64 name="k_i" valueReference="15" description="Pressure-loop integral gain" causality="parameter" variability="tunable" initial="exact" start="100" unit="1/s" min="0" max="10000"/>
    <Boolean name="flow_feedforward" valueReference="16" description="Open the valve for the flow D_m theta_dot the moving shaft takes" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="J_load" valueReference="17" description="Load inertia, for the natural-frequency output only" causality="parameter" variability="fixed" initial="exact" start="38.5" unit="kg.m2" min="0.001" max="10000"/>
    <Boolean name="redundancy" valueReference="18" description="Redundancy management: bypass a failed actuator, give its share to the healthy one" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Boolean name="bypass_quasi_steady" valueReference="19" description="An open bypass's chamber pressure at its flow balance (it settles in V_t/(4 beta_e C_bypass), 36 us at the defaults); false: integrated" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="rtol" valueReference="20" description="Relative tolerance of the internal integrator (an importer's tolerance within the range replaces it)" causality="parameter" variability="fixed" initial="exact" start="1e-8" min="1e-12" max="0.005"/>
    <Float64 name="monitor_period" valueReference="21" description="Sample period of the joint monitor and its transducers" causality="parameter" variability="fixed" initial="exact" start="0.001" unit="s" min="0.0001" max="0.1"/>
    <Float64 name="noise_pressure" valueReference="22" description="Noise (standard deviation) of the supply and load pressure transducers" causality="parameter" variability="fixed" initial="exact" start="50000" unit="Pa" min="0" max="10000000"/>
    <Float64 name="noise_spool" valueReference="23" description="Noise of the spool LVDT (fraction of stroke)" causality="parameter" variability="fixed" initial="exact" start="0.005" min="0" max="1"/>
    <Int32 name="seed" valueReference="24" description="Seed of the transducers' noise (same seed, same run)" causality="parameter" variability="fixed" initial="exact" start="1" min="0" max="2147483647"/>
    <Float64 name="supply_fraction" valueReference="25" description="Monitor: supply lost below this fraction of P_s" causality="parameter" variability="fixed" initial="exact" start="0.5" min="0" max="1"/>
    <Float64 name="spool_threshold" valueReference="26" description="Monitor: spool off its nominal response by more (fraction of stroke)" causality="parameter" variability="fixed" initial="exact" start="0.1" min="0" max="10"/>
    <Float64 name="flow_threshold" valueReference="27" description="Monitor: flow unbalance beyond this fraction of the rated flow is leakage" causality="parameter" variability="fixed" initial="exact" start="0.05" min="0" max="10"/>
    <Float64 name="monitor_filter" valueReference="28" description="Monitor: time constant of the residuals' low-pass" causality="parameter" variability="fixed" initial="exact" start="0.01" unit="s" min="0" max="10"/>
    <Int32 name="monitor_confirm" valueReference="29" description="Monitor: samples in a row beyond a threshold before a decision" causality="parameter" variability="fixed" initial="exact" start="5" min="0" max="100000"/>
    <Int32 name="supply_confirm" valueReference="30" description="Monitor: samples in a row below the supply threshold before a decision" causality="parameter" variability="fixed" initial="exact" start="2" min="0" max="100000"/>
    <Float64 name="torque_command" valueReference="31" description="Commanded shaft torque" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="theta_dot" valueReference="32" description="Joint rate (flow taken by the moving actuators)" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Enumeration name="fault_A" valueReference="33" description="Fault of actuator A" causality="input" variability="discrete" declaredType="ActuatorFault" start="0"/>
    <Enumeration name="fault_B" valueReference="34" description="Fault of actuator B" causality="input" variability="discrete" declaredType="ActuatorFault" start="0"/>
    <Float64 name="torque" valueReference="35" description="Delivered shaft torque, sum of both actuators" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="P_A" valueReference="36" description="Load pressure of actuator A" causality="output" variability="continuous" initial="calculated" unit="Pa"/>
    <Float64 name="x_v_A" valueReference="37" description="Spool position of actuator A (fraction of stroke)" causality="output" variability="continuous" initial="calculated"/>
    <Boolean name="healthy_A" valueReference="38" description="The monitor finds actuator A healthy" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="diagnosis_A" valueReference="39" description="The monitor's decision about actuator A" causality="output" variability="discrete" initial="calculated" declaredType="ActuatorHealth"/>
    <Float64 name="flow_residual_A" valueReference="40" description="Monitor: flow unbalance of actuator A (fraction of rated flow)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="P_B" valueReference="41" description="Load pressure of actuator B" causality="output" variability="continuous" initial="calculated" unit="Pa"/>
    <Float64 name="x_v_B" valueReference="42" description="Spool position of actuator B (fraction of stroke)" causality="output" variability="continuous" initial="calculated"/>
    <Boolean name="healthy_B" valueReference="43" description="The monitor finds actuator B healthy" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="diagnosis_B" valueReference="44" description="The monitor's decision about actuator B" causality="output" variability="discrete" initial="calculated" declaredType="ActuatorHealth"/>
    <Float64 name="flow_residual_B" valueReference="45" description="Monitor: flow unbalance of actuator B (fraction of rated flow)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="capacity" valueReference="46" description="Torque capacity left: D_m P_s per actuator the monitor finds healthy" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Boolean name="locked" valueReference="47" description="Both actuators failed: the joint is locked by its brake" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="omega_h" valueReference="48" description="Hydraulic natural frequency of one actuator with J_load [rad/s]" causality="output" variability="continuous" initial="calculated" unit="1/s"/>
    <Enumeration name="integration" valueReference="49" description="The internal integrator's Runge-Kutta pair" causality="parameter" variability="fixed" initial="exact" declaredType="Integration" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="43" dependencies=""/>
    <Output valueReference="44" dependencies=""/>
    <Output valueReference="45" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <Output valueReference="47" dependencies=""/>
    <Output valueReference="48" dependencies=""/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
  </ModelStructure>
</fmiModelDescription>
