<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BallbotPlant3D" guid="{eb3c98e9-a455-8086-8832-15a4b85fac58}" description="Fully coupled 3-D ballbot: a rigid body on a ball that rolls without slipping, three omni-wheels, quaternion orientation, Kane's equations (docs/MODEL3D.md); the inputs and outputs of BallbotPlant" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="BallbotPlant3D" completedIntegratorStepNotNeeded="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="BallbotPlant3D" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal"/>
    <Category name="logCalls" description="Every call of an FMI function with its arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" tolerance="0.000001" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="alpha" valueReference="0" description="omni-wheel zenith angle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.017453292519943295" max="1.5533430342749532" start="0.7853981633974483"/>
    </ScalarVariable>
    <ScalarVariable name="beta" valueReference="1" description="spacing of the motors, wheel 1 on the x axis, wheel i at azimuth -(i-1) beta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.17453292519943295" max="2.9670597283903604" start="2.0943951023931953"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="2" description="gravity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" max="100" start="9.82"/>
    </ScalarVariable>
    <ScalarVariable name="r_k" valueReference="3" description="ball radius" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="10" start="0.115"/>
    </ScalarVariable>
    <ScalarVariable name="r_w" valueReference="4" description="omni-wheel radius" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="10" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="M_k" valueReference="5" description="ball mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" max="10000" start="0.426"/>
    </ScalarVariable>
    <ScalarVariable name="M_b" valueReference="6" description="body mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" max="10000" start="2.16"/>
    </ScalarVariable>
    <ScalarVariable name="J_k" valueReference="7" description="ball inertia" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10000" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="J_b" valueReference="8" description="body inertia about its x and y axes at the centre of mass (J_bx, J_by when those are 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10000" start="0.07"/>
    </ScalarVariable>
    <ScalarVariable name="J_w" valueReference="9" description="(identified) virtual wheel inertia of a tilt plane; one wheel's inertia is J_w / (1.5 cos^2 alpha)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10000" start="0.43"/>
    </ScalarVariable>
    <ScalarVariable name="G_x" valueReference="10" description="acceleration-to-torque constant of the yz-plane, eq. 4; one wheel's is (G_x + G_y)/2 / (1.5 cos^2 alpha)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10000" start="8.44"/>
    </ScalarVariable>
    <ScalarVariable name="G_y" valueReference="11" description="acceleration-to-torque constant of the xz-plane, eq. 4 (see G_x)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10000" start="8.44"/>
    </ScalarVariable>
    <ScalarVariable name="B_vk" valueReference="12" description="viscous friction ball-ground" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" max="10000" start="6.85"/>
    </ScalarVariable>
    <ScalarVariable name="l" valueReference="13" description="centre of mass height above the ball centre, along the body's z axis" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="10" start="0.19"/>
    </ScalarVariable>
    <ScalarVariable name="b_r" valueReference="14" description="viscous friction on the body's tilt rates (Pham)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" max="10000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_k" valueReference="15" description="Coulomb friction ball-ground, along the ball's velocity (Pham)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0" max="10000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="d_r" valueReference="16" description="Coulomb friction on the body's tilt rates (Pham)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" max="10000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="coulomb_speed" valueReference="17" description="velocity scale of the tanh regularization of sign() in the Coulomb terms (the same number in rad/s for the body term), docs/MODEL.md" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="10" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="J_bz" valueReference="18" description="body inertia about its z axis (yaw) at the centre of mass; an estimate, docs/MODEL3D.md" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10000" start="0.017"/>
    </ScalarVariable>
    <ScalarVariable name="J_bx" valueReference="19" description="body inertia about its x axis at the centre of mass; 0: J_b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="J_by" valueReference="20" description="body inertia about its y axis at the centre of mass; 0: J_b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="10000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="cs_max_step" valueReference="21" description="Co-Simulation: longest internal RK4 sub-step (at most 1e6 sub-steps per fmi2DoStep, docs/FMI.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.000001" max="1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="psi_ddot_1" valueReference="22" description="omni-wheel 1 angular acceleration command (torque G_wheel psi_ddot_1 on wheel 1)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_ddot_2" valueReference="23" description="omni-wheel 2 angular acceleration command" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_ddot_3" valueReference="24" description="omni-wheel 3 angular acceleration command" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_1" valueReference="25" description="motor 1 torque" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_2" valueReference="26" description="motor 2 torque" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_3" valueReference="27" description="motor 3 torque" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="F_x" valueReference="28" description="horizontal push force on the body's centre of mass, x direction" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="F_y" valueReference="29" description="horizontal push force on the body's centre of mass, y direction" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="T_z" valueReference="30" description="yaw disturbance torque on the body about the vertical" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_x" valueReference="31" description="body tilt: Tait-Bryan angle of the yz-plane (docs/MODEL3D.md)" causality="output" variability="continuous" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" nominal="0.1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_y" valueReference="32" description="body tilt: Tait-Bryan angle of the xz-plane (docs/MODEL3D.md)" causality="output" variability="continuous" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" nominal="0.1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_z" valueReference="33" description="body heading, continuous over turns (docs/MODEL3D.md)" causality="output" variability="continuous" initial="exact">
      <Real unit="rad" displayUnit="deg" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_x" valueReference="34" description="rate of theta_x" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_y" valueReference="35" description="rate of theta_y" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_z" valueReference="36" description="body yaw rate, the rate of theta_z" causality="output" variability="continuous" initial="exact">
      <Real unit="rad/s" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x_k" valueReference="37" description="ball position along x" causality="output" variability="continuous" initial="exact">
      <Real unit="m" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y_k" valueReference="38" description="ball position along y" causality="output" variability="continuous" initial="exact">
      <Real unit="m" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="quat_w" valueReference="39" description="orientation quaternion state, scalar part (q_w is it normalized)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat_x" valueReference="40" description="orientation quaternion state, x part" causality="local" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat_y" valueReference="41" description="orientation quaternion state, y part" causality="local" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat_z" valueReference="42" description="orientation quaternion state, z part" causality="local" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="psi_1" valueReference="43" description="omni-wheel 1 angle (encoder), from 0 at the initial state" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="psi_2" valueReference="44" description="omni-wheel 2 angle (encoder)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="psi_3" valueReference="45" description="omni-wheel 3 angle (encoder)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="heading" valueReference="46" description="theta_z integrated from its rate: picks theta_z's branch (docs/MODEL3D.md, State)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="v_x" valueReference="47" description="ball velocity along x" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_y" valueReference="48" description="ball velocity along y" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" nominal="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w_x" valueReference="49" description="body angular velocity about the body's own x axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="w_y" valueReference="50" description="body angular velocity about the body's own y axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="w_z" valueReference="51" description="body angular velocity about the body's own z axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="1"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_1" valueReference="52" description="omni-wheel 1 speed relative to the body" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_2" valueReference="53" description="omni-wheel 2 speed relative to the body" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_3" valueReference="54" description="omni-wheel 3 speed relative to the body" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="55" description="total mechanical energy (kinetic + potential, the body's potential counted once), a diagnostic" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="q_w" valueReference="56" description="unit quaternion of the body's orientation (body to inertial axes, scalar first), scalar part" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_x" valueReference="57" description="unit quaternion of the body's orientation, x part" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_y" valueReference="58" description="unit quaternion of the body's orientation, y part" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_z" valueReference="59" description="unit quaternion of the body's orientation, z part" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="der(x_k)" valueReference="60" description="d x_k / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="38"/>
    </ScalarVariable>
    <ScalarVariable name="der(y_k)" valueReference="61" description="d y_k / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="39"/>
    </ScalarVariable>
    <ScalarVariable name="der(quat_w)" valueReference="62" description="d quat_w / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="40"/>
    </ScalarVariable>
    <ScalarVariable name="der(quat_x)" valueReference="63" description="d quat_x / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="41"/>
    </ScalarVariable>
    <ScalarVariable name="der(quat_y)" valueReference="64" description="d quat_y / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="42"/>
    </ScalarVariable>
    <ScalarVariable name="der(quat_z)" valueReference="65" description="d quat_z / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="43"/>
    </ScalarVariable>
    <ScalarVariable name="der(psi_1)" valueReference="66" description="d psi_1 / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="44"/>
    </ScalarVariable>
    <ScalarVariable name="der(psi_2)" valueReference="67" description="d psi_2 / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="45"/>
    </ScalarVariable>
    <ScalarVariable name="der(psi_3)" valueReference="68" description="d psi_3 / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="46"/>
    </ScalarVariable>
    <ScalarVariable name="der(heading)" valueReference="69" description="d heading / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="47"/>
    </ScalarVariable>
    <ScalarVariable name="der(v_x)" valueReference="70" description="d v_x / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="48"/>
    </ScalarVariable>
    <ScalarVariable name="der(v_y)" valueReference="71" description="d v_y / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="49"/>
    </ScalarVariable>
    <ScalarVariable name="der(w_x)" valueReference="72" description="d w_x / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="50"/>
    </ScalarVariable>
    <ScalarVariable name="der(w_y)" valueReference="73" description="d w_y / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="51"/>
    </ScalarVariable>
    <ScalarVariable name="der(w_z)" valueReference="74" description="d w_z / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="52"/>
    </ScalarVariable>
    <ScalarVariable name="theta_x_0" valueReference="75" description="initial theta_x, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_x_0" valueReference="76" description="initial omega_x, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y_k_0" valueReference="77" description="initial y_k, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_y_0" valueReference="78" description="initial v_y, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_y_0" valueReference="79" description="initial theta_y, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_y_0" valueReference="80" description="initial omega_y, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x_k_0" valueReference="81" description="initial x_k, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_x_0" valueReference="82" description="initial v_x, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_z_0" valueReference="83" description="initial theta_z, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_z_0" valueReference="84" description="initial omega_z, for tools that set only parameters; 0 keeps the output's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="32" dependencies="40 41 42 43"/>
      <Unknown index="33" dependencies="40 41 42 43"/>
      <Unknown index="34" dependencies="40 41 42 43 47"/>
      <Unknown index="35" dependencies="40 41 42 43 50 51 52"/>
      <Unknown index="36" dependencies="40 41 42 43 50 51 52"/>
      <Unknown index="37" dependencies="40 41 42 43 50 51 52"/>
      <Unknown index="38" dependencies="38"/>
      <Unknown index="39" dependencies="39"/>
      <Unknown index="44" dependencies="44"/>
      <Unknown index="45" dependencies="45"/>
      <Unknown index="46" dependencies="46"/>
      <Unknown index="48" dependencies="48"/>
      <Unknown index="49" dependencies="49"/>
      <Unknown index="50" dependencies="50"/>
      <Unknown index="51" dependencies="51"/>
      <Unknown index="52" dependencies="52"/>
      <Unknown index="53" dependencies="40 41 42 43 48 49 50 51 52"/>
      <Unknown index="54" dependencies="40 41 42 43 48 49 50 51 52"/>
      <Unknown index="55" dependencies="40 41 42 43 48 49 50 51 52"/>
      <Unknown index="56" dependencies="40 41 42 43 48 49 50 51 52"/>
      <Unknown index="57" dependencies="40 41 42 43"/>
      <Unknown index="58" dependencies="40 41 42 43"/>
      <Unknown index="59" dependencies="40 41 42 43"/>
      <Unknown index="60" dependencies="40 41 42 43"/>
    </Outputs>
    <Derivatives>
      <Unknown index="61" dependencies="48"/>
      <Unknown index="62" dependencies="49"/>
      <Unknown index="63" dependencies="40 41 42 43 50 51 52"/>
      <Unknown index="64" dependencies="40 41 42 43 50 51 52"/>
      <Unknown index="65" dependencies="40 41 42 43 50 51 52"/>
      <Unknown index="66" dependencies="40 41 42 43 50 51 52"/>
      <Unknown index="67" dependencies="40 41 42 43 48 49 50 51 52"/>
      <Unknown index="68" dependencies="40 41 42 43 48 49 50 51 52"/>
      <Unknown index="69" dependencies="40 41 42 43 48 49 50 51 52"/>
      <Unknown index="70" dependencies="40 41 42 43 50 51 52"/>
      <Unknown index="71" dependencies="23 24 25 26 27 28 29 30 31 40 41 42 43 48 49 50 51 52"/>
      <Unknown index="72" dependencies="23 24 25 26 27 28 29 30 31 40 41 42 43 48 49 50 51 52"/>
      <Unknown index="73" dependencies="23 24 25 26 27 28 29 30 31 40 41 42 43 48 49 50 51 52"/>
      <Unknown index="74" dependencies="23 24 25 26 27 28 29 30 31 40 41 42 43 48 49 50 51 52"/>
      <Unknown index="75" dependencies="23 24 25 26 27 28 29 30 31 40 41 42 43 48 49 50 51 52"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 34 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="59" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="60" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 48 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="62" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="63" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="64" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="65" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="69" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="70" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 32 33 34 35 36 37 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="71" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="72" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="73" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
      <Unknown index="75" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 48 49 76 77 78 79 80 81 82 83 84 85"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
