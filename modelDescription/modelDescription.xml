<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="VSHP" guid="{4ca52310-8aa3-8ffa-3706-a0d051416060}" description="Variable speed hydropower plant: waterway (headrace tunnel, surge tank, penstock), turbine (Euler, IEEE, Hygov or linearised), PID governor with guide vane servo, and optionally the shaft; for coupling with generator and converter models" generationTool="vshp 0.1.0 build.rs" variableNamingConvention="flat" numberOfEventIndicators="9">
  <ModelExchange modelIdentifier="VSHP" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="VSHP" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100.0" offset="0.0"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232" offset="0.0"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="MW" factor="1e-6" offset="0.0"/>
    </Unit>
    <Unit name="MW">
      <BaseUnit kg="1" m="2" s="-3" factor="1000000.0"/>
    </Unit>
    <Unit name="rpm">
      <BaseUnit s="-1" rad="1" factor="0.10471975511965977"/>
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
  <DefaultExperiment startTime="0.0" stopTime="300.0" tolerance="1e-6" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="turbine_model" valueReference="0" description="Turbine model: 1 Euler, 2 IEEE, 3 Hygov, 4 Linearised" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="4" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="penstock_model" valueReference="1" description="Penstock model: 1 rigid, 2 travelling_wave, 3 lumped_tanh" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="shaft_model" valueReference="2" description="Shaft: 1 internal (inertia in the FMU), 2 external (input omega_shaft)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="solver" valueReference="3" description="Integrator: 1 adaptive Dormand-Prince 5(4), 2 fixed-step RK4" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="tanh_order" valueReference="4" description="Order n of the lumped tanh penstock (2n+2 states)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="8" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="max_step" valueReference="5" description="Upper bound of the internal step; the tolerance sets the accuracy, so this need not be small (RK4 steps at rk4_step)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="1.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="Q_R" valueReference="6" description="Plant rated flow (base of q)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/s" min="0.001" max="1000000.0" start="170.0"/>
    </ScalarVariable>
    <ScalarVariable name="H_R" valueReference="7" description="Plant rated head (base of h)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="1000000.0" start="425.0"/>
    </ScalarVariable>
    <ScalarVariable name="Q_Rt" valueReference="8" description="Turbine rated flow (base of q_t)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/s" min="0.001" max="1000000.0" start="153.0"/>
    </ScalarVariable>
    <ScalarVariable name="H_Rt" valueReference="9" description="Turbine rated head (base of h_t)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="1000000.0" start="425.0"/>
    </ScalarVariable>
    <ScalarVariable name="n_R" valueReference="10" description="Rated speed (omega = 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rpm" min="0.001" max="1000000.0" start="750.0"/>
    </ScalarVariable>
    <ScalarVariable name="rho" valueReference="11" description="Water density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="1.0" max="2000.0" start="1000.0"/>
    </ScalarVariable>
    <ScalarVariable name="g_grav" valueReference="12" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.1" max="100.0" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="T_w" valueReference="13" description="Penstock water starting time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100.0" start="1.211"/>
    </ScalarVariable>
    <ScalarVariable name="T_e" valueReference="14" description="Penstock wave travel time L/a" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0001" max="10.0" start="0.126"/>
    </ScalarVariable>
    <ScalarVariable name="f_p1" valueReference="15" description="Penstock friction coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="0.049"/>
    </ScalarVariable>
    <ScalarVariable name="f_p0" valueReference="16" description="Surge tank throttle loss coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="0.036"/>
    </ScalarVariable>
    <ScalarVariable name="C_s" valueReference="17" description="Surge tank storage constant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="1000000.0" start="0.099"/>
    </ScalarVariable>
    <ScalarVariable name="T_w2" valueReference="18" description="Headrace tunnel water starting time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="1000.0" start="4.34"/>
    </ScalarVariable>
    <ScalarVariable name="f_p2" valueReference="19" description="Headrace tunnel friction coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="A_t" valueReference="20" description="Turbine gain (IEEE, Hygov)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.001" max="10.0" start="1.075"/>
    </ScalarVariable>
    <ScalarVariable name="q_nl" valueReference="21" description="No-load flow (IEEE, Hygov)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.07"/>
    </ScalarVariable>
    <ScalarVariable name="D_t" valueReference="22" description="Turbine speed damping (IEEE, Hygov)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="psi" valueReference="23" description="Euler turbine constant psi (runner outlet)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="0.376"/>
    </ScalarVariable>
    <ScalarVariable name="xi" valueReference="24" description="Euler turbine constant xi (runner inlet)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.001" max="10.0" start="0.906"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_1R" valueReference="25" description="Guide vane outlet angle at the rated point" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.001" max="1.5707963267948966" start="0.738"/>
    </ScalarVariable>
    <ScalarVariable name="sigma" valueReference="26" description="Euler turbine centrifugal head constant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="0.369"/>
    </ScalarVariable>
    <ScalarVariable name="T_wt" valueReference="27" description="Water starting time of the Euler momentum equation (docs/model.md D7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100.0" start="1.211"/>
    </ScalarVariable>
    <ScalarVariable name="T_a" valueReference="28" description="Mechanical starting time of turbine and generator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="1000.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_min" valueReference="29" description="Lowest speed before the simulation stops (stall)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="omega_max" valueReference="30" description="Highest speed before the simulation stops (runaway)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_p" valueReference="31" description="Governor proportional gain" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="100.0" start="1.8"/>
    </ScalarVariable>
    <ScalarVariable name="k_i" valueReference="32" description="Governor integral gain" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" max="100.0" start="0.172"/>
    </ScalarVariable>
    <ScalarVariable name="k_d" valueReference="33" description="Governor derivative gain (on measured speed)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="0.0" max="100.0" start="0.696"/>
    </ScalarVariable>
    <ScalarVariable name="T_G" valueReference="34" description="Guide vane servo time constant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0001" max="100.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="g_rate" valueReference="35" description="Guide vane rate limit, both directions" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="1e-6" max="100.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="g_min" valueReference="36" description="Lower guide vane limit" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="g_max" valueReference="37" description="Upper guide vane limit" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="T_d" valueReference="38" description="Derivative filter time constant (0: exact derivative; otherwise at least 1e-4 s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="Z_0" valueReference="39" description="Penstock surge impedance T_w/T_e" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_R" valueReference="40" description="Rated power eta_R*rho*g_grav*Q_Rt*H_Rt" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="eta_R" valueReference="41" description="Euler hydraulic efficiency at the rated point xi/cos(alpha_1R) - psi" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_g" valueReference="42" description="Power drawn by the generator/converter (pu of P_R)" causality="input">
      <Real unit="1" min="-2.0" max="2.0" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="omega_ref" valueReference="43" description="Speed reference of the governor (pu of n_R)" causality="input">
      <Real unit="1" min="0.2" max="2.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_shaft" valueReference="44" description="Shaft speed from an external generator model (shaft_model = 2)" causality="input">
      <Real unit="1" min="0.0" max="3.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega" valueReference="45" description="Turbine speed (pu of n_R)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="speed_rpm" valueReference="46" description="Turbine speed" causality="output" initial="calculated">
      <Real unit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="P_m" valueReference="47" description="Mechanical power (pu of P_R)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_m_MW" valueReference="48" description="Mechanical power" causality="output" initial="calculated">
      <Real unit="MW"/>
    </ScalarVariable>
    <ScalarVariable name="T_m" valueReference="49" description="Mechanical torque P_m/omega (pu)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q" valueReference="50" description="Turbine flow (pu of Q_R)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="Q" valueReference="51" description="Turbine flow" causality="output" initial="calculated">
      <Real unit="m3/s"/>
    </ScalarVariable>
    <ScalarVariable name="h" valueReference="52" description="Head at the turbine inlet (pu of H_R)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="H" valueReference="53" description="Head at the turbine inlet" causality="output" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="h_j" valueReference="54" description="Head at the tunnel/surge tank/penstock junction" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_st" valueReference="55" description="Surge tank level (pu head)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_hr" valueReference="56" description="Headrace tunnel flow" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_in" valueReference="57" description="Flow entering the penstock" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_t" valueReference="58" description="Turbine flow in turbine base (pu of Q_Rt)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="h_t" valueReference="59" description="Turbine head in turbine base (pu of H_Rt)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="60" description="Guide vane opening" causality="output" initial="calculated">
      <Real unit="1" displayUnit="%"/>
    </ScalarVariable>
    <ScalarVariable name="g_ref" valueReference="61" description="Guide vane reference from the governor" causality="output" initial="calculated">
      <Real unit="1" displayUnit="%"/>
    </ScalarVariable>
    <ScalarVariable name="kappa" valueReference="62" description="Opening degree of the turbine g*Q_R/Q_Rt" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eta_h" valueReference="63" description="Hydraulic efficiency of the turbine" causality="output" initial="calculated">
      <Real unit="1" displayUnit="%"/>
    </ScalarVariable>
    <ScalarVariable name="eta_total" valueReference="64" description="Mechanical power over hydraulic power at the reservoir&apos;s gross head" causality="output" initial="calculated">
      <Real unit="1" displayUnit="%"/>
    </ScalarVariable>
    <ScalarVariable name="x_i" valueReference="65" description="Governor integrator state" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_d" valueReference="66" description="Speed derivative filter state (T_d &gt; 0)" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_flow" valueReference="67" description="Turbine flow state: q_t (Euler), q (IEEE with rigid penstock, Hygov), x (Linearised); 0 otherwise" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_1" valueReference="68" description="Lumped tanh penstock state 1" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_2" valueReference="69" description="Lumped tanh penstock state 2" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_3" valueReference="70" description="Lumped tanh penstock state 3" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_4" valueReference="71" description="Lumped tanh penstock state 4" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_5" valueReference="72" description="Lumped tanh penstock state 5" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_6" valueReference="73" description="Lumped tanh penstock state 6" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_7" valueReference="74" description="Lumped tanh penstock state 7" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_8" valueReference="75" description="Lumped tanh penstock state 8" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_9" valueReference="76" description="Lumped tanh penstock state 9" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_10" valueReference="77" description="Lumped tanh penstock state 10" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_11" valueReference="78" description="Lumped tanh penstock state 11" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_12" valueReference="79" description="Lumped tanh penstock state 12" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_13" valueReference="80" description="Lumped tanh penstock state 13" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_14" valueReference="81" description="Lumped tanh penstock state 14" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_15" valueReference="82" description="Lumped tanh penstock state 15" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_16" valueReference="83" description="Lumped tanh penstock state 16" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_17" valueReference="84" description="Lumped tanh penstock state 17" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_pd_18" valueReference="85" description="Lumped tanh penstock state 18" causality="local" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="der_omega" valueReference="86" description="Time derivative of omega" causality="local" initial="calculated">
      <Real derivative="46" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_st" valueReference="87" description="Time derivative of x_st" causality="local" initial="calculated">
      <Real derivative="56" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_q_hr" valueReference="88" description="Time derivative of q_hr" causality="local" initial="calculated">
      <Real derivative="57" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_g" valueReference="89" description="Time derivative of g" causality="local" initial="calculated">
      <Real derivative="61" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_i" valueReference="90" description="Time derivative of x_i" causality="local" initial="calculated">
      <Real derivative="66" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_d" valueReference="91" description="Time derivative of x_d" causality="local" initial="calculated">
      <Real derivative="67" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_flow" valueReference="92" description="Time derivative of x_flow" causality="local" initial="calculated">
      <Real derivative="68" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_1" valueReference="93" description="Time derivative of x_pd_1" causality="local" initial="calculated">
      <Real derivative="69" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_2" valueReference="94" description="Time derivative of x_pd_2" causality="local" initial="calculated">
      <Real derivative="70" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_3" valueReference="95" description="Time derivative of x_pd_3" causality="local" initial="calculated">
      <Real derivative="71" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_4" valueReference="96" description="Time derivative of x_pd_4" causality="local" initial="calculated">
      <Real derivative="72" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_5" valueReference="97" description="Time derivative of x_pd_5" causality="local" initial="calculated">
      <Real derivative="73" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_6" valueReference="98" description="Time derivative of x_pd_6" causality="local" initial="calculated">
      <Real derivative="74" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_7" valueReference="99" description="Time derivative of x_pd_7" causality="local" initial="calculated">
      <Real derivative="75" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_8" valueReference="100" description="Time derivative of x_pd_8" causality="local" initial="calculated">
      <Real derivative="76" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_9" valueReference="101" description="Time derivative of x_pd_9" causality="local" initial="calculated">
      <Real derivative="77" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_10" valueReference="102" description="Time derivative of x_pd_10" causality="local" initial="calculated">
      <Real derivative="78" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_11" valueReference="103" description="Time derivative of x_pd_11" causality="local" initial="calculated">
      <Real derivative="79" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_12" valueReference="104" description="Time derivative of x_pd_12" causality="local" initial="calculated">
      <Real derivative="80" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_13" valueReference="105" description="Time derivative of x_pd_13" causality="local" initial="calculated">
      <Real derivative="81" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_14" valueReference="106" description="Time derivative of x_pd_14" causality="local" initial="calculated">
      <Real derivative="82" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_15" valueReference="107" description="Time derivative of x_pd_15" causality="local" initial="calculated">
      <Real derivative="83" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_16" valueReference="108" description="Time derivative of x_pd_16" causality="local" initial="calculated">
      <Real derivative="84" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_17" valueReference="109" description="Time derivative of x_pd_17" causality="local" initial="calculated">
      <Real derivative="85" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="der_x_pd_18" valueReference="110" description="Time derivative of x_pd_18" causality="local" initial="calculated">
      <Real derivative="86" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="h_0" valueReference="111" description="Reservoir head net of tail water (pu of H_R): the waterway&apos;s upstream boundary for Euler, IEEE and Hygov (Linearised ignores it)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.5" max="1.5" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="speed_reference" valueReference="112" description="Speed reference of the governor: 1 the input omega_ref, 2 the speed of best efficiency omega_best(P_g) through the rate limit omega_ref_rate" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega_best_min" valueReference="113" description="Lowest speed the speed of best efficiency is searched from" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.2" max="2.0" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="omega_best_max" valueReference="114" description="Highest speed the speed of best efficiency is searched to" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.2" max="2.0" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="omega_ref_rate" valueReference="115" description="Rate limit of the best-efficiency speed reference (speed_reference = 2)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="1e-6" max="10.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="omega_best" valueReference="116" description="Speed of best efficiency of the steady state at the present P_g and h_0 (pu of n_R)" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="omega_set" valueReference="117" description="Speed reference the governor uses: omega_ref, or the rate-limited omega_best with speed_reference = 2" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="opening_qs" valueReference="118" description="Opening below which the turbine flow&apos;s time constant is bounded (docs/model.md D9); raised to rk4_step/T with RK4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1e-6" max="0.1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="rk4_step" valueReference="119" description="Fixed internal step of the RK4 solver (solver = 2, which does not read max_step)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="1.0" start="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="R_p" valueReference="120" description="Permanent droop of the governor (pu speed per pu opening): e = omega_ref - omega - R_p*(g_ref - g_0), g_0 the initial equilibrium&apos;s opening; 0 = none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="0.2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_avail" valueReference="121" description="Largest steady mechanical power at the present speed and reservoir head with g &lt;= g_max (pu of P_R); 0 in pump mode" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="operating_mode" valueReference="122" description="Operating mode: 1 generating, 2 pumping (the converter sets the absorbed power -P_g; the governor is off)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="h_so" valueReference="123" description="Pump shut-off head at omega = 1 (pu of H_R): h_pump = h_so*omega^2 - c_p*q_p*|q_p|" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="10.0" start="1.34"/>
    </ScalarVariable>
    <ScalarVariable name="c_p" valueReference="124" description="Pump head-flow coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="0.736"/>
    </ScalarVariable>
    <ScalarVariable name="phi_b" valueReference="125" description="Pump best-efficiency flow ratio q_p/omega" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.001" max="10.0" start="0.65"/>
    </ScalarVariable>
    <ScalarVariable name="eta_pmax" valueReference="126" description="Pump best efficiency: eta_p = eta_pmax*(1 - k_eta*(phi/phi_b - 1)^2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="1.0" start="0.92"/>
    </ScalarVariable>
    <ScalarVariable name="k_eta" valueReference="127" description="Curvature of the pump&apos;s efficiency in phi/phi_b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="100.0" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="phi_lo" valueReference="128" description="Lower limit of the pump&apos;s zone in phi/phi_b (below it: the unstable part-load saddle)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="0.75"/>
    </ScalarVariable>
    <ScalarVariable name="phi_hi" valueReference="129" description="Upper limit of the pump&apos;s zone in phi/phi_b (above it: cavitation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="10.0" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="P_pump_rated" valueReference="130" description="Motor rating in pump mode: the largest absorbed power -P_g (pu of P_R)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.001" max="10.0" start="1.1"/>
    </ScalarVariable>
    <ScalarVariable name="g_pump" valueReference="131" description="Guide vane opening while pumping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_pump_min" valueReference="132" description="Smallest steady absorbed power in pump mode at the present reservoir head: at phi/phi_b = phi_lo (pu of P_R); 0 when generating" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="P_pump_max" valueReference="133" description="Largest steady absorbed power in pump mode at the present reservoir head: at phi/phi_b = phi_hi, at most P_pump_rated (pu of P_R); 0 when generating" causality="output" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="46" dependencies="45 46" dependenciesKind="fixed fixed"/>
      <Unknown index="47" dependencies="45 46" dependenciesKind="fixed fixed"/>
      <Unknown index="48" dependencies="45 46 56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="49" dependencies="45 46 56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="50" dependencies="45 46 56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="51" dependencies="56 57 61 68 70 71 73 75 77 79 81 83 85" dependenciesKind="dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="52" dependencies="56 57 61 68 70 71 73 75 77 79 81 83 85" dependenciesKind="dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="53" dependencies="45 46 56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="54" dependencies="45 46 56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="55" dependencies="56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="56" dependencies="56" dependenciesKind="fixed"/>
      <Unknown index="57" dependencies="57 68" dependenciesKind="fixed fixed"/>
      <Unknown index="58" dependencies="56 57 61 68 70 71 73 75 77 79 81 83 85" dependenciesKind="dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="59" dependencies="56 57 61 68 70 71 73 75 77 79 81 83 85" dependenciesKind="dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="60" dependencies="45 46 56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="61" dependencies="61" dependenciesKind="constant"/>
      <Unknown index="62" dependencies="43 44 45 46 56 57 61 66 67 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="63" dependencies="61" dependenciesKind="fixed"/>
      <Unknown index="64" dependencies="45 46 56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="65" dependencies="45 46 56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="117" dependencies="43"/>
      <Unknown index="118" dependencies="44" dependenciesKind="fixed"/>
      <Unknown index="122" dependencies="45 46"/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="87" dependencies="43 46 56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="88" dependencies="56 57 61 68 70 71 73 75 77 79 81 83 85" dependenciesKind="dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="89" dependencies="56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="90" dependencies="43 44 45 46 56 57 61 66 67 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="91" dependencies="43 44 45 46 56 57 61 66 67 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="92" dependencies="45 46 67" dependenciesKind="fixed fixed fixed"/>
      <Unknown index="93" dependencies="45 46 56 57 61 68 70 71 73 75 77 79 81 83 85"/>
      <Unknown index="94" dependencies="70" dependenciesKind="fixed"/>
      <Unknown index="95" dependencies="56 57 61 68 69 70 71 73 75 77 79 81 83 85" dependenciesKind="dependent dependent dependent fixed fixed dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="96" dependencies="72" dependenciesKind="fixed"/>
      <Unknown index="97" dependencies="70 71" dependenciesKind="fixed fixed"/>
      <Unknown index="98" dependencies="74" dependenciesKind="fixed"/>
      <Unknown index="99" dependencies="70 71 73" dependenciesKind="fixed fixed fixed"/>
      <Unknown index="100" dependencies="76" dependenciesKind="fixed"/>
      <Unknown index="101" dependencies="70 71 73 75" dependenciesKind="fixed fixed fixed fixed"/>
      <Unknown index="102" dependencies="78" dependenciesKind="fixed"/>
      <Unknown index="103" dependencies="70 71 73 75 77" dependenciesKind="fixed fixed fixed fixed fixed"/>
      <Unknown index="104" dependencies="80" dependenciesKind="fixed"/>
      <Unknown index="105" dependencies="70 71 73 75 77 79" dependenciesKind="fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="106" dependencies="82" dependenciesKind="fixed"/>
      <Unknown index="107" dependencies="70 71 73 75 77 79 81" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="108" dependencies="84" dependenciesKind="fixed"/>
      <Unknown index="109" dependencies="70 71 73 75 77 79 81 83" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="110" dependencies="86" dependenciesKind="fixed"/>
      <Unknown index="111" dependencies="70 71 73 75 77 79 81 83 85" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="40" dependencies="14 15"/>
      <Unknown index="41" dependencies="9 10 12 13 24 25 26"/>
      <Unknown index="42" dependencies="24 25 26"/>
      <Unknown index="46" dependencies="1 3 7 8 9 10 16 20 24 25 26 27 37 38 43 44 45 112 113 114 115 124 125 126 127 128"/>
      <Unknown index="47" dependencies="1 3 7 8 9 10 11 16 20 24 25 26 27 37 38 43 44 45 112 113 114 115 124 125 126 127 128"/>
      <Unknown index="48" dependencies="3 7 8 9 10 16 20 24 25 26 43 45 112 123 124 125 126 127 128"/>
      <Unknown index="49" dependencies="3 7 8 9 10 12 13 16 20 24 25 26 43 45 112 123 124 125 126 127 128"/>
      <Unknown index="50" dependencies="1 3 7 8 9 10 16 20 24 25 26 27 37 38 43 44 45 112 113 114 115 123 124 125 126 127 128"/>
      <Unknown index="51" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="52" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="53" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="54" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="55" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="56" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="57" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="58" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="59" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="60" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="61" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 37 38 43 44 45 112 113 114 115 123 132"/>
      <Unknown index="62" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 32 37 38 43 44 45 112 113 114 115 121 123 132"/>
      <Unknown index="63" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 37 38 43 44 45 112 113 114 115 123 132"/>
      <Unknown index="64" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="65" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="66" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 37 38 43 44 45 112 113 114 115 123 132"/>
      <Unknown index="67" dependencies="1 3 7 8 9 10 16 20 24 25 26 27 37 38 43 44 45 112 113 114 115 124 125 126 127 128"/>
      <Unknown index="68" dependencies="1 2 3 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="69" dependencies="1 2 3 5 7 8 9 10 16 20 21 22 23 24 25 26 27 43 44 45 112 113 114 123 124 125 126 127 128"/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies="1 3 7 8 9 10 16 20 24 25 26 27 32 35 36 37 38 43 44 45 112 113 114 115 121 123"/>
      <Unknown index="91" dependencies="1 3 7 8 9 10 16 20 24 25 26 27 32 33 37 38 43 44 45 112 113 114 115 121 123"/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="117" dependencies="1 7 8 9 10 16 20 24 25 26 27 37 38 43 112 114 115 123 124 125 126"/>
      <Unknown index="118" dependencies="1 7 8 9 10 16 20 24 25 26 27 37 38 43 44 112 113 114 115 123"/>
      <Unknown index="122" dependencies="1 3 7 8 9 10 16 20 21 22 23 24 25 26 27 37 38 43 44 45 112 113 114 115 123"/>
      <Unknown index="133" dependencies="7 8 9 10 16 20 24 25 26 112 123 124 125 126 127 128 129"/>
      <Unknown index="134" dependencies="7 8 9 10 16 20 24 25 26 112 123 124 125 126 127 128 130 131"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
