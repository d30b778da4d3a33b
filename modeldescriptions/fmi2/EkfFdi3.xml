<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="EkfFdi3" guid="{9435ea06-2692-2eb5-ef57-181d15caf323}" description="Bank of extended Kalman filters that detects, isolates (latched) and replaces a failed joint sensor; samples at 500 Hz on its own clock (SAND97-0522 FDI)" generationTool="fmu-abi 0.2.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="EkfFdi3" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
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
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="FdiScheme" description="The detection and isolation scheme">
      <Enumeration>
        <Item name="report" value="1" description="the report's: a closed-loop EKF per failure mode, a nominal linear Kalman filter for detection"/>
        <Item name="reduced_filters" value="2" description="open-loop filters on the commanded torque, one without each sensor predicting it"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="JacobianDifferences" description="How the filters take their Jacobian: in closed form or by finite differences">
      <Enumeration>
        <Item name="forward" value="1" description="forward differences: S evaluations of f per Jacobian (the stage's f(x) reused)"/>
        <Item name="central" value="2" description="central differences: 2S evaluations of f per Jacobian"/>
        <Item name="analytic" value="3" description="in closed form from the filter model's inverse-dynamics derivatives: no evaluation of f"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="IsolatedSensor" description="The sensor the FDI isolated">
      <Enumeration>
        <Item name="none" value="0" description="no sensor isolated"/>
        <Item name="encoder_1" value="1" description="encoder_1 failed"/>
        <Item name="tach_1" value="2" description="tach_1 failed"/>
        <Item name="encoder_2" value="3" description="encoder_2 failed"/>
        <Item name="tach_2" value="4" description="tach_2 failed"/>
        <Item name="encoder_3" value="5" description="encoder_3 failed"/>
        <Item name="tach_3" value="6" description="tach_3 failed"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CovarianceStages" description="Where the filters' covariance integral takes the Jacobian">
      <Enumeration>
        <Item name="every_stage" value="1" description="F at each of the four RK4 stages: 4 Jacobians per sample"/>
        <Item name="ends" value="2" description="F at the first and last RK4 stages, linear in between (an O(h^2) error in F): 2 Jacobians per sample"/>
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
    <ScalarVariable name="m_1" valueReference="1" description="Filter model: mass of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="20" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_1" valueReference="2" description="Filter model: length of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="lc_1" valueReference="3" description="Filter model: centre of mass of link 1 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="I_1" valueReference="4" description="Filter model: inertia of link 1 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0666666666666669" unit="kg.m2" min="1e-6" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="b_1" valueReference="5" description="Filter model: viscous friction of joint 1 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="m_2" valueReference="6" description="Filter model: mass of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="15" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_2" valueReference="7" description="Filter model: length of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="lc_2" valueReference="8" description="Filter model: centre of mass of link 2 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="I_2" valueReference="9" description="Filter model: inertia of link 2 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8000000000000002" unit="kg.m2" min="1e-6" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="b_2" valueReference="10" description="Filter model: viscous friction of joint 2 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="m_3" valueReference="11" description="Filter model: mass of link 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="10" unit="kg" min="0.001" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="l_3" valueReference="12" description="Filter model: length of link 3" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8" unit="m" min="0.001" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="lc_3" valueReference="13" description="Filter model: centre of mass of link 3 from its joint (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4" unit="m" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="I_3" valueReference="14" description="Filter model: inertia of link 3 about its centre of mass (ignored for uniform links)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5333333333333334" unit="kg.m2" min="1e-6" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="b_3" valueReference="15" description="Filter model: viscous friction of joint 3 [N.m.s/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="16" description="Filter model: gravity along -y of the plane of motion (0: horizontal plane)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m/s2" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="uniform_links" valueReference="17" description="Links are uniform rods: lc_i = l_i/2, I_i = m_i l_i^2/12" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="scheme" valueReference="18" description="The detection and isolation scheme" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="FdiScheme" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="jacobian" valueReference="19" description="The filters' Jacobian: in closed form from the arm model's derivatives, or by forward or central differences" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="JacobianDifferences" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="Kp_1" valueReference="20" description="The closed-loop model's proportional gain of joint 1 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact">
      <Real start="100" unit="1/s2" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="Kd_1" valueReference="21" description="The closed-loop model's derivative gain of joint 1 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact">
      <Real start="20" unit="1/s" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="Kp_2" valueReference="22" description="The closed-loop model's proportional gain of joint 2 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact">
      <Real start="100" unit="1/s2" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="Kd_2" valueReference="23" description="The closed-loop model's derivative gain of joint 2 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact">
      <Real start="20" unit="1/s" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="Kp_3" valueReference="24" description="The closed-loop model's proportional gain of joint 3 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact">
      <Real start="100" unit="1/s2" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="Kd_3" valueReference="25" description="The closed-loop model's derivative gain of joint 3 (the CT-PD's)" causality="parameter" variability="fixed" initial="exact">
      <Real start="20" unit="1/s" min="0" max="200"/>
    </ScalarVariable>
    <ScalarVariable name="sample_period" valueReference="26" description="The filters' own sample clock (500 Hz)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.002" unit="s" min="0.0001" max="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="bw_order" valueReference="27" description="Order of the Butterworth low-pass on the residuals" causality="parameter" variability="fixed" initial="exact">
      <Integer start="2" min="1" max="8"/>
    </ScalarVariable>
    <ScalarVariable name="bw_cutoff" valueReference="28" description="Cut-off of the Butterworth low-pass [Hz]" causality="parameter" variability="fixed" initial="exact">
      <Real start="60" min="0.1" max="240"/>
    </ScalarVariable>
    <ScalarVariable name="window" valueReference="29" description="Samples in the Simpson window (odd; the report: 21)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="21" min="3" max="10001"/>
    </ScalarVariable>
    <ScalarVariable name="threshold_encoder" valueReference="30" description="Flag threshold of an encoder's window metric" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.002" unit="rad" min="1e-9" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="threshold_tach" valueReference="31" description="Flag threshold of a tachometer's window metric" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.02" unit="rad/s" min="1e-9" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="arming_time" valueReference="32" description="No flag before this time (the filters converge)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="s" min="0" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_encoder" valueReference="33" description="Encoder noise the filters assume" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="rad" min="1e-9" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_tach" valueReference="34" description="Tachometer noise the filters assume" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="rad/s" min="1e-9" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="q_accel" valueReference="35" description="Process noise spectral density on the joint accelerations [rad2/s3]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.01" min="0" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="initial_error_angle" valueReference="36" description="Error of the filters' initial angle estimates (added to the first reading)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.02" unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="initial_error_rate" valueReference="37" description="Error of the filters' initial rate estimates (added to the first reading)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="rad/s" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="p0_angle" valueReference="38" description="Standard deviation the filters assume for their initial angles" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="rad" min="1e-9" max="10"/>
    </ScalarVariable>
    <ScalarVariable name="p0_rate" valueReference="39" description="Standard deviation the filters assume for their initial rates" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="rad/s" min="1e-9" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="replace" valueReference="40" description="Replace the isolated sensor's signal by its estimate" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="confirm_samples" valueReference="41" description="Samples from the first flag to the isolation decision (0: at once, as the report)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0" min="0" max="100000"/>
    </ScalarVariable>
    <ScalarVariable name="unobservable_factor" valueReference="42" description="Report scheme: weight of the disagreement of a failure mode that leaves a joint angle unobservable (an encoder's)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.4" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_1" valueReference="43" description="Measured encoder_1" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tach_1" valueReference="44" description="Measured tach_1" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_2" valueReference="45" description="Measured encoder_2" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tach_2" valueReference="46" description="Measured tach_2" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_3" valueReference="47" description="Measured encoder_3" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tach_3" valueReference="48" description="Measured tach_3" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="tau_1" valueReference="49" description="Torque commanded at joint 1 (reduced_filters)" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_2" valueReference="50" description="Torque commanded at joint 2 (reduced_filters)" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_3" valueReference="51" description="Torque commanded at joint 3 (reduced_filters)" causality="input" variability="continuous">
      <Real start="0" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_1" valueReference="52" description="Reference of joint 1 (the closed-loop models)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_1_dot" valueReference="53" description="Rate of the reference of joint 1" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_1_ddot" valueReference="54" description="Acceleration of the reference of joint 1" causality="input" variability="continuous">
      <Real start="0" unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_2" valueReference="55" description="Reference of joint 2 (the closed-loop models)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_2_dot" valueReference="56" description="Rate of the reference of joint 2" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_2_ddot" valueReference="57" description="Acceleration of the reference of joint 2" causality="input" variability="continuous">
      <Real start="0" unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_3" valueReference="58" description="Reference of joint 3 (the closed-loop models)" causality="input" variability="continuous">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_3_dot" valueReference="59" description="Rate of the reference of joint 3" causality="input" variability="continuous">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="y_r_3_ddot" valueReference="60" description="Acceleration of the reference of joint 3" causality="input" variability="continuous">
      <Real start="0" unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="metric_encoder_1" valueReference="61" description="Window metric of the encoder_1 residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="flag_encoder_1" valueReference="62" description="The encoder_1 metric is above its threshold" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="consistency_no_encoder_1" valueReference="63" description="How far the filter without encoder_1 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="disagreement_encoder_1" valueReference="64" description="How far encoder_1 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="use_encoder_1" valueReference="65" description="The encoder_1 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="metric_tach_1" valueReference="66" description="Window metric of the tach_1 residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="flag_tach_1" valueReference="67" description="The tach_1 metric is above its threshold" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="consistency_no_tach_1" valueReference="68" description="How far the filter without tach_1 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="disagreement_tach_1" valueReference="69" description="How far tach_1 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="use_tach_1" valueReference="70" description="The tach_1 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="metric_encoder_2" valueReference="71" description="Window metric of the encoder_2 residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="flag_encoder_2" valueReference="72" description="The encoder_2 metric is above its threshold" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="consistency_no_encoder_2" valueReference="73" description="How far the filter without encoder_2 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="disagreement_encoder_2" valueReference="74" description="How far encoder_2 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="use_encoder_2" valueReference="75" description="The encoder_2 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="metric_tach_2" valueReference="76" description="Window metric of the tach_2 residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="flag_tach_2" valueReference="77" description="The tach_2 metric is above its threshold" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="consistency_no_tach_2" valueReference="78" description="How far the filter without tach_2 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="disagreement_tach_2" valueReference="79" description="How far tach_2 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="use_tach_2" valueReference="80" description="The tach_2 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="metric_encoder_3" valueReference="81" description="Window metric of the encoder_3 residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="flag_encoder_3" valueReference="82" description="The encoder_3 metric is above its threshold" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="consistency_no_encoder_3" valueReference="83" description="How far the filter without encoder_3 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="disagreement_encoder_3" valueReference="84" description="How far encoder_3 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="use_encoder_3" valueReference="85" description="The encoder_3 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="metric_tach_3" valueReference="86" description="Window metric of the tach_3 residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="flag_tach_3" valueReference="87" description="The tach_3 metric is above its threshold" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="consistency_no_tach_3" valueReference="88" description="How far the filter without tach_3 is from the sensors it uses (the isolation picks the smallest)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="disagreement_tach_3" valueReference="89" description="How far tach_3 is from the filter without it, in thresholds (report scheme's isolation)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="use_tach_3" valueReference="90" description="The tach_3 signal to use: measured, or estimated once isolated" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="detected" valueReference="91" description="Any flag is raised" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="isolated" valueReference="92" description="The isolated sensor, latched" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="IsolatedSensor"/>
    </ScalarVariable>
    <ScalarVariable name="isolation_time" valueReference="93" description="When the sensor was isolated (-1: not yet)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="detection_time" valueReference="94" description="When the first flag was raised (-1: not yet)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="est_all_theta_1" valueReference="95" description="Estimate of theta_1 by the filter with all sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_all_theta_2" valueReference="96" description="Estimate of theta_2 by the filter with all sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_all_theta_3" valueReference="97" description="Estimate of theta_3 by the filter with all sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_all_theta_1_dot" valueReference="98" description="Estimate of theta_1_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_all_theta_2_dot" valueReference="99" description="Estimate of theta_2_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_all_theta_3_dot" valueReference="100" description="Estimate of theta_3_dot by the filter with all sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_1_theta_1" valueReference="101" description="Estimate of theta_1 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_1_theta_2" valueReference="102" description="Estimate of theta_2 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_1_theta_3" valueReference="103" description="Estimate of theta_3 by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_1_theta_1_dot" valueReference="104" description="Estimate of theta_1_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_1_theta_2_dot" valueReference="105" description="Estimate of theta_2_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_1_theta_3_dot" valueReference="106" description="Estimate of theta_3_dot by the filter with no_encoder_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_1_theta_1" valueReference="107" description="Estimate of theta_1 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_1_theta_2" valueReference="108" description="Estimate of theta_2 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_1_theta_3" valueReference="109" description="Estimate of theta_3 by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_1_theta_1_dot" valueReference="110" description="Estimate of theta_1_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_1_theta_2_dot" valueReference="111" description="Estimate of theta_2_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_1_theta_3_dot" valueReference="112" description="Estimate of theta_3_dot by the filter with no_tach_1 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_2_theta_1" valueReference="113" description="Estimate of theta_1 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_2_theta_2" valueReference="114" description="Estimate of theta_2 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_2_theta_3" valueReference="115" description="Estimate of theta_3 by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_2_theta_1_dot" valueReference="116" description="Estimate of theta_1_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_2_theta_2_dot" valueReference="117" description="Estimate of theta_2_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_2_theta_3_dot" valueReference="118" description="Estimate of theta_3_dot by the filter with no_encoder_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_2_theta_1" valueReference="119" description="Estimate of theta_1 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_2_theta_2" valueReference="120" description="Estimate of theta_2 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_2_theta_3" valueReference="121" description="Estimate of theta_3 by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_2_theta_1_dot" valueReference="122" description="Estimate of theta_1_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_2_theta_2_dot" valueReference="123" description="Estimate of theta_2_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_2_theta_3_dot" valueReference="124" description="Estimate of theta_3_dot by the filter with no_tach_2 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_3_theta_1" valueReference="125" description="Estimate of theta_1 by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_3_theta_2" valueReference="126" description="Estimate of theta_2 by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_3_theta_3" valueReference="127" description="Estimate of theta_3 by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_3_theta_1_dot" valueReference="128" description="Estimate of theta_1_dot by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_3_theta_2_dot" valueReference="129" description="Estimate of theta_2_dot by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_encoder_3_theta_3_dot" valueReference="130" description="Estimate of theta_3_dot by the filter with no_encoder_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_3_theta_1" valueReference="131" description="Estimate of theta_1 by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_3_theta_2" valueReference="132" description="Estimate of theta_2 by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_3_theta_3" valueReference="133" description="Estimate of theta_3 by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_3_theta_1_dot" valueReference="134" description="Estimate of theta_1_dot by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_3_theta_2_dot" valueReference="135" description="Estimate of theta_2_dot by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="est_no_tach_3_theta_3_dot" valueReference="136" description="Estimate of theta_3_dot by the filter with no_tach_3 sensors" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="sync_at_arming" valueReference="137" description="At arming_time every filter restarts from the estimate of the filter with all sensors (those without an encoder cannot correct a start-up error in that angle)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="covariance_jacobians" valueReference="138" description="Where the filters' covariance integral takes the Jacobian: every RK4 stage, or the first and last (linear in between)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="CovarianceStages" start="2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
