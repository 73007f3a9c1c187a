<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Oscillator" instantiationToken="{6ff3c6db-2c8c-88f5-acba-d7d57e5f1a57}" description="Damped mass-spring oscillator with a force input (test model of the FMI layer)" version="1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="Oscillator" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="Oscillator" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>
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
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi3Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal"/>
    <Category name="logCalls" description="Every call of an FMI function with its arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" tolerance="0.000001" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000000" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="m" valueReference="0" description="Mass" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.000000001" start="1"/>
    <Float64 name="k" valueReference="1" description="Spring stiffness" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0" start="4"/>
    <Float64 name="c" valueReference="2" description="Viscous damping coefficient (tunable)" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0" start="0.4"/>
    <Boolean name="damped" valueReference="3" description="Whether the damper is connected" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Int32 name="substeps" valueReference="4" description="RK4 steps per communication step (Co-Simulation)" causality="parameter" variability="fixed" initial="exact" min="1" max="100000" start="10"/>
    <Float64 name="sample_period" valueReference="5" description="Period of the sampled output x_sampled" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.000001" start="0.1"/>
    <Float64 name="lever" valueReference="6" description="Length of the lever whose angle theta is reported" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.5"/>
    <Float64 name="u" valueReference="7" description="Force on the mass" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="x" valueReference="8" description="Position of the mass" causality="output" variability="continuous" initial="exact" unit="m" nominal="1" start="1"/>
    <Float64 name="v" valueReference="9" description="Velocity of the mass" causality="output" variability="continuous" initial="exact" unit="m/s" start="0"/>
    <Float64 name="der(x)" valueReference="10" description="Derivative of x" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="8"/>
    <Float64 name="der(v)" valueReference="11" description="Derivative of v" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="9"/>
    <Float64 name="a" valueReference="12" description="Acceleration of the mass" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="theta" valueReference="13" description="Angle atan(x/lever) of the lever" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="x_sampled" valueReference="14" description="x sampled every sample_period (zero-order hold)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Int32 name="crossings" valueReference="15" description="Number of zero crossings of x so far" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="eventIndicator1" valueReference="1000000001" description="Event indicator (its zero crossings are state events)" causality="local" variability="continuous"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="8" dependencies="8"/>
    <Output valueReference="9" dependencies="9"/>
    <Output valueReference="12" dependencies="7 8 9"/>
    <Output valueReference="13" dependencies="8"/>
    <Output valueReference="14" dependencies="8"/>
    <Output valueReference="15" dependencies="8"/>
    <ContinuousStateDerivative valueReference="10" dependencies="9"/>
    <ContinuousStateDerivative valueReference="11" dependencies="7 8 9"/>
    <InitialUnknown valueReference="10" dependencies="0 1 2 3 4 5 6 9"/>
    <InitialUnknown valueReference="11" dependencies="0 1 2 3 4 5 6 7 8 9"/>
    <InitialUnknown valueReference="12" dependencies="0 1 2 3 4 5 6 7 8 9"/>
    <InitialUnknown valueReference="13" dependencies="0 1 2 3 4 5 6 8"/>
    <InitialUnknown valueReference="14" dependencies="0 1 2 3 4 5 6 8"/>
    <InitialUnknown valueReference="15" dependencies="0 1 2 3 4 5 6 8"/>
    <EventIndicator valueReference="1000000001"/>
  </ModelStructure>
</fmiModelDescription>
