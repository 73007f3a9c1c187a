<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SpeedLoops" guid="{db0d9b4e-306a-8749-962a-35b6fb6fff44}" description="Three low-level omni-wheel speed loops (Abdelrahim et al. 2025, section II-B): speed-profile generators with acceleration and speed limits" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="SpeedLoops" completedIntegratorStepNotNeeded="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="SpeedLoops" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal"/>
    <Category name="logCalls" description="Every call of an FMI function with its arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" tolerance="0.000001" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="sample_period" valueReference="0" description="sample period of the speed loops" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.000001" max="1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="tau" valueReference="1" description="time constant of the speed profile's first-order response (about 20 ms to settle, Fig. 6)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="accel_limit" valueReference="2" description="wheel acceleration limit" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="speed_limit" valueReference="3" description="wheel speed limit" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="k_meas" valueReference="4" description="gain of the correction on the measured wheel speed (0: profile only, see docs/CONTROL.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_ref_1" valueReference="5" description="wheel 1 speed reference" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_ref_2" valueReference="6" description="wheel 2 speed reference" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_ref_3" valueReference="7" description="wheel 3 speed reference" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_1" valueReference="8" description="wheel 1 measured speed" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_2" valueReference="9" description="wheel 2 measured speed" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_3" valueReference="10" description="wheel 3 measured speed" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_ddot_1" valueReference="11" description="wheel 1 angular acceleration command" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="psi_ddot_2" valueReference="12" description="wheel 2 angular acceleration command" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="psi_ddot_3" valueReference="13" description="wheel 3 angular acceleration command" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_cmd_1" valueReference="14" description="wheel 1 speed commanded by the profile" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_cmd_2" valueReference="15" description="wheel 2 speed commanded by the profile" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="psi_dot_cmd_3" valueReference="16" description="wheel 3 speed commanded by the profile" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="12" dependencies="6 9"/>
      <Unknown index="13" dependencies="7 10"/>
      <Unknown index="14" dependencies="8 11"/>
      <Unknown index="15" dependencies="6"/>
      <Unknown index="16" dependencies="7"/>
      <Unknown index="17" dependencies="8"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="12" dependencies="1 2 3 4 5 6 9"/>
      <Unknown index="13" dependencies="1 2 3 4 5 7 10"/>
      <Unknown index="14" dependencies="1 2 3 4 5 8 11"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6"/>
      <Unknown index="16" dependencies="1 2 3 4 5 7"/>
      <Unknown index="17" dependencies="1 2 3 4 5 8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
