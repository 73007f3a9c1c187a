<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BallbotPlant" instantiationToken="{bdf22af8-61c3-8b2d-aba1-8daea32b391c}" description="Planar ballbot on three omni-wheels (Abdelrahim et al., IEEE Access 2025, eq. 2-7) with Pham et al.'s Coulomb friction and torque input" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="BallbotPlant" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="BallbotPlant" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="1/(kg.m2)">
      <BaseUnit kg="-1" m="-2"/>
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
    <Float64 name="beta" valueReference="1" description="spacing of the motors, wheel 1 on the x axis" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0.17453292519943295" max="2.9670597283903604" start="2.0943951023931953"/>
    <Float64 name="g" valueReference="2" description="gravity" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="0" max="100" start="9.82"/>
    <Float64 name="r_k" valueReference="3" description="ball radius" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="10" start="0.115"/>
    <Float64 name="r_w" valueReference="4" description="omni-wheel radius" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="10" start="0.05"/>
    <Float64 name="M_k" valueReference="5" description="ball mass" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" max="10000" start="0.426"/>
    <Float64 name="M_b" valueReference="6" description="body mass" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" max="10000" start="2.16"/>
    <Float64 name="J_k" valueReference="7" description="ball inertia" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="0.01"/>
    <Float64 name="J_b" valueReference="8" description="body inertia about x and y" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="0.07"/>
    <Float64 name="J_w" valueReference="9" description="(identified) virtual wheel inertia" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="0.43"/>
    <Float64 name="G_x" valueReference="10" description="acceleration-to-torque constant of the yz-plane, eq. 4" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="8.44"/>
    <Float64 name="G_y" valueReference="11" description="acceleration-to-torque constant of the xz-plane, eq. 4" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="8.44"/>
    <Float64 name="G_z" valueReference="12" description="acceleration-to-torque constant of the xy-plane" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="10000" start="2.12"/>
    <Float64 name="Q_z" valueReference="13" description="xy-plane input factor of eq. 3 (Q_z*G_z = 2.122 as in the paper's state-space matrix)" causality="parameter" variability="fixed" initial="exact" unit="1/(kg.m2)" min="0" max="10000" start="1.0009433962264151"/>
    <Float64 name="B_vk" valueReference="14" description="viscous friction ball-ground" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" max="10000" start="6.85"/>
    <Float64 name="l" valueReference="15" description="centre of mass height above the ball centre" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" max="10" start="0.19"/>
    <Float64 name="b_r" valueReference="16" description="viscous friction ball-body (Pham)" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" max="10000" start="0"/>
    <Float64 name="d_k" valueReference="17" description="Coulomb friction ball-ground (Pham)" causality="parameter" variability="fixed" initial="exact" unit="N" min="0" max="10000" start="0"/>
    <Float64 name="d_r" valueReference="18" description="Coulomb friction ball-body (Pham)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0" max="10000" start="0"/>
    <Float64 name="coulomb_speed" valueReference="19" description="velocity scale of the tanh regularization of sign() in the Coulomb terms (the same number in rad/s for the ball-body term), docs/MODEL.md" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" max="10" start="0.01"/>
    <Float64 name="cs_max_step" valueReference="20" description="Co-Simulation: longest internal RK4 sub-step (at most 1e6 sub-steps per fmi2DoStep, docs/FMI.md)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000001" max="1" start="0.001"/>
    <Float64 name="psi_ddot_1" valueReference="21" description="omni-wheel 1 angular acceleration command" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="psi_ddot_2" valueReference="22" description="omni-wheel 2 angular acceleration command" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="psi_ddot_3" valueReference="23" description="omni-wheel 3 angular acceleration command" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="tau_1" valueReference="24" description="motor 1 torque" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="tau_2" valueReference="25" description="motor 2 torque" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="tau_3" valueReference="26" description="motor 3 torque" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="F_x" valueReference="27" description="horizontal push force on the body's centre of mass, x direction" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="F_y" valueReference="28" description="horizontal push force on the body's centre of mass, y direction" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="T_z" valueReference="29" description="yaw disturbance torque" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="theta_x" valueReference="30" description="body tilt about the x axis (yz-plane)" causality="output" variability="continuous" initial="exact" unit="rad" displayUnit="deg" nominal="0.1" start="0"/>
    <Float64 name="omega_x" valueReference="31" description="body rate about the x axis" causality="output" variability="continuous" initial="exact" unit="rad/s" nominal="1" start="0"/>
    <Float64 name="y_k" valueReference="32" description="ball position along y" causality="output" variability="continuous" initial="exact" unit="m" nominal="1" start="0"/>
    <Float64 name="v_y" valueReference="33" description="ball velocity along y" causality="output" variability="continuous" initial="exact" unit="m/s" nominal="1" start="0"/>
    <Float64 name="theta_y" valueReference="34" description="body tilt about the y axis (xz-plane)" causality="output" variability="continuous" initial="exact" unit="rad" displayUnit="deg" nominal="0.1" start="0"/>
    <Float64 name="omega_y" valueReference="35" description="body rate about the y axis" causality="output" variability="continuous" initial="exact" unit="rad/s" nominal="1" start="0"/>
    <Float64 name="x_k" valueReference="36" description="ball position along x" causality="output" variability="continuous" initial="exact" unit="m" nominal="1" start="0"/>
    <Float64 name="v_x" valueReference="37" description="ball velocity along x" causality="output" variability="continuous" initial="exact" unit="m/s" nominal="1" start="0"/>
    <Float64 name="theta_z" valueReference="38" description="body heading (xy-plane)" causality="output" variability="continuous" initial="exact" unit="rad" displayUnit="deg" nominal="1" start="0"/>
    <Float64 name="omega_z" valueReference="39" description="body yaw rate" causality="output" variability="continuous" initial="exact" unit="rad/s" nominal="1" start="0"/>
    <Float64 name="psi_1" valueReference="40" description="omni-wheel 1 angle (encoder)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="psi_2" valueReference="41" description="omni-wheel 2 angle (encoder)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="psi_3" valueReference="42" description="omni-wheel 3 angle (encoder)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="psi_dot_1" valueReference="43" description="omni-wheel 1 speed" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="psi_dot_2" valueReference="44" description="omni-wheel 2 speed" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="psi_dot_3" valueReference="45" description="omni-wheel 3 speed" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="energy" valueReference="46" description="total mechanical energy (kinetic + potential), a diagnostic" causality="output" variability="continuous" initial="calculated" unit="J"/>
    <Float64 name="der(theta_x)" valueReference="47" description="d theta_x / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="30"/>
    <Float64 name="der(omega_x)" valueReference="48" description="d omega_x / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="31"/>
    <Float64 name="der(y_k)" valueReference="49" description="d y_k / dt" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="32"/>
    <Float64 name="der(v_y)" valueReference="50" description="d v_y / dt" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="33"/>
    <Float64 name="der(theta_y)" valueReference="51" description="d theta_y / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="34"/>
    <Float64 name="der(omega_y)" valueReference="52" description="d omega_y / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="35"/>
    <Float64 name="der(x_k)" valueReference="53" description="d x_k / dt" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="36"/>
    <Float64 name="der(v_x)" valueReference="54" description="d v_x / dt" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="37"/>
    <Float64 name="der(theta_z)" valueReference="55" description="d theta_z / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="38"/>
    <Float64 name="der(omega_z)" valueReference="56" description="d omega_z / dt" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="39"/>
    <Float64 name="theta_x_0" valueReference="57" description="initial theta_x, for tools that set only parameters; 0 keeps the state's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="omega_x_0" valueReference="58" description="initial omega_x, for tools that set only parameters; 0 keeps the state's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0"/>
    <Float64 name="y_k_0" valueReference="59" description="initial y_k, for tools that set only parameters; 0 keeps the state's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0"/>
    <Float64 name="v_y_0" valueReference="60" description="initial v_y, for tools that set only parameters; 0 keeps the state's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0"/>
    <Float64 name="theta_y_0" valueReference="61" description="initial theta_y, for tools that set only parameters; 0 keeps the state's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="omega_y_0" valueReference="62" description="initial omega_y, for tools that set only parameters; 0 keeps the state's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0"/>
    <Float64 name="x_k_0" valueReference="63" description="initial x_k, for tools that set only parameters; 0 keeps the state's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0"/>
    <Float64 name="v_x_0" valueReference="64" description="initial v_x, for tools that set only parameters; 0 keeps the state's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0"/>
    <Float64 name="theta_z_0" valueReference="65" description="initial theta_z, for tools that set only parameters; 0 keeps the state's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="omega_z_0" valueReference="66" description="initial omega_z, for tools that set only parameters; 0 keeps the state's own start value, and both non-zero must agree (docs/INTERFACE.md)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="30" dependencies="30"/>
    <Output valueReference="31" dependencies="31"/>
    <Output valueReference="32" dependencies="32"/>
    <Output valueReference="33" dependencies="33"/>
    <Output valueReference="34" dependencies="34"/>
    <Output valueReference="35" dependencies="35"/>
    <Output valueReference="36" dependencies="36"/>
    <Output valueReference="37" dependencies="37"/>
    <Output valueReference="38" dependencies="38"/>
    <Output valueReference="39" dependencies="39"/>
    <Output valueReference="40" dependencies="30 32 34 36 38"/>
    <Output valueReference="41" dependencies="30 32 34 36 38"/>
    <Output valueReference="42" dependencies="30 32 34 36 38"/>
    <Output valueReference="43" dependencies="31 33 35 37 39"/>
    <Output valueReference="44" dependencies="31 33 35 37 39"/>
    <Output valueReference="45" dependencies="31 33 35 37 39"/>
    <Output valueReference="46" dependencies="30 31 33 34 35 37 39"/>
    <ContinuousStateDerivative valueReference="47" dependencies="31"/>
    <ContinuousStateDerivative valueReference="48" dependencies="21 22 23 24 25 26 28 30 31 33"/>
    <ContinuousStateDerivative valueReference="49" dependencies="33"/>
    <ContinuousStateDerivative valueReference="50" dependencies="21 22 23 24 25 26 28 30 31 33"/>
    <ContinuousStateDerivative valueReference="51" dependencies="35"/>
    <ContinuousStateDerivative valueReference="52" dependencies="21 22 23 24 25 26 27 34 35 37"/>
    <ContinuousStateDerivative valueReference="53" dependencies="37"/>
    <ContinuousStateDerivative valueReference="54" dependencies="21 22 23 24 25 26 27 34 35 37"/>
    <ContinuousStateDerivative valueReference="55" dependencies="39"/>
    <ContinuousStateDerivative valueReference="56" dependencies="21 22 23 24 25 26 29"/>
    <InitialUnknown valueReference="40" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 30 32 34 36 38 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="41" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 30 32 34 36 38 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="42" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 30 32 34 36 38 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="43" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 31 33 35 37 39 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="44" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 31 33 35 37 39 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="45" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 31 33 35 37 39 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="46" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 30 31 33 34 35 37 39 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="47" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 31 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="48" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 28 30 31 33 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="49" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 33 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="50" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 28 30 31 33 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="51" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 35 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="52" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 34 35 37 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="53" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 37 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="54" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 34 35 37 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="55" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 39 57 58 59 60 61 62 63 64 65 66"/>
    <InitialUnknown valueReference="56" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 29 57 58 59 60 61 62 63 64 65 66"/>
  </ModelStructure>
</fmiModelDescription>
