<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BallbotPlant3D" instantiationToken="{bd2e087c-150b-84b7-878e-d546cfff082f}" description="Fully coupled 3-D ballbot: a rigid body on a ball that rolls without slipping, three omni-wheels, quaternion orientation, Kane's equations (docs/MODEL3D.md); the inputs and outputs of BallbotPlant" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="BallbotPlant3D" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="BallbotPlant3D" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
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
  <DefaultExperiment startTime="0" stopTime="10" tolerance="0.000001" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000000" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="alpha" valueReference="0" description="omni-wheel zenith angle" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0.017453292519943295" max="1.5533430342749532" start="0.7853981633974483"/>
    <Float64 name="beta" valueReference="1" description="spacing of the motors, wheel 1 on the x axis, wheel i at azimuth -(i-1) beta" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0.17453292519943295" max="2.9670597283903604" start="2.0943951023931953"/>
    <Float64 name="g" valueReference="2" description="gravity" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="0" max="100" start="9.82"/>
    <Float64 name="r_k" valueReference="3" description="ball radius" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="10" start="0.115"/>
    <Float64 name="r_w" valueReference="4" description="omni-wheel radius" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="10" start="0.05"/>
    <Float64 name="M_k" valueReference="5" description="ball mass" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" max="10000" start="0.426"/>
    <Float64 name="M_b" valueReference="6" description="body mass" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" max="10000" start="2.16"/>
    <Float64 name="J_k" valueReference="7" description="ball inertia" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="0.01"/>
    <Float64 name="J_b" valueReference="8" description="body inertia about its x and y axes at the centre of mass (J_bx, J_by when those are 0)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="0.07"/>
    <Float64 name="J_w" valueReference="9" description="(identified) virtual wheel inertia of a tilt plane; one wheel's inertia is J_w / (1.5 cos^2 alpha)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="0.43"/>
    <Float64 name="G_x" valueReference="10" description="acceleration-to-torque constant of the yz-plane, eq. 4; one wheel's is (G_x + G_y)/2 / (1.5 cos^2 alpha)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="8.44"/>
    <Float64 name="G_y" valueReference="11" description="acceleration-to-torque constant of the xz-plane, eq. 4 (see G_x)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="8.44"/>
    <Float64 name="B_vk" valueReference="12" description="viscous friction ball-ground" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" max="10000" start="6.85"/>
    <Float64 name="l" valueReference="13" description="centre of mass height above the ball centre, along the body's z axis" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="10" start="0.19"/>
    <Float64 name="b_r" valueReference="14" description="viscous friction on the body's tilt rates (Pham)" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" max="10000" start="0"/>
    <Float64 name="d_k" valueReference="15" description="Coulomb friction ball-ground, along the ball's velocity (Pham)" causality="parameter" variability="fixed" initial="exact" unit="N" min="0" max="10000" start="0"/>
    <Float64 name="d_r" valueReference="16" description="Coulomb friction on the body's tilt rates (Pham)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0" max="10000" start="0"/>
    <Float64 name="coulomb_speed" valueReference="17" description="velocity scale of the tanh regularization of sign() in the Coulomb terms (the same number in rad/s for the body term), docs/MODEL.md" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" max="10" start="0.01"/>
    <Float64 name="J_bz" valueReference="18" description="body inertia about its z axis (yaw) at the centre of mass; an estimate, docs/MODEL3D.md" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="0.017"/>
    <Float64 name="J_bx" valueReference="19" description="body inertia about its x axis at the centre of mass; 0: J_b" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="0"/>
    <Float64 name="J_by" valueReference="20" description="body inertia about its y axis at the centre of mass; 0: J_b" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="0"/>
    <Float64 name="cs_max_step" valueReference="21" description="Co-Simulation: longest internal RK4 sub-step (at most 1e6 sub-steps per fmi2DoStep, docs/FMI.md)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000001" max="1" start="0.001"/>
    <Float64 name="psi_ddot_1" valueReference="22" description="omni-wheel 1 angular acceleration command (torque G_wheel psi_ddot_1 on wheel 1)" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="psi_ddot_2" valueReference="23" description="omni-wheel 2 angular acceleration command" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="psi_ddot_3" valueReference="24" description="omni-wheel 3 angular acceleration command" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="tau_1" valueReference="25" description="motor 1 torque" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="tau_2" valueReference="26" description="motor 2 torque" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="tau_3" valueReference="27" description="motor 3 torque" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="F_x" valueReference="28" description="horizontal push force on the body's centre of mass, x direction" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="F_y" valueReference="29" description="horizontal push force on the body's centre of mass, y direction" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="T_z" valueReference="30" description="yaw disturbance torque on the body about the vertical" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="theta_x" valueReference="31" description="body tilt: Tait-Bryan angle of the yz-plane (docs/MODEL3D.md)" causality="output" variability="continuous" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" nominal="0.1" start="0"/>
    <Float64 name="theta_y" valueReference="32" description="body tilt: Tait-Bryan angle of the xz-plane (docs/MODEL3D.md)" causality="output" variability="continuous" initial="exact" unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" nominal="0.1" start="0"/>
    <Float64 name="theta_z" valueReference="33" description="body heading, continuous over turns (docs/MODEL3D.md)" causality="output" variability="continuous" initial="exact" unit="rad" displayUnit="deg" nominal="1" start="0"/>
    <Float64 name="omega_x" valueReference="34" description="rate of theta_x" causality="output" variability="continuous" initial="exact" unit="rad/s" nominal="1" start="0"/>
    <Float64 name="omega_y" valueReference="35" description="rate of theta_y" causality="output" variability="continuous" initial="exact" unit="rad/s" nominal="1" start="0"/>
    <Float64 name="omega_z" valueReference="36" description="body yaw rate, the rate of theta_z" causality="output" variability="continuous" initial="exact" unit="rad/s" nominal="1" start="0"/>
    <Float64 name="x_k" valueReference="37" description="ball position along x" causality="output" variability="continuous" initial="exact" unit="m" nominal="1" start="0"/>
    <Float64 name="y_k" valueReference="38" description="ball position along y" causality="output" variability="continuous" initial="exact" unit="m" nominal="1" start="0"/>
    <Float64 name="quat_w" valueReference="39" description="orientation quaternion state, scalar part (q_w is it normalized)" causality="local" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="quat_x" valueReference="40" description="orientation quaternion state, x part" causality="local" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="quat_y" valueReference="41" description="orientation quaternion state, y part" causality="local" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="quat_z" valueReference="42" description="orientation quaternion state, z part" causality="local" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="psi_1" valueReference="43" description="omni-wheel 1 angle (encoder), from 0 at the initial state" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="psi_2" valueReference="44" description="omni-wheel 2 angle (encoder)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="psi_3" valueReference="45" description="omni-wheel 3 angle (encoder)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="heading" valueReference="46" description="theta_z integrated from its rate: picks theta_z's branch (docs/MODEL3D.md, State)" causality="local" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="v_x" valueReference="47" description="ball velocity along x" causality="output" variability="continuous" initial="exact" unit="m/s" nominal="1" start="0"/>
    <Float64 name="v_y" valueReference="48" description="ball velocity along y" causality="output" variability="continuous" initial="exact" unit="m/s" nominal="1" start="0"/>
    <Float64 name="w_x" valueReference="49" description="body angular velocity about the body's own x axis" causality="output" variability="continuous" initial="calculated" unit="rad/s" nominal="1"/>
    <Float64 name="w_y" valueReference="50" description="body angular velocity about the body's own y axis" causality="output" variability="continuous" initial="calculated" unit="rad/s" nominal="1"/>
    <Float64 name="w_z" valueReference="51" description="body angular velocity about the body's own z axis" causality="output" variability="continuous" initial="calculated" unit="rad/s" nominal="1"/>
    <Float64 name="psi_dot_1" valueReference="52" description="omni-wheel 1 speed relative to the body" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="psi_dot_2" valueReference="53" description="omni-wheel 2 speed relative to the body" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="psi_dot_3" valueReference="54" description="omni-wheel 3 speed relative to the body" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="energy" valueReference="55" description="total mechanical energy (kinetic + potential, the body's potential counted once), a diagnostic" causality="output" variability="continuous" initial="calculated" unit="J"/>
    <Float64 name="q_w" valueReference="56" description="unit quaternion of the body's orientation (body to inertial axes, scalar first), scalar part" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="q_x" valueReference="57" description="unit quaternion of the body's orientation, x part" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="q_y" valueReference="58" description="unit quaternion of the body's orientation, y part" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="q_z" valueReference="59" description="unit quaternion of the body's orientation, z part" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="der(x_k)" valueReference="60" description="d x_k / dt" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="37"/>
    <Float64 name="der(y_k)" valueReference="61" description="d y_k / dt" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="38"/>
    <Float64 name="der(quat_w)" valueReference="62" description="d quat_w / dt" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="39"/>
    <Float64 name="der(quat_x)" valueReference="63" description="d quat_x / dt" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="40"/>
    <Float64 name="der(quat_y)" valueReference="64" description="d quat_y / dt" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="41"/>
    <Float64 name="der(quat_z)" valueReference="65" description="d quat_z / dt" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="42"/>
    <Float64 name="der(psi_1)" valueReference="66" description="d psi_1 / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="43"/>
    <Float64 name="der(psi_2)" valueReference="67" description="d psi_2 / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="44"/>
    <Float64 name="der(psi_3)" valueReference="68" description="d psi_3 / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="45"/>
    <Float64 name="der(heading)" valueReference="69" description="d heading / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="46"/>
    <Float64 name="der(v_x)" valueReference="70" description="d v_x / dt" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="47"/>
    <Float64 name="der(v_y)" valueReference="71" description="d v_y / dt" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="48"/>
    <Float64 name="der(w_x)" valueReference="72" description="d w_x / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="49"/>
    <Float64 name="der(w_y)" valueReference="73" description="d w_y / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="50"/>
    <Float64 name="der(w_z)" valueReference="74" description="d w_z / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="51"/>
    <Float64 name="theta_x_0" valueReference="75" description="initial theta_x, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    <Float64 name="omega_x_0" valueReference="76" description="initial omega_x, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0"/>
    <Float64 name="y_k_0" valueReference="77" description="initial y_k, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0"/>
    <Float64 name="v_y_0" valueReference="78" description="initial v_y, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0"/>
    <Float64 name="theta_y_0" valueReference="79" description="initial theta_y, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    <Float64 name="omega_y_0" valueReference="80" description="initial omega_y, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0"/>
    <Float64 name="x_k_0" valueReference="81" description="initial x_k, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0"/>
    <Float64 name="v_x_0" valueReference="82" description="initial v_x, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0"/>
    <Float64 name="theta_z_0" valueReference="83" description="initial theta_z, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="omega_z_0" valueReference="84" description="initial omega_z, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="31" dependencies="39 40 41 42"/>
    <Output valueReference="32" dependencies="39 40 41 42"/>
    <Output valueReference="33" dependencies="39 40 41 42 46"/>
    <Output valueReference="34" dependencies="39 40 41 42 49 50 51"/>
    <Output valueReference="35" dependencies="39 40 41 42 49 50 51"/>
    <Output valueReference="36" dependencies="39 40 41 42 49 50 51"/>
    <Output valueReference="37" dependencies="37"/>
    <Output valueReference="38" dependencies="38"/>
    <Output valueReference="43" dependencies="43"/>
    <Output valueReference="44" dependencies="44"/>
    <Output valueReference="45" dependencies="45"/>
    <Output valueReference="47" dependencies="47"/>
    <Output valueReference="48" dependencies="48"/>
    <Output valueReference="49" dependencies="49"/>
    <Output valueReference="50" dependencies="50"/>
    <Output valueReference="51" dependencies="51"/>
    <Output valueReference="52" dependencies="39 40 41 42 47 48 49 50 51"/>
    <Output valueReference="53" dependencies="39 40 41 42 47 48 49 50 51"/>
    <Output valueReference="54" dependencies="39 40 41 42 47 48 49 50 51"/>
    <Output valueReference="55" dependencies="39 40 41 42 47 48 49 50 51"/>
    <Output valueReference="56" dependencies="39 40 41 42"/>
    <Output valueReference="57" dependencies="39 40 41 42"/>
    <Output valueReference="58" dependencies="39 40 41 42"/>
    <Output valueReference="59" dependencies="39 40 41 42"/>
    <ContinuousStateDerivative valueReference="60" dependencies="47"/>
    <ContinuousStateDerivative valueReference="61" dependencies="48"/>
    <ContinuousStateDerivative valueReference="62" dependencies="39 40 41 42 49 50 51"/>
    <ContinuousStateDerivative valueReference="63" dependencies="39 40 41 42 49 50 51"/>
    <ContinuousStateDerivative valueReference="64" dependencies="39 40 41 42 49 50 51"/>
    <ContinuousStateDerivative valueReference="65" dependencies="39 40 41 42 49 50 51"/>
    <ContinuousStateDerivative valueReference="66" dependencies="39 40 41 42 47 48 49 50 51"/>
    <ContinuousStateDerivative valueReference="67" dependencies="39 40 41 42 47 48 49 50 51"/>
    <ContinuousStateDerivative valueReference="68" dependencies="39 40 41 42 47 48 49 50 51"/>
    <ContinuousStateDerivative valueReference="69" dependencies="39 40 41 42 49 50 51"/>
    <ContinuousStateDerivative valueReference="70" dependencies="22 23 24 25 26 27 28 29 30 39 40 41 42 47 48 49 50 51"/>
    <ContinuousStateDerivative valueReference="71" dependencies="22 23 24 25 26 27 28 29 30 39 40 41 42 47 48 49 50 51"/>
    <ContinuousStateDerivative valueReference="72" dependencies="22 23 24 25 26 27 28 29 30 39 40 41 42 47 48 49 50 51"/>
    <ContinuousStateDerivative valueReference="73" dependencies="22 23 24 25 26 27 28 29 30 39 40 41 42 47 48 49 50 51"/>
    <ContinuousStateDerivative valueReference="74" dependencies="22 23 24 25 26 27 28 29 30 39 40 41 42 47 48 49 50 51"/>
    <InitialUnknown valueReference="39" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="40" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="41" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="42" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="43" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="44" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="45" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="46" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 33 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="49" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="50" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="51" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="52" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="53" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="54" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="55" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="56" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="57" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="58" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="59" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="60" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 47 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="61" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="62" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="63" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="64" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="65" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="66" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="67" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="68" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="69" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 31 32 33 34 35 36 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="70" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="71" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="72" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="73" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
    <InitialUnknown valueReference="74" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 47 48 75 76 77 78 79 80 81 82 83 84"/>
  </ModelStructure>
</fmiModelDescription>
