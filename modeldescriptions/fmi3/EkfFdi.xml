<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="EkfFdi" instantiationToken="{6fba3cea-5de8-58d6-98fd-bbebd6234905}" description="Bank of extended Kalman filters that detects, isolates (latched) and replaces a failed joint sensor; samples at 500 Hz on its own clock (SAND97-0522 FDI)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="EkfFdi" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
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
  <TypeDefinitions>
    <EnumerationType name="IsolatedSensor" description="The sensor the FDI isolated">
      <Item name="none" value="0" description="no sensor isolated"/>
      <Item name="encoder_1" value="1" description="encoder_1 failed"/>
      <Item name="tach_1" value="2" description="tach_1 failed"/>
      <Item name="encoder_2" value="3" description="encoder_2 failed"/>
      <Item name="tach_2" value="4" description="tach_2 failed"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization, reset and termination"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that returned an error; always logged"/>
    <Category name="logCalls" description="Every call of the FMI interface"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.002"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="m_1" valueReference="1" description="Filter model: mass of link 1 (uniform rod)" causality="parameter" variability="fixed" initial="exact" start="25" unit="kg"/>
    <Float64 name="l_1" valueReference="2" description="Filter model: length of link 1" causality="parameter" variability="fixed" initial="exact" start="1" unit="m"/>
    <Float64 name="b_1" valueReference="3" description="Filter model: viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Float64 name="m_2" valueReference="4" description="Filter model: mass of link 2 (uniform rod)" causality="parameter" variability="fixed" initial="exact" start="15" unit="kg"/>
    <Float64 name="l_2" valueReference="5" description="Filter model: length of link 2" causality="parameter" variability="fixed" initial="exact" start="0.8" unit="m"/>
    <Float64 name="b_2" valueReference="6" description="Filter model: viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Float64 name="g" valueReference="7" description="Filter model: gravity in the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact" start="0" unit="m/s2"/>
    <Float64 name="sample_period" valueReference="8" description="The filters' own sample clock (500 Hz)" causality="parameter" variability="fixed" initial="exact" start="0.002" unit="s"/>
    <Int32 name="bw_order" valueReference="9" description="Order of the Butterworth low-pass on the residuals" causality="parameter" variability="fixed" initial="exact" start="2"/>
    <Float64 name="bw_cutoff" valueReference="10" description="Cut-off of the Butterworth low-pass [Hz]" causality="parameter" variability="fixed" initial="exact" start="60"/>
    <Int32 name="window" valueReference="11" description="Samples in the Simpson window (odd; the report: 21)" causality="parameter" variability="fixed" initial="exact" start="21"/>
    <Float64 name="threshold_encoder" valueReference="12" description="Flag threshold of an encoder's window metric" causality="parameter" variability="fixed" initial="exact" start="0.002" unit="rad"/>
    <Float64 name="threshold_tach" valueReference="13" description="Flag threshold of a tachometer's window metric" causality="parameter" variability="fixed" initial="exact" start="0.02" unit="rad/s"/>
    <Float64 name="arming_time" valueReference="14" description="No flag before this time (the filters converge)" causality="parameter" variability="fixed" initial="exact" start="0.3" unit="s"/>
    <Float64 name="sigma_encoder" valueReference="15" description="Encoder noise the filters assume" causality="parameter" variability="fixed" initial="exact" start="0.0001" unit="rad"/>
    <Float64 name="sigma_tach" valueReference="16" description="Tachometer noise the filters assume" causality="parameter" variability="fixed" initial="exact" start="0.001" unit="rad/s"/>
    <Float64 name="q_accel" valueReference="17" description="Process noise spectral density on the joint accelerations [rad2/s3]" causality="parameter" variability="fixed" initial="exact" start="0.01"/>
    <Boolean name="replace" valueReference="18" description="Replace the isolated sensor's signal by its estimate" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="encoder_1" valueReference="19" description="Measured encoder_1" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="tach_1" valueReference="20" description="Measured tach_1" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="encoder_2" valueReference="21" description="Measured encoder_2" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="tach_2" valueReference="22" description="Measured tach_2" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="tau_1" valueReference="23" description="Torque applied at joint 1" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="tau_2" valueReference="24" description="Torque applied at joint 2" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="metric_encoder_1" valueReference="25" description="Window metric of the encoder_1 residual" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Boolean name="flag_encoder_1" valueReference="26" description="The encoder_1 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_encoder_1" valueReference="27" description="Windowed normalised innovation of the filter without encoder_1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_encoder_1" valueReference="28" description="The encoder_1 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="metric_tach_1" valueReference="29" description="Window metric of the tach_1 residual" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="flag_tach_1" valueReference="30" description="The tach_1 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_tach_1" valueReference="31" description="Windowed normalised innovation of the filter without tach_1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_tach_1" valueReference="32" description="The tach_1 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="metric_encoder_2" valueReference="33" description="Window metric of the encoder_2 residual" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Boolean name="flag_encoder_2" valueReference="34" description="The encoder_2 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_encoder_2" valueReference="35" description="Windowed normalised innovation of the filter without encoder_2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_encoder_2" valueReference="36" description="The encoder_2 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="metric_tach_2" valueReference="37" description="Window metric of the tach_2 residual" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="flag_tach_2" valueReference="38" description="The tach_2 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_tach_2" valueReference="39" description="Windowed normalised innovation of the filter without tach_2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_tach_2" valueReference="40" description="The tach_2 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="detected" valueReference="41" description="Any flag is raised" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="isolated" valueReference="42" description="The isolated sensor, latched" causality="output" variability="discrete" initial="calculated" declaredType="IsolatedSensor"/>
    <Float64 name="isolation_time" valueReference="43" description="When the sensor was isolated (-1: not yet)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="est_all_theta_1" valueReference="44" description="Estimate of theta_1 by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_all_theta_2" valueReference="45" description="Estimate of theta_2 by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_all_theta_1_dot" valueReference="46" description="Estimate of theta_1_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_all_theta_2_dot" valueReference="47" description="Estimate of theta_2_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_1_theta_1" valueReference="48" description="Estimate of theta_1 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_1_theta_2" valueReference="49" description="Estimate of theta_2 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_1_theta_1_dot" valueReference="50" description="Estimate of theta_1_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_1_theta_2_dot" valueReference="51" description="Estimate of theta_2_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_1_theta_1" valueReference="52" description="Estimate of theta_1 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_1_theta_2" valueReference="53" description="Estimate of theta_2 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_1_theta_1_dot" valueReference="54" description="Estimate of theta_1_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_1_theta_2_dot" valueReference="55" description="Estimate of theta_2_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_2_theta_1" valueReference="56" description="Estimate of theta_1 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_2_theta_2" valueReference="57" description="Estimate of theta_2 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_2_theta_1_dot" valueReference="58" description="Estimate of theta_1_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_2_theta_2_dot" valueReference="59" description="Estimate of theta_2_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_2_theta_1" valueReference="60" description="Estimate of theta_1 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_2_theta_2" valueReference="61" description="Estimate of theta_2 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_2_theta_1_dot" valueReference="62" description="Estimate of theta_1_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_2_theta_2_dot" valueReference="63" description="Estimate of theta_2_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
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
    <Output valueReference="49" dependencies=""/>
    <Output valueReference="50" dependencies=""/>
    <Output valueReference="51" dependencies=""/>
    <Output valueReference="52" dependencies=""/>
    <Output valueReference="53" dependencies=""/>
    <Output valueReference="54" dependencies=""/>
    <Output valueReference="55" dependencies=""/>
    <Output valueReference="56" dependencies=""/>
    <Output valueReference="57" dependencies=""/>
    <Output valueReference="58" dependencies=""/>
    <Output valueReference="59" dependencies=""/>
    <Output valueReference="60" dependencies=""/>
    <Output valueReference="61" dependencies=""/>
    <Output valueReference="62" dependencies=""/>
    <Output valueReference="63" dependencies=""/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="34"/>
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
    <InitialUnknown valueReference="49"/>
    <InitialUnknown valueReference="50"/>
    <InitialUnknown valueReference="51"/>
    <InitialUnknown valueReference="52"/>
    <InitialUnknown valueReference="53"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="55"/>
    <InitialUnknown valueReference="56"/>
    <InitialUnknown valueReference="57"/>
    <InitialUnknown valueReference="58"/>
    <InitialUnknown valueReference="59"/>
    <InitialUnknown valueReference="60"/>
    <InitialUnknown valueReference="61"/>
    <InitialUnknown valueReference="62"/>
    <InitialUnknown valueReference="63"/>
  </ModelStructure>
</fmiModelDescription>
