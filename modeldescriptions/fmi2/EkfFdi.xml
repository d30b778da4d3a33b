<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="EkfFdi" guid="{dea15c62-60a2-a122-386a-cd9fbe9b1657}" description="Bank of extended Kalman filters that detects, isolates (latched) and replaces a failed joint sensor; samples at 500 Hz on its own clock (SAND97-0522 FDI)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="EkfFdi" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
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
  <TypeDefinitions>
    <SimpleType name="IsolatedSensor" description="The sensor the FDI isolated">
      <Enumeration>
        <Item name="none" value="0" description="no sensor isolated"/>
        <Item name="encoder_1" value="1" description="encoder_1 failed"/>
        <Item name="tach_1" value="2" description="tach_1 failed"/>
        <Item name="encoder_2" value="3" description="encoder_2 failed"/>
        <Item name="tach_2" value="4" description="tach_2 failed"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.002"/>
  <ModelVariables>
    <ScalarVariable name="m_1" valueReference="1" description="Filter model: mass of link 1 (uniform rod)" causality="parameter" variability="fixed" initial="exact">
      <Real start="25" unit="kg"/>
    </ScalarVariable>
    <ScalarVariable name="l_1" valueReference="2" description="Filter model: length of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="b_1" valueReference="3" description="Filter model: viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="m_2" valueReference="4" description="Filter model: mass of link 2 (uniform rod)" causality="parameter" variability="fixed" initial="exact">
      <Real start="15" unit="kg"/>
    </ScalarVariable>
    <ScalarVariable name="l_2" valueReference="5" description="Filter model: length of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="b_2" valueReference="6" description="Filter model: viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="7" description="Filter model: gravity in the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="sample_period" valueReference="8" description="The filters' own sample clock (500 Hz)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.002" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="bw_order" valueReference="9" description="Order of the Butterworth low-pass on the residuals" causality="parameter" variability="fixed" initial="exact">
      <Integer start="2"/>
    </ScalarVariable>
    <ScalarVariable name="bw_cutoff" valueReference="10" description="Cut-off of the Butterworth low-pass [Hz]" causality="parameter" variability="fixed" initial="exact">
      <Real start="60"/>
    </ScalarVariable>
    <ScalarVariable name="window" valueReference="11" description="Samples in the Simpson window (odd; the report: 21)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="21"/>
    </ScalarVariable>
    <ScalarVariable name="threshold_encoder" valueReference="12" description="Flag threshold of an encoder's window metric" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.002" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="threshold_tach" valueReference="13" description="Flag threshold of a tachometer's window metric" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.02" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="arming_time" valueReference="14" description="No flag before this time (the filters converge)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_encoder" valueReference="15" description="Encoder noise the filters assume" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_tach" valueReference="16" description="Tachometer noise the filters assume" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="q_accel" valueReference="17" description="Process noise spectral density on the joint accelerations [rad2/s3]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="replace" valueReference="18" description="Replace the isolated sensor's signal by its estimate" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_1" valueReference="19" description="Measured encoder_1" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tach_1" valueReference="20" description="Measured tach_1" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_2" valueReference="21" description="Measured encoder_2" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tach_2" valueReference="22" description="Measured tach_2" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="tau_1" valueReference="23" description="Torque applied at joint 1" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_2" valueReference="24" description="Torque applied at joint 2" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="metric_encoder_1" valueReference="25" description="Window metric of the encoder_1 residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="flag_encoder_1" valueReference="26" description="The encoder_1 metric is above its threshold" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="consistency_no_encoder_1" valueReference="27" description="Windowed normalised innovation of the filter without encoder_1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="use_encoder_1" valueReference="28" description="The encoder_1 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="metric_tach_1" valueReference="29" description="Window metric of the tach_1 residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="flag_tach_1" valueReference="30" description="The tach_1 metric is above its threshold" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="consistency_no_tach_1" valueReference="31" description="Windowed normalised innovation of the filter without tach_1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="use_tach_1" valueReference="32" description="The tach_1 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="metric_encoder_2" valueReference="33" description="Window metric of the encoder_2 residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="flag_encoder_2" valueReference="34" description="The encoder_2 metric is above its threshold" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="consistency_no_encoder_2" valueReference="35" description="Windowed normalised innovation of the filter without encoder_2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="use_encoder_2" valueReference="36" description="The encoder_2 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="metric_tach_2" valueReference="37" description="Window metric of the tach_2 residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="flag_tach_2" valueReference="38" description="The tach_2 metric is above its threshold" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="consistency_no_tach_2" valueReference="39" description="Windowed normalised innovation of the filter without tach_2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="use_tach_2" valueReference="40" description="The tach_2 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="detected" valueReference="41" description="Any flag is raised" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="isolated" valueReference="42" description="The isolated sensor, latched" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="IsolatedSensor"/>
    </ScalarVariable>
    <ScalarVariable name="isolation_time" valueReference="43" description="When the sensor was isolated (-1: not yet)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="est_all_theta_1" valueReference="44" description="Estimate of theta_1 by the filter with all sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_all_theta_2" valueReference="45" description="Estimate of theta_2 by the filter with all sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_all_theta_1_dot" valueReference="46" description="Estimate of theta_1_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_all_theta_2_dot" valueReference="47" description="Estimate of theta_2_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_1_theta_1" valueReference="48" description="Estimate of theta_1 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_1_theta_2" valueReference="49" description="Estimate of theta_2 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_1_theta_1_dot" valueReference="50" description="Estimate of theta_1_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_1_theta_2_dot" valueReference="51" description="Estimate of theta_2_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_1_theta_1" valueReference="52" description="Estimate of theta_1 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_1_theta_2" valueReference="53" description="Estimate of theta_2 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_1_theta_1_dot" valueReference="54" description="Estimate of theta_1_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_1_theta_2_dot" valueReference="55" description="Estimate of theta_2_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_2_theta_1" valueReference="56" description="Estimate of theta_1 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_2_theta_2" valueReference="57" description="Estimate of theta_2 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_2_theta_1_dot" valueReference="58" description="Estimate of theta_1_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_2_theta_2_dot" valueReference="59" description="Estimate of theta_2_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_2_theta_1" valueReference="60" description="Estimate of theta_1 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_2_theta_2" valueReference="61" description="Estimate of theta_2 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_2_theta_1_dot" valueReference="62" description="Estimate of theta_1_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_2_theta_2_dot" valueReference="63" description="Estimate of theta_2_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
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
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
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
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
