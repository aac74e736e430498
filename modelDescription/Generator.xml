<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Generator" guid="{ca92eb0a-d831-cc20-1ba3-670cf6402b70}" description="Converter of a variable speed unit: droop with dead band, virtual inertia, fast frequency reserve (a triggered step, held, ramped back), power and ramp limits, a speed guard down to the turbine&apos;s power P_turbine and the turbine&apos;s capability P_avail (a timed boost above it); pump mode for a negative P_ref, within the pump&apos;s zone [P_pump_min, P_pump_max] of absorbed power; P_g follows the set-point through a first-order lag; per unit on the plant&apos;s bases" generationTool="vshp-generator 0.1.0 build.rs" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Generator" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
    <ScalarVariable name="K_f" valueReference="0" description="Droop gain: pu of power per pu of frequency deviation (20 = 5 % droop)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="1000.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="dz" valueReference="1" description="Dead band of the droop on 1 - f_grid (pu of frequency); the droop starts from zero at its edge" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="0.5" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="H_v" valueReference="2" description="Virtual inertia constant: adds -2*H_v*df_m/dt to the set-point (0 = off)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="T_f" valueReference="3" description="Time constant of the frequency filter f_m whose derivative the virtual inertia uses" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="0.0001" max="10.0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="T_p" valueReference="4" description="Time constant of the converter&apos;s power control (first-order lag)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="0.0001" max="100.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="P_min" valueReference="5" description="Lower power limit in generating mode (P_ref &gt;= 0; pu); the speed guard wins over it (below omega_trip the converter draws P_turbine even if P_min is higher); not applied in pump mode (P_ref &lt; 0), where P_pump_min is the floor" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_max" valueReference="6" description="Converter power rating (pu of the plant&apos;s P_R), in both directions: the upper limit of P_g in generating mode, the largest absorbed power -P_g in pump mode (P_ref &lt; 0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="1.1"/>
    </ScalarVariable>
    <ScalarVariable name="omega_guard" valueReference="7" description="Speed guard: full power P_max at and above this speed, falling linearly to the turbine&apos;s P_turbine at omega_trip (pu)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="3.0" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="omega_trip" valueReference="8" description="Speed guard: at and below this speed the converter draws at most P_turbine (within [0, P_max]), so the shaft stops decelerating; linear up to P_max at omega_guard (pu; 0 = guard off); off in pump mode" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="3.0" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="P_rate" valueReference="9" description="Ramp limit of the drawn power |dP_g/dt| (pu/s)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="1e-6" max="1000000.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_step" valueReference="10" description="Built-in set-point step: P_ref + P_step from t = t_step on (pu), for runs without a master" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="t_step" valueReference="11" description="Time of the built-in set-point step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_grid" valueReference="12" description="Grid frequency (pu, 1 = nominal)" causality="input">
      <Real unit="1" min="0.5" max="1.5" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_ref" valueReference="13" description="Power set-point before droop and virtual inertia (pu of P_R); its sign sets the mode: &gt;= 0 generating, &lt; 0 pumping (absorbed power -P_ref)" causality="input">
      <Real unit="1" min="-10.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="omega" valueReference="14" description="Turbine speed from the plant model, for the speed guard (pu of n_R)" causality="input">
      <Real unit="1" min="0.0" max="3.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_g" valueReference="15" description="Power drawn from the shaft (pu of P_R): connect to VSHP.P_g" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_e" valueReference="16" description="Power delivered to the grid (pu; lossless, equals P_g)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_star" valueReference="17" description="Set-point P_sust + virtual inertia + FFR, before the power limits (pu)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_droop" valueReference="18" description="Droop share K_f*dz(1 - f_grid) of the set-point (pu)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_inertia" valueReference="19" description="Virtual inertia share -2*H_v*df_m/dt of the set-point (pu)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_lim" valueReference="20" description="Present upper power limit (pu): min(P_max, P_guard(omega, P_turbine)) in generating mode, -P_pump_min in pump mode" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="f_m" valueReference="21" description="Filtered grid frequency (pu)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="T_g" valueReference="22" description="Electromagnetic torque P_g/omega (pu)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="t_boost" valueReference="23" description="Longest time the droop above P_avail may draw on the shaft&apos;s kinetic energy; re-granted once P_ref + droop has stayed at or below P_avail this long" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="0.0" max="600.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_rate_back" valueReference="24" description="Rate at which the droop above P_avail is taken back after t_boost (pu/s)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="1e-6" max="100.0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="P_avail" valueReference="25" description="Largest steady power the turbine can give now (pu; connect to VSHP.P_avail): bounds P_ref + droop, never below P_min, in generating mode only; the default 1e3 means unconnected" causality="input">
      <Real unit="1" start="1000.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_sust" valueReference="26" description="Sustained part P_ref + droop after the capability bound P_avail (pu)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="boost_remaining" valueReference="27" description="Seconds of boost above P_avail the unit can still give (t_boost when armed, 0 after the hold)" causality="output" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="P_turbine" valueReference="28" description="The turbine&apos;s mechanical power (pu of P_R; connect to VSHP.P_m): the speed guard takes the power down to it, within [0, P_max], not to zero, so the shaft stops decelerating at omega_trip; the default 0 means unconnected (the guard down to zero)" causality="input">
      <Real unit="1" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_ffr" valueReference="29" description="Fast frequency reserve: the power step when f_grid falls to f_ffr (pu of P_R; 0 = off); like the virtual inertia not bounded by P_avail" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_ffr" valueReference="30" description="Activation level of the FFR on the raw f_grid (pu; 0.994 = 49.7 Hz at 50 Hz)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.9" max="1.0" start="0.994"/>
    </ScalarVariable>
    <ScalarVariable name="t_ffr_hold" valueReference="31" description="Support duration of the FFR: P_ffr is held this long from the trigger" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="600.0" start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="ffr_ramp" valueReference="32" description="Deactivation rate of the FFR after the hold, as a fraction of P_ffr per second" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="1e-6" max="100.0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="t_ffr_rearm" valueReference="33" description="Time from the end of the FFR&apos;s deactivation until it can trigger again" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="1000000.0" start="900.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_ffr_out" valueReference="34" description="FFR share of the set-point: P_ffr from the trigger for t_ffr_hold, then ramped to 0 at ffr_ramp*P_ffr per second (pu)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_pump_min" valueReference="35" description="Least power the pump may absorb (pu of P_R, positive; connect to VSHP.P_pump_min): in pump mode (P_ref &lt; 0) P_g stays at or below -P_pump_min; unused in generating mode; the default 0 means unconnected" causality="input">
      <Real unit="1" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_pump_max" valueReference="36" description="Largest power the pump may absorb (pu of P_R, positive; connect to VSHP.P_pump_max): in pump mode (P_ref &lt; 0) P_g stays at or above -min(P_max, P_pump_max); unused in generating mode; the default 1e3 means unconnected" causality="input">
      <Real unit="1" min="0.0" start="1000.0"/>
    </ScalarVariable>
    <ScalarVariable name="pump_margin" valueReference="37" description="Fraction of the pump&apos;s zone kept inside it: in pump mode the absorbed power stays within [P_pump_min*(1 + pump_margin), P_pump_max*(1 - pump_margin)], since the speed overshoots a little when it settles at a zone limit (the shaft with the waterway&apos;s slow mode) and VSHP stops a run that leaves the zone" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.02"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies="13 14 26"/>
      <Unknown index="19" dependencies="13"/>
      <Unknown index="20" dependencies="13"/>
      <Unknown index="21" dependencies="15 29 36"/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies="15"/>
      <Unknown index="27" dependencies="13 14 26"/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="35" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="16" dependencies="1 2 13 14 36 37 38"/>
      <Unknown index="17" dependencies="1 2 13 14 36 37 38"/>
      <Unknown index="18" dependencies="1 2 13 14"/>
      <Unknown index="19" dependencies="1 2 13"/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies="7 8 9 15 29 36 38"/>
      <Unknown index="22" dependencies="13"/>
      <Unknown index="23" dependencies="1 2 13 14 15 36 37 38"/>
      <Unknown index="27" dependencies="1 2 13 14"/>
      <Unknown index="28" dependencies="24"/>
      <Unknown index="35" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
