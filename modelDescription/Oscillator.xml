<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Oscillator" guid="{c9bc9eb7-7f46-8b6d-a8d3-7480c31ed71a}" description="Damped mass-spring oscillator with a force input (test model of the FMI layer)" version="1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="Oscillator" completedIntegratorStepNotNeeded="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="Oscillator" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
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
  <DefaultExperiment startTime="0" stopTime="10" tolerance="0.000001" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="m" valueReference="0" description="Mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.000000001" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="1" description="Spring stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0" start="4"/>
    </ScalarVariable>
    <ScalarVariable name="c" valueReference="2" description="Viscous damping coefficient (tunable)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="damped" valueReference="3" description="Whether the damper is connected" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="substeps" valueReference="4" description="RK4 steps per communication step (Co-Simulation)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="100000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="sample_period" valueReference="5" description="Period of the sampled output x_sampled" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.000001" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="lever" valueReference="6" description="Length of the lever whose angle theta is reported" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="7" description="Force on the mass" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="8" description="Position of the mass" causality="output" variability="continuous" initial="exact">
      <Real unit="m" nominal="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="9" description="Velocity of the mass" causality="output" variability="continuous" initial="exact">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="10" description="Derivative of x" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="9"/>
    </ScalarVariable>
    <ScalarVariable name="der(v)" valueReference="11" description="Derivative of v" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="10"/>
    </ScalarVariable>
    <ScalarVariable name="a" valueReference="12" description="Acceleration of the mass" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="13" description="Angle atan(x/lever) of the lever" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="x_sampled" valueReference="14" description="x sampled every sample_period (zero-order hold)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="crossings" valueReference="15" description="Number of zero crossings of x so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies="9"/>
      <Unknown index="10" dependencies="10"/>
      <Unknown index="13" dependencies="8 9 10"/>
      <Unknown index="14" dependencies="9"/>
      <Unknown index="15" dependencies="9"/>
      <Unknown index="16" dependencies="9"/>
    </Outputs>
    <Derivatives>
      <Unknown index="11" dependencies="10"/>
      <Unknown index="12" dependencies="8 9 10"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 10"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9 10"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 9"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 9"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
