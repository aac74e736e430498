<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Generator" guid="{67958ecc-476b-9429-779a-33f45190065c}" description="Converter-fed generator: power follows P* through a first-order lag, limited by min(P_max, T_max*omega); per unit on the plant&apos;s bases" generationTool="vshp-generator 0.1.0 build.rs" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Generator" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Informational messages: initialisation, the model&apos;s notes during steps"/>
    <Category name="logStatusWarning" description="Messages of calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that returned fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that returned fmi2Fatal"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="T_p" valueReference="0" description="Time constant of the converter&apos;s power control (first-order lag)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0001" max="100.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="P_max" valueReference="1" description="Converter power rating (pu of the plant&apos;s P_R)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="1.1"/>
    </ScalarVariable>
    <ScalarVariable name="T_max" valueReference="2" description="Largest electromagnetic torque (pu): the power limit is min(P_max, T_max*omega)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="P_step" valueReference="3" description="Built-in set-point step: P* = P_ref + P_step from t = t_step on (pu)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="t_step" valueReference="4" description="Time of the built-in set-point step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_ref" valueReference="5" description="Power set-point P* of the converter (pu of P_R)" causality="input">
      <Real unit="1" min="-10.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="omega" valueReference="6" description="Shaft speed from the turbine/plant model (pu of n_R)" causality="input">
      <Real unit="1" min="0.0" max="3.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_g" valueReference="7" description="Electrical power drawn from the shaft (pu of P_R): connect to VSHP.P_g" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_lim" valueReference="8" description="Present power limit min(P_max, T_max*omega) (pu)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="T_g" valueReference="9" description="Electromagnetic torque P_g/omega (pu)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
