<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="SpeedLoops" instantiationToken="{de4496e1-f6ae-8f1b-8593-062f4cc31aed}" description="Three low-level omni-wheel speed loops (Abdelrahim et al. 2025, section II-B): speed-profile generators with acceleration and speed limits" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="SpeedLoops" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="SpeedLoops" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
  <DefaultExperiment startTime="0" stopTime="1" tolerance="0.000001" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000000" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="sample_period" valueReference="0" description="sample period of the speed loops" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000001" max="1" start="0.001"/>
    <Float64 name="tau" valueReference="1" description="time constant of the speed profile's first-order response (about 20 ms to settle, Fig. 6)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.005"/>
    <Float64 name="accel_limit" valueReference="2" description="wheel acceleration limit" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" min="0" start="2000"/>
    <Float64 name="speed_limit" valueReference="3" description="wheel speed limit" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0" start="100"/>
    <Float64 name="k_meas" valueReference="4" description="gain of the correction on the measured wheel speed (0: profile only, see docs/CONTROL.md)" causality="parameter" variability="fixed" initial="exact" unit="1/s" start="0"/>
    <Float64 name="psi_dot_ref_1" valueReference="5" description="wheel 1 speed reference" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="psi_dot_ref_2" valueReference="6" description="wheel 2 speed reference" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="psi_dot_ref_3" valueReference="7" description="wheel 3 speed reference" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="psi_dot_1" valueReference="8" description="wheel 1 measured speed" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="psi_dot_2" valueReference="9" description="wheel 2 measured speed" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="psi_dot_3" valueReference="10" description="wheel 3 measured speed" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="psi_ddot_1" valueReference="11" description="wheel 1 angular acceleration command" causality="output" variability="discrete" initial="calculated" unit="rad/s2"/>
    <Float64 name="psi_ddot_2" valueReference="12" description="wheel 2 angular acceleration command" causality="output" variability="discrete" initial="calculated" unit="rad/s2"/>
    <Float64 name="psi_ddot_3" valueReference="13" description="wheel 3 angular acceleration command" causality="output" variability="discrete" initial="calculated" unit="rad/s2"/>
    <Float64 name="psi_dot_cmd_1" valueReference="14" description="wheel 1 speed commanded by the profile" causality="output" variability="discrete" initial="calculated" unit="rad/s"/>
    <Float64 name="psi_dot_cmd_2" valueReference="15" description="wheel 2 speed commanded by the profile" causality="output" variability="discrete" initial="calculated" unit="rad/s"/>
    <Float64 name="psi_dot_cmd_3" valueReference="16" description="wheel 3 speed commanded by the profile" causality="output" variability="discrete" initial="calculated" unit="rad/s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="11" dependencies="5 8"/>
    <Output valueReference="12" dependencies="6 9"/>
    <Output valueReference="13" dependencies="7 10"/>
    <Output valueReference="14" dependencies="5"/>
    <Output valueReference="15" dependencies="6"/>
    <Output valueReference="16" dependencies="7"/>
    <InitialUnknown valueReference="11" dependencies="0 1 2 3 4 5 8"/>
    <InitialUnknown valueReference="12" dependencies="0 1 2 3 4 6 9"/>
    <InitialUnknown valueReference="13" dependencies="0 1 2 3 4 7 10"/>
    <InitialUnknown valueReference="14" dependencies="0 1 2 3 4 5"/>
    <InitialUnknown valueReference="15" dependencies="0 1 2 3 4 6"/>
    <InitialUnknown valueReference="16" dependencies="0 1 2 3 4 7"/>
  </ModelStructure>
</fmiModelDescription>
