<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HydraulicJoint" guid="{c6b8f39e-4596-0e89-be47-f46e5f147390}" description="One joint, two redundant servo-hydraulic rotary actuators of 2100 N.m each, with faults and redundancy management" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="HydraulicJoint" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="ActuatorFault" description="Fault of a servo-hydraulic actuator">
      <Enumeration>
        <Item name="none" value="0" description="healthy"/>
        <Item name="supply_loss" value="1" description="supply pressure lost"/>
        <Item name="leakage" value="2" description="internal leakage multiplied by leak_factor"/>
        <Item name="valve_stuck" value="3" description="servo-valve spool stuck where it is"/>
        <Item name="hard_over" value="4" description="servo-valve spool driven fully open"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ActuatorHealth" description="The joint monitor's decision about one actuator">
      <Enumeration>
        <Item name="healthy" value="0" description="no fault seen"/>
        <Item name="supply_lost" value="1" description="supply pressure below the threshold"/>
        <Item name="leakage" value="2" description="flow unbalance of internal leakage"/>
        <Item name="valve_stuck" value="3" description="spool does not follow its command"/>
        <Item name="hard_over" value="4" description="spool at its positive stop against its command"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Integration" description="Embedded Runge-Kutta pair of the joint's integrator">
      <Enumeration>
        <Item name="dormand_prince_5" value="0" description="Dormand-Prince 5(4): about 2 steps of 6 evaluations a millisecond at rtol 1e-8"/>
        <Item name="verner_7" value="1" description="Verner's 7(6): one step of 10 evaluations a millisecond at rtol 1e-8, and closer to a tight reference"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="P_s" valueReference="1" description="Supply pressure (21 MPa: 2100 N.m per actuator with D_m)" causality="parameter" variability="fixed" initial="exact">
      <Real start="21000000" unit="Pa" min="100000" max="100000000"/>
    </ScalarVariable>
    <ScalarVariable name="D_m" valueReference="2" description="Volumetric displacement per radian of each actuator [m3/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="m3" min="1e-9" max="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="V_t" valueReference="3" description="Total trapped volume of each actuator" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0002" unit="m3" min="1e-8" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="beta_e" valueReference="4" description="Effective bulk modulus of the oil" causality="parameter" variability="fixed" initial="exact">
      <Real start="1400000000" unit="Pa" min="10000000" max="10000000000"/>
    </ScalarVariable>
    <ScalarVariable name="C_tp" valueReference="5" description="Total leakage coefficient [m3/(s.Pa)]" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-12" min="0" max="1e-9"/>
    </ScalarVariable>
    <ScalarVariable name="leak_factor" valueReference="6" description="Leakage multiplier of fault 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="20" min="0" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="C_bypass" valueReference="7" description="Leakage of a failed actuator's open bypass [m3/(s.Pa)]" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-9" min="0" max="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="C_d" valueReference="8" description="Orifice discharge coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.61" min="0.01" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="w" valueReference="9" description="Orifice area gradient of the spool" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00209" unit="m" min="1e-8" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="x_max" valueReference="10" description="Spool stroke at full command" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="m" min="1e-5" max="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="rho" valueReference="11" description="Oil density" causality="parameter" variability="fixed" initial="exact">
      <Real start="850" unit="kg/m3" min="100" max="2000"/>
    </ScalarVariable>
    <ScalarVariable name="omega_v" valueReference="12" description="Servo-valve natural frequency [rad/s]" causality="parameter" variability="fixed" initial="exact">
      <Real start="314.1592653589793" unit="1/s" min="1" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="zeta_v" valueReference="13" description="Servo-valve damping ratio" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.7" min="0" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="k_p" valueReference="14" description="Pressure-loop proportional gain (valve fraction per supply pressure of error)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.5" min="0" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="k_i" valueReference="15" description="Pressure-loop integral gain" causality="parameter" variability="tunable" initial="exact">
      <Real start="100" unit="1/s" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="flow_feedforward" valueReference="16" description="Open the valve for the flow D_m theta_dot the moving shaft takes" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="J_load" valueReference="17" description="Load inertia, for the natural-frequency output only" causality="parameter" variability="fixed" initial="exact">
      <Real start="38.5" unit="kg.m2" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="redundancy" valueReference="18" description="Redundancy management: bypass a failed actuator, give its share to the healthy one" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="bypass_quasi_steady" valueReference="19" description="An open bypass's chamber pressure at its flow balance (it settles in V_t/(4 beta_e C_bypass), 36 us at the defaults); false: integrated" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="rtol" valueReference="20" description="Relative tolerance of the internal integrator (an importer's tolerance within the range replaces it)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-8" min="1e-12" max="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="monitor_period" valueReference="21" description="Sample period of the joint monitor and its transducers" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="s" min="0.0001" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="noise_pressure" valueReference="22" description="Noise (standard deviation) of the supply and load pressure transducers" causality="parameter" variability="fixed" initial="exact">
      <Real start="50000" unit="Pa" min="0" max="10000000"/>
    </ScalarVariable>
    <ScalarVariable name="noise_spool" valueReference="23" description="Noise of the spool LVDT (fraction of stroke)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.005" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="24" description="Seed of the transducers' noise (same seed, same run)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <ScalarVariable name="supply_fraction" valueReference="25" description="Monitor: supply lost below this fraction of P_s" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="spool_threshold" valueReference="26" description="Monitor: spool off its nominal response by more (fraction of stroke)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" min="0" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="flow_threshold" valueReference="27" description="Monitor: flow unbalance beyond this fraction of the rated flow is leakage" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" min="0" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="monitor_filter" valueReference="28" description="Monitor: time constant of the residuals' low-pass" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.01" unit="s" min="0" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="monitor_confirm" valueReference="29" description="Monitor: samples in a row beyond a threshold before a decision" causality="parameter" variability="fixed" initial="exact">
      <Integer start="5" min="0" max="100000"/>
    </ScalarVariable>
    <ScalarVariable name="supply_confirm" valueReference="30" description="Monitor: samples in a row below the supply threshold before a decision" causality="parameter" variability="fixed" initial="exact">
      <Integer start="2" min="0" max="100000"/>
    </ScalarVariable>
    <ScalarVariable name="torque_command" valueReference="31" description="Commanded shaft torque" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="theta_dot" valueReference="32" description="Joint rate (flow taken by the moving actuators)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="fault_A" valueReference="33" description="Fault of actuator A" causality="input" variability="discrete">
      <Enumeration declaredType="ActuatorFault" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="fault_B" valueReference="34" description="Fault of actuator B" causality="input" variability="discrete">
      <Enumeration declaredType="ActuatorFault" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="torque" valueReference="35" description="Delivered shaft torque, sum of both actuators" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="P_A" valueReference="36" description="Load pressure of actuator A" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="x_v_A" valueReference="37" description="Spool position of actuator A (fraction of stroke)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="healthy_A" valueReference="38" description="The monitor finds actuator A healthy" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="diagnosis_A" valueReference="39" description="The monitor's decision about actuator A" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="ActuatorHealth"/>
    </ScalarVariable>
    <ScalarVariable name="flow_residual_A" valueReference="40" description="Monitor: flow unbalance of actuator A (fraction of rated flow)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="P_B" valueReference="41" description="Load pressure of actuator B" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="x_v_B" valueReference="42" description="Spool position of actuator B (fraction of stroke)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="healthy_B" valueReference="43" description="The monitor finds actuator B healthy" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="diagnosis_B" valueReference="44" description="The monitor's decision about actuator B" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="ActuatorHealth"/>
    </ScalarVariable>
    <ScalarVariable name="flow_residual_B" valueReference="45" description="Monitor: flow unbalance of actuator B (fraction of rated flow)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="capacity" valueReference="46" description="Torque capacity left: D_m P_s per actuator the monitor finds healthy" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="locked" valueReference="47" description="Both actuators failed: the joint is locked by its brake" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="omega_h" valueReference="48" description="Hydraulic natural frequency of one actuator with J_load [rad/s]" causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="integration" valueReference="49" description="The internal integrator's Runge-Kutta pair" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Integration" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
