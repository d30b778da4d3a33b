<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="EkfFdi" instantiationToken="{7b212bcd-46df-ae36-74e3-89b8e9af6e49}" description="Bank of extended Kalman filters that detects, isolates (latched) and replaces a failed joint sensor; samples at 500 Hz on its own clock (SAND97-0522 FDI)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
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
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="FdiScheme" description="The detection and isolation scheme">
      <Item name="report" value="1" description="the report's: a closed-loop EKF per failure mode, a nominal linear Kalman filter for detection"/>
      <Item name="reduced_filters" value="2" description="open-loop filters on the commanded torque, one without each sensor predicting it"/>
    </EnumerationType>
    <EnumerationType name="JacobianDifferences" description="How the filters take their Jacobian: in closed form or by finite differences">
      <Item name="forward" value="1" description="forward differences: S evaluations of f per Jacobian (the stage's f(x) reused)"/>
      <Item name="central" value="2" description="central differences: 2S evaluations of f per Jacobian"/>
      <Item name="analytic" value="3" description="in closed form from the filter model's inverse-dynamics derivatives: no evaluation of f"/>
    </EnumerationType>
    <EnumerationType name="IsolatedSensor" description="The sensor the FDI isolated">
      <Item name="none" value="0" description="no sensor isolated"/>
      <Item name="encoder_1" value="1" description="encoder_1 failed"/>
      <Item name="tach_1" value="2" description="tach_1 failed"/>
      <Item name="encoder_2" value="3" description="encoder_2 failed"/>
      <Item name="tach_2" value="4" description="tach_2 failed"/>
    </EnumerationType>
    <EnumerationType name="CovarianceStages" description="Where the filters' covariance integral takes the Jacobian">
      <Item name="every_stage" value="1" description="F at each of the four RK4 stages: 4 Jacobians per sample"/>
      <Item name="ends" value="2" description="F at the first and last RK4 stages, linear in between (an O(h^2) error in F): 2 Jacobians per sample"/>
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
    <Float64 name="m_1" valueReference="1" description="Filter model: mass of link 1 (uniform rod)" causality="parameter" variability="fixed" initial="exact" start="25" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_1" valueReference="2" description="Filter model: length of link 1" causality="parameter" variability="fixed" initial="exact" start="1" unit="m" min="0.001" max="100"/>
    <Float64 name="b_1" valueReference="3" description="Filter model: viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="m_2" valueReference="4" description="Filter model: mass of link 2 (uniform rod)" causality="parameter" variability="fixed" initial="exact" start="15" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_2" valueReference="5" description="Filter model: length of link 2" causality="parameter" variability="fixed" initial="exact" start="0.8" unit="m" min="0.001" max="100"/>
    <Float64 name="b_2" valueReference="6" description="Filter model: viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="g" valueReference="7" description="Filter model: gravity in the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact" start="0" unit="m/s2" min="-100" max="100"/>
    <Enumeration name="scheme" valueReference="8" description="The detection and isolation scheme" causality="parameter" variability="fixed" initial="exact" declaredType="FdiScheme" start="1"/>
    <Enumeration name="jacobian" valueReference="9" description="The filters' Jacobian: in closed form from the arm model's derivatives, or by forward or central differences" causality="parameter" variability="fixed" initial="exact" declaredType="JacobianDifferences" start="3"/>
    <Float64 name="Kp_1" valueReference="10" description="The closed-loop model's proportional gain of joint 1 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact" start="100" unit="1/s2" min="0" max="10000"/>
    <Float64 name="Kd_1" valueReference="11" description="The closed-loop model's derivative gain of joint 1 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact" start="20" unit="1/s" min="0" max="200"/>
    <Float64 name="Kp_2" valueReference="12" description="The closed-loop model's proportional gain of joint 2 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact" start="100" unit="1/s2" min="0" max="10000"/>
    <Float64 name="Kd_2" valueReference="13" description="The closed-loop model's derivative gain of joint 2 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact" start="20" unit="1/s" min="0" max="200"/>
    <Float64 name="sample_period" valueReference="14" description="The filters' own sample clock (500 Hz)" causality="parameter" variability="fixed" initial="exact" start="0.002" unit="s" min="0.0001" max="0.005"/>
    <Int32 name="bw_order" valueReference="15" description="Order of the Butterworth low-pass on the residuals" causality="parameter" variability="fixed" initial="exact" start="2" min="1" max="8"/>
    <Float64 name="bw_cutoff" valueReference="16" description="Cut-off of the Butterworth low-pass [Hz]" causality="parameter" variability="fixed" initial="exact" start="60" min="0.1" max="240"/>
    <Int32 name="window" valueReference="17" description="Samples in the Simpson window (odd; the report: 21)" causality="parameter" variability="fixed" initial="exact" start="21" min="3" max="10001"/>
    <Float64 name="threshold_encoder" valueReference="18" description="Flag threshold of an encoder's window metric" causality="parameter" variability="fixed" initial="exact" start="0.002" unit="rad" min="1e-9" max="10"/>
    <Float64 name="threshold_tach" valueReference="19" description="Flag threshold of a tachometer's window metric" causality="parameter" variability="fixed" initial="exact" start="0.02" unit="rad/s" min="1e-9" max="100"/>
    <Float64 name="arming_time" valueReference="20" description="No flag before this time (the filters converge)" causality="parameter" variability="fixed" initial="exact" start="0.3" unit="s" min="0" max="1000000"/>
    <Float64 name="sigma_encoder" valueReference="21" description="Encoder noise the filters assume" causality="parameter" variability="fixed" initial="exact" start="0.0001" unit="rad" min="1e-9" max="1"/>
    <Float64 name="sigma_tach" valueReference="22" description="Tachometer noise the filters assume" causality="parameter" variability="fixed" initial="exact" start="0.001" unit="rad/s" min="1e-9" max="100"/>
    <Float64 name="q_accel" valueReference="23" description="Process noise spectral density on the joint accelerations [rad2/s3]" causality="parameter" variability="fixed" initial="exact" start="0.01" min="0" max="1000000"/>
    <Float64 name="initial_error_angle" valueReference="24" description="Error of the filters' initial angle estimates (added to the first reading)" causality="parameter" variability="fixed" initial="exact" start="0.02" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    <Float64 name="initial_error_rate" valueReference="25" description="Error of the filters' initial rate estimates (added to the first reading)" causality="parameter" variability="fixed" initial="exact" start="0.2" unit="rad/s" min="-100" max="100"/>
    <Float64 name="p0_angle" valueReference="26" description="Standard deviation the filters assume for their initial angles" causality="parameter" variability="fixed" initial="exact" start="0.0001" unit="rad" min="1e-9" max="10"/>
    <Float64 name="p0_rate" valueReference="27" description="Standard deviation the filters assume for their initial rates" causality="parameter" variability="fixed" initial="exact" start="0.001" unit="rad/s" min="1e-9" max="100"/>
    <Boolean name="replace" valueReference="28" description="Replace the isolated sensor's signal by its estimate" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Int32 name="confirm_samples" valueReference="29" description="Samples from the first flag to the isolation decision (0: at once, as the report)" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="100000"/>
    <Float64 name="unobservable_factor" valueReference="30" description="Report scheme: weight of the disagreement of a failure mode that leaves a joint angle unobservable (an encoder's)" causality="parameter" variability="fixed" initial="exact" start="1.4" min="0" max="100"/>
    <Float64 name="encoder_1" valueReference="31" description="Measured encoder_1" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="tach_1" valueReference="32" description="Measured tach_1" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="encoder_2" valueReference="33" description="Measured encoder_2" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="tach_2" valueReference="34" description="Measured tach_2" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="tau_1" valueReference="35" description="Torque commanded at joint 1 (reduced_filters)" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="tau_2" valueReference="36" description="Torque commanded at joint 2 (reduced_filters)" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="y_r_1" valueReference="37" description="Reference of joint 1 (the closed-loop models)" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_r_1_dot" valueReference="38" description="Rate of the reference of joint 1" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_1_ddot" valueReference="39" description="Acceleration of the reference of joint 1" causality="input" variability="continuous" start="0" unit="rad/s2"/>
    <Float64 name="y_r_2" valueReference="40" description="Reference of joint 2 (the closed-loop models)" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_r_2_dot" valueReference="41" description="Rate of the reference of joint 2" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_2_ddot" valueReference="42" description="Acceleration of the reference of joint 2" causality="input" variability="continuous" start="0" unit="rad/s2"/>
    <Float64 name="metric_encoder_1" valueReference="43" description="Window metric of the encoder_1 residual" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Boolean name="flag_encoder_1" valueReference="44" description="The encoder_1 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_encoder_1" valueReference="45" description="How far the filter without encoder_1 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="disagreement_encoder_1" valueReference="46" description="How far encoder_1 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_encoder_1" valueReference="47" description="The encoder_1 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="metric_tach_1" valueReference="48" description="Window metric of the tach_1 residual" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="flag_tach_1" valueReference="49" description="The tach_1 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_tach_1" valueReference="50" description="How far the filter without tach_1 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="disagreement_tach_1" valueReference="51" description="How far tach_1 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_tach_1" valueReference="52" description="The tach_1 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="metric_encoder_2" valueReference="53" description="Window metric of the encoder_2 residual" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Boolean name="flag_encoder_2" valueReference="54" description="The encoder_2 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_encoder_2" valueReference="55" description="How far the filter without encoder_2 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="disagreement_encoder_2" valueReference="56" description="How far encoder_2 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_encoder_2" valueReference="57" description="The encoder_2 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="metric_tach_2" valueReference="58" description="Window metric of the tach_2 residual" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="flag_tach_2" valueReference="59" description="The tach_2 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_tach_2" valueReference="60" description="How far the filter without tach_2 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="disagreement_tach_2" valueReference="61" description="How far tach_2 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_tach_2" valueReference="62" description="The tach_2 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="detected" valueReference="63" description="Any flag is raised" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="isolated" valueReference="64" description="The isolated sensor, latched" causality="output" variability="discrete" initial="calculated" declaredType="IsolatedSensor"/>
    <Float64 name="isolation_time" valueReference="65" description="When the sensor was isolated (-1: not yet)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="detection_time" valueReference="66" description="When the first flag was raised (-1: not yet)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="est_all_theta_1" valueReference="67" description="Estimate of theta_1 by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_all_theta_2" valueReference="68" description="Estimate of theta_2 by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_all_theta_1_dot" valueReference="69" description="Estimate of theta_1_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_all_theta_2_dot" valueReference="70" description="Estimate of theta_2_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_1_theta_1" valueReference="71" description="Estimate of theta_1 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_1_theta_2" valueReference="72" description="Estimate of theta_2 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_1_theta_1_dot" valueReference="73" description="Estimate of theta_1_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_1_theta_2_dot" valueReference="74" description="Estimate of theta_2_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_1_theta_1" valueReference="75" description="Estimate of theta_1 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_1_theta_2" valueReference="76" description="Estimate of theta_2 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_1_theta_1_dot" valueReference="77" description="Estimate of theta_1_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_1_theta_2_dot" valueReference="78" description="Estimate of theta_2_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_2_theta_1" valueReference="79" description="Estimate of theta_1 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_2_theta_2" valueReference="80" description="Estimate of theta_2 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_2_theta_1_dot" valueReference="81" description="Estimate of theta_1_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_2_theta_2_dot" valueReference="82" description="Estimate of theta_2_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_2_theta_1" valueReference="83" description="Estimate of theta_1 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_2_theta_2" valueReference="84" description="Estimate of theta_2 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_2_theta_1_dot" valueReference="85" description="Estimate of theta_1_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_2_theta_2_dot" valueReference="86" description="Estimate of theta_2_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="sync_at_arming" valueReference="87" description="At arming_time every filter restarts from the estimate of the filter with all sensors (those without an encoder cannot correct a start-up error in that angle)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Enumeration name="covariance_jacobians" valueReference="88" description="Where the filters' covariance integral takes the Jacobian: every RK4 stage, or the first and last (linear in between)" causality="parameter" variability="fixed" initial="exact" declaredType="CovarianceStages" start="2"/>
  </ModelVariables>
  <ModelStructure>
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
    <Output valueReference="64" dependencies=""/>
    <Output valueReference="65" dependencies=""/>
    <Output valueReference="66" dependencies=""/>
    <Output valueReference="67" dependencies=""/>
    <Output valueReference="68" dependencies=""/>
    <Output valueReference="69" dependencies=""/>
    <Output valueReference="70" dependencies=""/>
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
    <Output valueReference="81" dependencies=""/>
    <Output valueReference="82" dependencies=""/>
    <Output valueReference="83" dependencies=""/>
    <Output valueReference="84" dependencies=""/>
    <Output valueReference="85" dependencies=""/>
    <Output valueReference="86" dependencies=""/>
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
    <InitialUnknown valueReference="64"/>
    <InitialUnknown valueReference="65"/>
    <InitialUnknown valueReference="66"/>
    <InitialUnknown valueReference="67"/>
    <InitialUnknown valueReference="68"/>
    <InitialUnknown valueReference="69"/>
    <InitialUnknown valueReference="70"/>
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
    <InitialUnknown valueReference="81"/>
    <InitialUnknown valueReference="82"/>
    <InitialUnknown valueReference="83"/>
    <InitialUnknown valueReference="84"/>
    <InitialUnknown valueReference="85"/>
    <InitialUnknown valueReference="86"/>
  </ModelStructure>
</fmiModelDescription>
