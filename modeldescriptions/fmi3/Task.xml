<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Task" instantiationToken="{aa1184b5-024b-79c9-138a-bbe2b7dba89b}" description="A sequence of end-effector goals in the plane with a tolerance and deadlines: the active goal, when each was reached, task_done" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Task" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="TaskStatus" description="State of the task">
      <Item name="running" value="0" description="goals left, none missed"/>
      <Item name="done" value="1" description="every goal reached before its deadline"/>
      <Item name="failed" value="2" description="a goal's deadline passed before the tip reached it"/>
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
    <Int32 name="goal_count" valueReference="1" description="Goals in the task (1-4)" causality="parameter" variability="fixed" initial="exact" start="1" min="1" max="4"/>
    <Float64 name="goal_1_x" valueReference="2" description="Goal 1, x" causality="parameter" variability="fixed" initial="exact" start="1" unit="m" min="-100" max="100"/>
    <Float64 name="goal_1_y" valueReference="3" description="Goal 1, y" causality="parameter" variability="fixed" initial="exact" start="0" unit="m" min="-100" max="100"/>
    <Float64 name="deadline_1" valueReference="4" description="Goal 1 must be reached by this time" causality="parameter" variability="fixed" initial="exact" start="10" unit="s" min="0" max="1000000"/>
    <Float64 name="goal_2_x" valueReference="5" description="Goal 2, x" causality="parameter" variability="fixed" initial="exact" start="1" unit="m" min="-100" max="100"/>
    <Float64 name="goal_2_y" valueReference="6" description="Goal 2, y" causality="parameter" variability="fixed" initial="exact" start="0" unit="m" min="-100" max="100"/>
    <Float64 name="deadline_2" valueReference="7" description="Goal 2 must be reached by this time" causality="parameter" variability="fixed" initial="exact" start="10" unit="s" min="0" max="1000000"/>
    <Float64 name="goal_3_x" valueReference="8" description="Goal 3, x" causality="parameter" variability="fixed" initial="exact" start="1" unit="m" min="-100" max="100"/>
    <Float64 name="goal_3_y" valueReference="9" description="Goal 3, y" causality="parameter" variability="fixed" initial="exact" start="0" unit="m" min="-100" max="100"/>
    <Float64 name="deadline_3" valueReference="10" description="Goal 3 must be reached by this time" causality="parameter" variability="fixed" initial="exact" start="10" unit="s" min="0" max="1000000"/>
    <Float64 name="goal_4_x" valueReference="11" description="Goal 4, x" causality="parameter" variability="fixed" initial="exact" start="1" unit="m" min="-100" max="100"/>
    <Float64 name="goal_4_y" valueReference="12" description="Goal 4, y" causality="parameter" variability="fixed" initial="exact" start="0" unit="m" min="-100" max="100"/>
    <Float64 name="deadline_4" valueReference="13" description="Goal 4 must be reached by this time" causality="parameter" variability="fixed" initial="exact" start="10" unit="s" min="0" max="1000000"/>
    <Float64 name="tolerance" valueReference="14" description="How close the tip must come to a goal" causality="parameter" variability="fixed" initial="exact" start="0.005" unit="m" min="1e-6" max="100"/>
    <Float64 name="dwell" valueReference="15" description="How long the tip must stay that close" causality="parameter" variability="fixed" initial="exact" start="0.1" unit="s" min="0" max="1000000"/>
    <Float64 name="tip_x" valueReference="16" description="End effector, x (an external tracker)" causality="input" variability="continuous" start="0" unit="m"/>
    <Float64 name="tip_y" valueReference="17" description="End effector, y" causality="input" variability="continuous" start="0" unit="m"/>
    <Int32 name="active" valueReference="18" description="The active goal (1-based; 0: none left)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="goal_x" valueReference="19" description="The active goal, x (the last goal's once none is left)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="goal_y" valueReference="20" description="The active goal, y" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="reached_1_time" valueReference="21" description="When goal 1 was reached (-1: not yet, or missed)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="miss_1" valueReference="22" description="The tightest tolerance the tip held goal 1 to over a dwell while it was active (-1: not yet judged)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="reached_2_time" valueReference="23" description="When goal 2 was reached (-1: not yet, or missed)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="miss_2" valueReference="24" description="The tightest tolerance the tip held goal 2 to over a dwell while it was active (-1: not yet judged)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="reached_3_time" valueReference="25" description="When goal 3 was reached (-1: not yet, or missed)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="miss_3" valueReference="26" description="The tightest tolerance the tip held goal 3 to over a dwell while it was active (-1: not yet judged)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="reached_4_time" valueReference="27" description="When goal 4 was reached (-1: not yet, or missed)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="miss_4" valueReference="28" description="The tightest tolerance the tip held goal 4 to over a dwell while it was active (-1: not yet judged)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Int32 name="goals_reached" valueReference="29" description="Goals reached so far" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="status" valueReference="30" description="State of the task" causality="output" variability="discrete" initial="calculated" declaredType="TaskStatus"/>
    <Boolean name="task_done" valueReference="31" description="Every goal reached before its deadline" causality="output" variability="discrete" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
  </ModelStructure>
</fmiModelDescription>
