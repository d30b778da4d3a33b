<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="EkfFdi3" instantiationToken="{dad38688-48ef-c428-f122-c4d3b85aacbd}" description="Bank of extended Kalman filters that detects, isolates (latched) and replaces a failed joint sensor; samples at 500 Hz on its own clock (SAND97-0522 FDI)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="EkfFdi3" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" hasEventMode="false"/>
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
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
      <Item name="encoder_3" value="5" description="encoder_3 failed"/>
      <Item name="tach_3" value="6" description="tach_3 failed"/>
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
    <Float64 name="m_1" valueReference="1" description="Filter model: mass of link 1" causality="parameter" variability="fixed" initial="exact" start="20" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_1" valueReference="2" description="Filter model: length of link 1" causality="parameter" variability="fixed" initial="exact" start="0.8" unit="m" min="0.001" max="100"/>
    <Float64 name="lc_1" valueReference="3" description="Filter model: centre of mass of link 1 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.4" unit="m" min="0" max="100"/>
    <Float64 name="I_1" valueReference="4" description="Filter model: inertia of link 1 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="1.0666666666666669" unit="kg.m2" min="1e-6" max="10000"/>
    <Float64 name="b_1" valueReference="5" description="Filter model: viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="m_2" valueReference="6" description="Filter model: mass of link 2" causality="parameter" variability="fixed" initial="exact" start="15" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_2" valueReference="7" description="Filter model: length of link 2" causality="parameter" variability="fixed" initial="exact" start="0.8" unit="m" min="0.001" max="100"/>
    <Float64 name="lc_2" valueReference="8" description="Filter model: centre of mass of link 2 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.4" unit="m" min="0" max="100"/>
    <Float64 name="I_2" valueReference="9" description="Filter model: inertia of link 2 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.8000000000000002" unit="kg.m2" min="1e-6" max="10000"/>
    <Float64 name="b_2" valueReference="10" description="Filter model: viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="m_3" valueReference="11" description="Filter model: mass of link 3" causality="parameter" variability="fixed" initial="exact" start="10" unit="kg" min="0.001" max="10000"/>
    <Float64 name="l_3" valueReference="12" description="Filter model: length of link 3" causality="parameter" variability="fixed" initial="exact" start="0.8" unit="m" min="0.001" max="100"/>
    <Float64 name="lc_3" valueReference="13" description="Filter model: centre of mass of link 3 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.4" unit="m" min="0" max="100"/>
    <Float64 name="I_3" valueReference="14" description="Filter model: inertia of link 3 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact" start="0.5333333333333334" unit="kg.m2" min="1e-6" max="10000"/>
    <Float64 name="b_3" valueReference="15" description="Filter model: viscous friction of joint 3 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="200"/>
    <Float64 name="g" valueReference="16" description="Filter model: gravity along -y of the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact" start="0" unit="m/s2" min="-100" max="100"/>
    <Boolean name="uniform_links" valueReference="17" description="Links are uniform rods: lc_i = l_i/2, I_i = m_i l_i^2/12" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Enumeration name="scheme" valueReference="18" description="The detection and isolation scheme" causality="parameter" variability="fixed" initial="exact" declaredType="FdiScheme" start="1"/>
    <Enumeration name="jacobian" valueReference="19" description="The filters' Jacobian: in closed form from the arm model's derivatives, or by forward or central differences" causality="parameter" variability="fixed" initial="exact" declaredType="JacobianDifferences" start="3"/>
    <Float64 name="Kp_1" valueReference="20" description="The closed-loop model's proportional gain of joint 1 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact" start="100" unit="1/s2" min="0" max="10000"/>
    <Float64 name="Kd_1" valueReference="21" description="The closed-loop model's derivative gain of joint 1 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact" start="20" unit="1/s" min="0" max="200"/>
    <Float64 name="Kp_2" valueReference="22" description="The closed-loop model's proportional gain of joint 2 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact" start="100" unit="1/s2" min="0" max="10000"/>
    <Float64 name="Kd_2" valueReference="23" description="The closed-loop model's derivative gain of joint 2 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact" start="20" unit="1/s" min="0" max="200"/>
    <Float64 name="Kp_3" valueReference="24" description="The closed-loop model's proportional gain of joint 3 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact" start="100" unit="1/s2" min="0" max="10000"/>
    <Float64 name="Kd_3" valueReference="25" description="The closed-loop model's derivative gain of joint 3 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact" start="20" unit="1/s" min="0" max="200"/>
    <Float64 name="sample_period" valueReference="26" description="The filters' own sample clock (500 Hz)" causality="parameter" variability="fixed" initial="exact" start="0.002" unit="s" min="0.0001" max="0.005"/>
    <Int32 name="bw_order" valueReference="27" description="Order of the Butterworth low-pass on the residuals" causality="parameter" variability="fixed" initial="exact" start="2" min="1" max="8"/>
    <Float64 name="bw_cutoff" valueReference="28" description="Cut-off of the Butterworth low-pass [Hz]" causality="parameter" variability="fixed" initial="exact" start="60" min="0.1" max="240"/>
    <Int32 name="window" valueReference="29" description="Samples in the Simpson window (odd; the report: 21)" causality="parameter" variability="fixed" initial="exact" start="21" min="3" max="10001"/>
    <Float64 name="threshold_encoder" valueReference="30" description="Flag threshold of an encoder's window metric" causality="parameter" variability="fixed" initial="exact" start="0.002" unit="rad" min="1e-9" max="10"/>
    <Float64 name="threshold_tach" valueReference="31" description="Flag threshold of a tachometer's window metric" causality="parameter" variability="fixed" initial="exact" start="0.02" unit="rad/s" min="1e-9" max="100"/>
    <Float64 name="arming_time" valueReference="32" description="No flag before this time (the filters converge)" causality="parameter" variability="fixed" initial="exact" start="0.3" unit="s" min="0" max="1000000"/>
    <Float64 name="sigma_encoder" valueReference="33" description="Encoder noise the filters assume" causality="parameter" variability="fixed" initial="exact" start="0.0001" unit="rad" min="1e-9" max="1"/>
    <Float64 name="sigma_tach" valueReference="34" description="Tachometer noise the filters assume" causality="parameter" variability="fixed" initial="exact" start="0.001" unit="rad/s" min="1e-9" max="100"/>
    <Float64 name="q_accel" valueReference="35" description="Process noise spectral density on the joint accelerations [rad2/s3]" causality="parameter" variability="fixed" initial="exact" start="0.01" min="0" max="1000000"/>
    <Float64 name="initial_error_angle" valueReference="36" description="Error of the filters' initial angle estimates (added to the first reading)" causality="parameter" variability="fixed" initial="exact" start="0.02" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    <Float64 name="initial_error_rate" valueReference="37" description="Error of the filters' initial rate estimates (added to the first reading)" causality="parameter" variability="fixed" initial="exact" start="0.2" unit="rad/s" min="-100" max="100"/>
    <Float64 name="p0_angle" valueReference="38" description="Standard deviation the filters assume for their initial angles" causality="parameter" variability="fixed" initial="exact" start="0.0001" unit="rad" min="1e-9" max="10"/>
    <Float64 name="p0_rate" valueReference="39" description="Standard deviation the filters assume for their initial rates" causality="parameter" variability="fixed" initial="exact" start="0.001" unit="rad/s" min="1e-9" max="100"/>
    <Boolean name="replace" valueReference="40" description="Replace the isolated sensor's signal by its estimate" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Int32 name="confirm_samples" valueReference="41" description="Samples from the first flag to the isolation decision (0: at once, as the report)" causality="parameter" variability="fixed" initial="exact" start="0" min="0" max="100000"/>
    <Float64 name="unobservable_factor" valueReference="42" description="Report scheme: weight of the disagreement of a failure mode that leaves a joint angle unobservable (an encoder's)" causality="parameter" variability="fixed" initial="exact" start="1.4" min="0" max="100"/>
    <Float64 name="encoder_1" valueReference="43" description="Measured encoder_1" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="tach_1" valueReference="44" description="Measured tach_1" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="encoder_2" valueReference="45" description="Measured encoder_2" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="tach_2" valueReference="46" description="Measured tach_2" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="encoder_3" valueReference="47" description="Measured encoder_3" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="tach_3" valueReference="48" description="Measured tach_3" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="tau_1" valueReference="49" description="Torque commanded at joint 1 (reduced_filters)" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="tau_2" valueReference="50" description="Torque commanded at joint 2 (reduced_filters)" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="tau_3" valueReference="51" description="Torque commanded at joint 3 (reduced_filters)" causality="input" variability="continuous" start="0" unit="N.m"/>
    <Float64 name="y_r_1" valueReference="52" description="Reference of joint 1 (the closed-loop models)" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_r_1_dot" valueReference="53" description="Rate of the reference of joint 1" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_1_ddot" valueReference="54" description="Acceleration of the reference of joint 1" causality="input" variability="continuous" start="0" unit="rad/s2"/>
    <Float64 name="y_r_2" valueReference="55" description="Reference of joint 2 (the closed-loop models)" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_r_2_dot" valueReference="56" description="Rate of the reference of joint 2" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_2_ddot" valueReference="57" description="Acceleration of the reference of joint 2" causality="input" variability="continuous" start="0" unit="rad/s2"/>
    <Float64 name="y_r_3" valueReference="58" description="Reference of joint 3 (the closed-loop models)" causality="input" variability="continuous" start="0" unit="rad"/>
    <Float64 name="y_r_3_dot" valueReference="59" description="Rate of the reference of joint 3" causality="input" variability="continuous" start="0" unit="rad/s"/>
    <Float64 name="y_r_3_ddot" valueReference="60" description="Acceleration of the reference of joint 3" causality="input" variability="continuous" start="0" unit="rad/s2"/>
    <Float64 name="metric_encoder_1" valueReference="61" description="Window metric of the encoder_1 residual" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Boolean name="flag_encoder_1" valueReference="62" description="The encoder_1 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_encoder_1" valueReference="63" description="How far the filter without encoder_1 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="disagreement_encoder_1" valueReference="64" description="How far encoder_1 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_encoder_1" valueReference="65" description="The encoder_1 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="metric_tach_1" valueReference="66" description="Window metric of the tach_1 residual" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="flag_tach_1" valueReference="67" description="The tach_1 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_tach_1" valueReference="68" description="How far the filter without tach_1 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="disagreement_tach_1" valueReference="69" description="How far tach_1 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_tach_1" valueReference="70" description="The tach_1 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="metric_encoder_2" valueReference="71" description="Window metric of the encoder_2 residual" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Boolean name="flag_encoder_2" valueReference="72" description="The encoder_2 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_encoder_2" valueReference="73" description="How far the filter without encoder_2 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="disagreement_encoder_2" valueReference="74" description="How far encoder_2 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_encoder_2" valueReference="75" description="The encoder_2 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="metric_tach_2" valueReference="76" description="Window metric of the tach_2 residual" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="flag_tach_2" valueReference="77" description="The tach_2 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_tach_2" valueReference="78" description="How far the filter without tach_2 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="disagreement_tach_2" valueReference="79" description="How far tach_2 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_tach_2" valueReference="80" description="The tach_2 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="metric_encoder_3" valueReference="81" description="Window metric of the encoder_3 residual" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Boolean name="flag_encoder_3" valueReference="82" description="The encoder_3 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_encoder_3" valueReference="83" description="How far the filter without encoder_3 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="disagreement_encoder_3" valueReference="84" description="How far encoder_3 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_encoder_3" valueReference="85" description="The encoder_3 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="metric_tach_3" valueReference="86" description="Window metric of the tach_3 residual" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="flag_tach_3" valueReference="87" description="The tach_3 metric is above its threshold" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="consistency_no_tach_3" valueReference="88" description="How far the filter without tach_3 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="disagreement_tach_3" valueReference="89" description="How far tach_3 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="use_tach_3" valueReference="90" description="The tach_3 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="detected" valueReference="91" description="Any flag is raised" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="isolated" valueReference="92" description="The isolated sensor, latched" causality="output" variability="discrete" initial="calculated" declaredType="IsolatedSensor"/>
    <Float64 name="isolation_time" valueReference="93" description="When the sensor was isolated (-1: not yet)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="detection_time" valueReference="94" description="When the first flag was raised (-1: not yet)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="est_all_theta_1" valueReference="95" description="Estimate of theta_1 by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_all_theta_2" valueReference="96" description="Estimate of theta_2 by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_all_theta_3" valueReference="97" description="Estimate of theta_3 by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_all_theta_1_dot" valueReference="98" description="Estimate of theta_1_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_all_theta_2_dot" valueReference="99" description="Estimate of theta_2_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_all_theta_3_dot" valueReference="100" description="Estimate of theta_3_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_1_theta_1" valueReference="101" description="Estimate of theta_1 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_1_theta_2" valueReference="102" description="Estimate of theta_2 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_1_theta_3" valueReference="103" description="Estimate of theta_3 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_1_theta_1_dot" valueReference="104" description="Estimate of theta_1_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_1_theta_2_dot" valueReference="105" description="Estimate of theta_2_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_1_theta_3_dot" valueReference="106" description="Estimate of theta_3_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_1_theta_1" valueReference="107" description="Estimate of theta_1 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_1_theta_2" valueReference="108" description="Estimate of theta_2 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_1_theta_3" valueReference="109" description="Estimate of theta_3 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_1_theta_1_dot" valueReference="110" description="Estimate of theta_1_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_1_theta_2_dot" valueReference="111" description="Estimate of theta_2_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_1_theta_3_dot" valueReference="112" description="Estimate of theta_3_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_2_theta_1" valueReference="113" description="Estimate of theta_1 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_2_theta_2" valueReference="114" description="Estimate of theta_2 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_2_theta_3" valueReference="115" description="Estimate of theta_3 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_2_theta_1_dot" valueReference="116" description="Estimate of theta_1_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_2_theta_2_dot" valueReference="117" description="Estimate of theta_2_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_2_theta_3_dot" valueReference="118" description="Estimate of theta_3_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_2_theta_1" valueReference="119" description="Estimate of theta_1 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_2_theta_2" valueReference="120" description="Estimate of theta_2 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_2_theta_3" valueReference="121" description="Estimate of theta_3 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_2_theta_1_dot" valueReference="122" description="Estimate of theta_1_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_2_theta_2_dot" valueReference="123" description="Estimate of theta_2_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_2_theta_3_dot" valueReference="124" description="Estimate of theta_3_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_3_theta_1" valueReference="125" description="Estimate of theta_1 by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_3_theta_2" valueReference="126" description="Estimate of theta_2 by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_3_theta_3" valueReference="127" description="Estimate of theta_3 by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_encoder_3_theta_1_dot" valueReference="128" description="Estimate of theta_1_dot by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_3_theta_2_dot" valueReference="129" description="Estimate of theta_2_dot by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_encoder_3_theta_3_dot" valueReference="130" description="Estimate of theta_3_dot by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_3_theta_1" valueReference="131" description="Estimate of theta_1 by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_3_theta_2" valueReference="132" description="Estimate of theta_2 by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_3_theta_3" valueReference="133" description="Estimate of theta_3 by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="est_no_tach_3_theta_1_dot" valueReference="134" description="Estimate of theta_1_dot by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_3_theta_2_dot" valueReference="135" description="Estimate of theta_2_dot by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="est_no_tach_3_theta_3_dot" valueReference="136" description="Estimate of theta_3_dot by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Boolean name="sync_at_arming" valueReference="137" description="At arming_time every filter restarts from the estimate of the filter with all sensors (those without an encoder cannot correct a start-up error in that angle)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Enumeration name="covariance_jacobians" valueReference="138" description="Where the filters' covariance integral takes the Jacobian: every RK4 stage, or the first and last (linear in between)" causality="parameter" variability="fixed" initial="exact" declaredType="CovarianceStages" start="2"/>
  </ModelVariables>
  <ModelStructure>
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
    <Output valueReference="87" dependencies=""/>
    <Output valueReference="88" dependencies=""/>
    <Output valueReference="89" dependencies=""/>
    <Output valueReference="90" dependencies=""/>
    <Output valueReference="91" dependencies=""/>
    <Output valueReference="92" dependencies=""/>
    <Output valueReference="93" dependencies=""/>
    <Output valueReference="94" dependencies=""/>
    <Output valueReference="95" dependencies=""/>
    <Output valueReference="96" dependencies=""/>
    <Output valueReference="97" dependencies=""/>
    <Output valueReference="98" dependencies=""/>
    <Output valueReference="99" dependencies=""/>
    <Output valueReference="100" dependencies=""/>
    <Output valueReference="101" dependencies=""/>
    <Output valueReference="102" dependencies=""/>
    <Output valueReference="103" dependencies=""/>
    <Output valueReference="104" dependencies=""/>
    <Output valueReference="105" dependencies=""/>
    <Output valueReference="106" dependencies=""/>
    <Output valueReference="107" dependencies=""/>
    <Output valueReference="108" dependencies=""/>
    <Output valueReference="109" dependencies=""/>
    <Output valueReference="110" dependencies=""/>
    <Output valueReference="111" dependencies=""/>
    <Output valueReference="112" dependencies=""/>
    <Output valueReference="113" dependencies=""/>
    <Output valueReference="114" dependencies=""/>
    <Output valueReference="115" dependencies=""/>
    <Output valueReference="116" dependencies=""/>
    <Output valueReference="117" dependencies=""/>
    <Output valueReference="118" dependencies=""/>
    <Output valueReference="119" dependencies=""/>
    <Output valueReference="120" dependencies=""/>
    <Output valueReference="121" dependencies=""/>
    <Output valueReference="122" dependencies=""/>
    <Output valueReference="123" dependencies=""/>
    <Output valueReference="124" dependencies=""/>
    <Output valueReference="125" dependencies=""/>
    <Output valueReference="126" dependencies=""/>
    <Output valueReference="127" dependencies=""/>
    <Output valueReference="128" dependencies=""/>
    <Output valueReference="129" dependencies=""/>
    <Output valueReference="130" dependencies=""/>
    <Output valueReference="131" dependencies=""/>
    <Output valueReference="132" dependencies=""/>
    <Output valueReference="133" dependencies=""/>
    <Output valueReference="134" dependencies=""/>
    <Output valueReference="135" dependencies=""/>
    <Output valueReference="136" dependencies=""/>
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
    <InitialUnknown valueReference="87"/>
    <InitialUnknown valueReference="88"/>
    <InitialUnknown valueReference="89"/>
    <InitialUnknown valueReference="90"/>
    <InitialUnknown valueReference="91"/>
    <InitialUnknown valueReference="92"/>
    <InitialUnknown valueReference="93"/>
    <InitialUnknown valueReference="94"/>
    <InitialUnknown valueReference="95"/>
    <InitialUnknown valueReference="96"/>
    <InitialUnknown valueReference="97"/>
    <InitialUnknown valueReference="98"/>
    <InitialUnknown valueReference="99"/>
    <InitialUnknown valueReference="100"/>
    <InitialUnknown valueReference="101"/>
    <InitialUnknown valueReference="102"/>
    <InitialUnknown valueReference="103"/>
    <InitialUnknown valueReference="104"/>
    <InitialUnknown valueReference="105"/>
    <InitialUnknown valueReference="106"/>
    <InitialUnknown valueReference="107"/>
    <InitialUnknown valueReference="108"/>
    <InitialUnknown valueReference="109"/>
    <InitialUnknown valueReference="110"/>
    <InitialUnknown valueReference="111"/>
    <InitialUnknown valueReference="112"/>
    <InitialUnknown valueReference="113"/>
    <InitialUnknown valueReference="114"/>
    <InitialUnknown valueReference="115"/>
    <InitialUnknown valueReference="116"/>
    <InitialUnknown valueReference="117"/>
    <InitialUnknown valueReference="118"/>
    <InitialUnknown valueReference="119"/>
    <InitialUnknown valueReference="120"/>
    <InitialUnknown valueReference="121"/>
    <InitialUnknown valueReference="122"/>
    <InitialUnknown valueReference="123"/>
    <InitialUnknown valueReference="124"/>
    <InitialUnknown valueReference="125"/>
    <InitialUnknown valueReference="126"/>
    <InitialUnknown valueReference="127"/>
    <InitialUnknown valueReference="128"/>
    <InitialUnknown valueReference="129"/>
    <InitialUnknown valueReference="130"/>
    <InitialUnknown valueReference="131"/>
    <InitialUnknown valueReference="132"/>
    <InitialUnknown valueReference="133"/>
    <InitialUnknown valueReference="134"/>
    <InitialUnknown valueReference="135"/>
    <InitialUnknown valueReference="136"/>
  </ModelStructure>
</fmiModelDescription>
