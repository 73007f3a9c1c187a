<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BalanceController" instantiationToken="{97b00052-8621-8a7c-9717-38f6a5518572}" description="High-level ballbot controller (Abdelrahim et al. 2025, Fig. 12): PD, LQR, two-loop and Pham et al.'s double-loop balance laws, heading LQR, wheel speed references via J^-1" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="BalanceController" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="BalanceController" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad.s/m">
      <BaseUnit m="-1" s="1" rad="1"/>
    </Unit>
    <Unit name="rad/m">
      <BaseUnit m="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s/rad"/>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="rad/s2/m"/>
    <Unit name="rad/s2/rad"/>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Mode changes, time events and discrete-state updates"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi3Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal"/>
    <Category name="logCalls" description="Every call of an FMI function with its arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" tolerance="0.000001" stepSize="0.008"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000000" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="sample_period" valueReference="0" description="sample period (125 Hz)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000001" max="1" start="0.008"/>
    <Int32 name="mode" valueReference="1" description="1 = PD balancing (eq. 12-15), 2 = LQR (eq. 27), 3 = two-loop LQR + outer PD (Fig. 25/27), 4 = double-loop LQR + PI (Pham)" causality="parameter" variability="fixed" initial="exact" min="1" max="4" start="2"/>
    <Float64 name="alpha" valueReference="2" description="omni-wheel zenith angle (controller's model)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0.017453292519943295" max="1.5533430342749532" start="0.7853981633974483"/>
    <Float64 name="beta" valueReference="3" description="motor spacing, wheel 1 on the x axis (controller's model)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0.17453292519943295" max="2.9670597283903604" start="2.0943951023931953"/>
    <Float64 name="r_k" valueReference="4" description="ball radius (controller's model)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.115"/>
    <Float64 name="r_w" valueReference="5" description="omni-wheel radius (controller's model)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.05"/>
    <Boolean name="exact_kinematics" valueReference="6" description="ball position from the exact inverse kinematics instead of eq. 10-11 as printed (which ignores the tilt)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="pd_Kp" valueReference="7" description="PD proportional gain" causality="parameter" variability="fixed" initial="exact" unit="rad/s2/rad" min="0" start="23"/>
    <Float64 name="pd_Kd" valueReference="8" description="PD derivative gain" causality="parameter" variability="fixed" initial="exact" unit="rad/s/rad" min="0" start="4"/>
    <Float64 name="pd_N" valueReference="9" description="PD derivative filter coefficient" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="300"/>
    <Float64 name="lqr_K_theta" valueReference="10" description="LQR gain on the tilt" causality="parameter" variability="fixed" initial="exact" unit="rad/s2/rad" start="-18.07"/>
    <Float64 name="lqr_K_omega" valueReference="11" description="LQR gain on the tilt rate (rad/s2 per rad/s)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="-5.2"/>
    <Float64 name="lqr_K_pos" valueReference="12" description="LQR gain on the ball position" causality="parameter" variability="fixed" initial="exact" unit="rad/s2/m" start="-3.53"/>
    <Float64 name="lqr_K_vel" valueReference="13" description="LQR gain on the ball velocity (rad/s2 per m/s)" causality="parameter" variability="fixed" initial="exact" unit="rad/m" start="-2.39"/>
    <Float64 name="tl_K_theta" valueReference="14" description="two-loop inner LQR gain on the tilt" causality="parameter" variability="fixed" initial="exact" unit="rad/s2/rad" start="-18.07"/>
    <Float64 name="tl_K_omega" valueReference="15" description="two-loop inner LQR gain on the tilt rate" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="-2.5"/>
    <Float64 name="tl_K_pos" valueReference="16" description="two-loop inner LQR gain on the position" causality="parameter" variability="fixed" initial="exact" unit="rad/s2/m" start="0"/>
    <Float64 name="tl_K_vel" valueReference="17" description="two-loop inner LQR gain on the velocity" causality="parameter" variability="fixed" initial="exact" unit="rad/m" start="0"/>
    <Float64 name="tl_Kp" valueReference="18" description="two-loop outer PD proportional gain" causality="parameter" variability="fixed" initial="exact" unit="rad/m" start="0.159"/>
    <Float64 name="tl_Kd" valueReference="19" description="two-loop outer PD derivative gain" causality="parameter" variability="fixed" initial="exact" unit="rad.s/m" start="0.0628"/>
    <Float64 name="tl_tilt_max" valueReference="20" description="saturation of the tilt reference (6 deg)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0" start="0.10471975511965977"/>
    <Boolean name="tl_lowpass" valueReference="21" description="low-pass the position reference (Fig. 27)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="tl_lowpass_T" valueReference="22" description="time constant of the position-reference low-pass" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.4"/>
    <Float64 name="hd_K_theta" valueReference="23" description="heading LQR gain on theta_z" causality="parameter" variability="fixed" initial="exact" unit="rad/s2/rad" start="1.291"/>
    <Float64 name="hd_K_omega" valueReference="24" description="heading LQR gain on omega_z" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="1.4318"/>
    <Float64 name="dl_xi" valueReference="25" description="double loop: damping ratio of the inner velocity loop (Pham eq. 34)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0.2"/>
    <Float64 name="dl_omega_n" valueReference="26" description="double loop: natural frequency of the inner velocity loop" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0" start="2.5"/>
    <Float64 name="dl_Q_pos" valueReference="27" description="double loop: outer LQR weight on the position" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="10"/>
    <Float64 name="dl_Q_theta" valueReference="28" description="double loop: outer LQR weight on the tilt" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="2"/>
    <Float64 name="dl_Q_vel" valueReference="29" description="double loop: outer LQR weight on the velocity" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="10"/>
    <Float64 name="dl_Q_omega" valueReference="30" description="double loop: outer LQR weight on the tilt rate" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="2"/>
    <Float64 name="dl_Q_int" valueReference="31" description="double loop: outer LQR weight on the integral state x5" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="4"/>
    <Float64 name="dl_R" valueReference="32" description="double loop: outer LQR input weight" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="4"/>
    <Float64 name="dl_ramp_speed" valueReference="33" description="double loop: ramp the position reference at this speed (0: step)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" start="0"/>
    <Float64 name="imu_theta_noise" valueReference="34" description="standard deviation of the IMU tilt noise" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0" start="0"/>
    <Float64 name="imu_omega_noise" valueReference="35" description="standard deviation of the gyro noise" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0" start="0"/>
    <Int32 name="noise_seed" valueReference="36" description="seed of the sensor noise generator" causality="parameter" variability="fixed" initial="exact" min="0" start="1"/>
    <Float64 name="encoder_counts" valueReference="37" description="encoder counts per wheel revolution (0: ideal)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0"/>
    <Float64 name="complementary_N" valueReference="38" description="time constant of the complementary filter of eq. 1 (0: off, the IMU angle is used)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0"/>
    <Boolean name="speed_average" valueReference="39" description="window-3 moving average on the measured wheel speeds" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="u_max" valueReference="40" description="saturation of each virtual wheel acceleration command" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" min="0" start="1000"/>
    <Float64 name="theta_x" valueReference="41" description="measured tilt about x (IMU)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="theta_y" valueReference="42" description="measured tilt about y (IMU)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="theta_z" valueReference="43" description="measured heading (IMU)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="omega_x" valueReference="44" description="measured rate about x (IMU)" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="omega_y" valueReference="45" description="measured rate about y (IMU)" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="omega_z" valueReference="46" description="measured yaw rate (IMU)" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="psi_1" valueReference="47" description="omni-wheel 1 angle (encoder)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="psi_2" valueReference="48" description="omni-wheel 2 angle (encoder)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="psi_3" valueReference="49" description="omni-wheel 3 angle (encoder)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="psi_dot_1" valueReference="50" description="omni-wheel 1 speed (encoder)" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="psi_dot_2" valueReference="51" description="omni-wheel 2 speed (encoder)" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="psi_dot_3" valueReference="52" description="omni-wheel 3 speed (encoder)" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="x_ref" valueReference="53" description="ball position reference, x" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="y_ref" valueReference="54" description="ball position reference, y" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="theta_z_ref" valueReference="55" description="heading reference" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="excitation_x" valueReference="56" description="excitation added to the yz-plane command u_x (identification, Fig. 16)" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="excitation_y" valueReference="57" description="excitation added to the xz-plane command u_y" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="excitation_z" valueReference="58" description="excitation added to the heading command u_z (Fig. 18)" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="psi_dot_ref_1" valueReference="59" description="wheel 1 speed reference" causality="output" variability="discrete" initial="calculated" unit="rad/s"/>
    <Float64 name="psi_dot_ref_2" valueReference="60" description="wheel 2 speed reference" causality="output" variability="discrete" initial="calculated" unit="rad/s"/>
    <Float64 name="psi_dot_ref_3" valueReference="61" description="wheel 3 speed reference" causality="output" variability="discrete" initial="calculated" unit="rad/s"/>
    <Float64 name="u_x" valueReference="62" description="virtual wheel acceleration command, yz-plane (incl. excitation)" causality="output" variability="discrete" initial="calculated" unit="rad/s2"/>
    <Float64 name="u_y" valueReference="63" description="virtual wheel acceleration command, xz-plane (incl. excitation)" causality="output" variability="discrete" initial="calculated" unit="rad/s2"/>
    <Float64 name="u_z" valueReference="64" description="virtual wheel acceleration command, heading (incl. excitation)" causality="output" variability="discrete" initial="calculated" unit="rad/s2"/>
    <Float64 name="x_est" valueReference="65" description="estimated ball position x (encoders)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="y_est" valueReference="66" description="estimated ball position y (encoders)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="v_x_est" valueReference="67" description="estimated ball velocity x" causality="output" variability="discrete" initial="calculated" unit="m/s"/>
    <Float64 name="v_y_est" valueReference="68" description="estimated ball velocity y" causality="output" variability="discrete" initial="calculated" unit="m/s"/>
    <Float64 name="theta_x_ref" valueReference="69" description="tilt reference of the two-loop outer PD, yz-plane" causality="output" variability="discrete" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="theta_y_ref" valueReference="70" description="tilt reference of the two-loop outer PD, xz-plane" causality="output" variability="discrete" initial="calculated" unit="rad" displayUnit="deg"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="59" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="60" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="61" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="62" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="63" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="64" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="65" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="66" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="67" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="68" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="69" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <Output valueReference="70" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="59" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="60" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="61" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="62" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="63" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="64" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="65" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="66" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="67" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="68" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="69" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    <InitialUnknown valueReference="70" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
  </ModelStructure>
</fmiModelDescription>
