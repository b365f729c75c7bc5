<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Gearbox" guid="{637be9e0-5ff4-43ca-9d5f-63b51f20b110}" description="Torsional dynamics of a 1.5 MW wind-turbine drive train with a flexible sun-gear shaft: one planetary and two parallel stages, full 8-DOF chain or two-mass model, exact (matrix-exponential) or RK4 integration. Inputs Q1 (rotor torque) and Q2 (generator torque); outputs the dynamic transmission error, sun-shaft torque and acceleration, and the shaft speeds." author="Gearbox developers" version="0.1.0" generationTool="fmi-layer" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Gearbox" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="Gearbox" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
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
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages returned with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages returned with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages returned with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages returned with status fmi2Fatal"/>
    <Category name="logCalls" description="Every call of an FMI function with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="Q1" valueReference="1" description="Aerodynamic torque on the rotor (main shaft), positive driving" causality="input" variability="continuous">
      <Real unit="N.m" min="-1000000000000.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="Q2" valueReference="2" description="Generator electromagnetic torque on the high-speed shaft, positive braking" causality="input" variability="continuous">
      <Real unit="N.m" min="-1000000000000.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta" valueReference="10" description="Dynamic transmission error theta_gen - N*theta_rotor at the generator shaft (eq. 19)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="delta_sync" valueReference="11" description="Quasi-static (synchronization) part of delta under the present inputs (eq. 23, corrected)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="delta_vib" valueReference="12" description="Free-vibration part of delta, delta - delta_sync (eq. 23, corrected)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="M" valueReference="13" description="Sun-shaft torque k_s*(theta_sun - theta_4), positive when carrying driving torque (eq. 24)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_sun" valueReference="14" description="Angular acceleration of the sun gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="omega_rotor" valueReference="15" description="Rotor speed, for a coupled rotor model" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_gen" valueReference="16" description="Generator-shaft speed, for a coupled generator model" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="model" valueReference="100" description="Model: 1 = two-mass reduced model (paper section 4), 2 = full 8-DOF chain (paper section 3)" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="solver" valueReference="101" description="Integrator: 1 = exact (matrix exponential), 2 = RK4 with stable sub-steps (the paper's method)" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="beta" valueReference="102" description="Stiffness-proportional damping coefficient, C = beta*K" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="z_planet" valueReference="110" description="Planet teeth (Table 1, gear 2)" causality="parameter" variability="fixed">
      <Integer min="1" start="43"/>
    </ScalarVariable>
    <ScalarVariable name="z_ring" valueReference="111" description="Ring teeth (Table 1, gear 2'); must exceed z_planet" causality="parameter" variability="fixed">
      <Integer min="1" start="111"/>
    </ScalarVariable>
    <ScalarVariable name="z_sun" valueReference="112" description="Sun teeth (Table 1, gear 3)" causality="parameter" variability="fixed">
      <Integer min="1" start="23"/>
    </ScalarVariable>
    <ScalarVariable name="z_4" valueReference="113" description="Stage-2 wheel teeth (Table 1, gear 4)" causality="parameter" variability="fixed">
      <Integer min="1" start="99"/>
    </ScalarVariable>
    <ScalarVariable name="z_4p" valueReference="114" description="Stage-2 pinion teeth (Table 1, gear 4')" causality="parameter" variability="fixed">
      <Integer min="1" start="23"/>
    </ScalarVariable>
    <ScalarVariable name="z_5" valueReference="115" description="Stage-3 wheel teeth (Table 1, gear 5)" causality="parameter" variability="fixed">
      <Integer min="1" start="104"/>
    </ScalarVariable>
    <ScalarVariable name="z_5p" valueReference="116" description="Stage-3 pinion teeth (Table 1, gear 5')" causality="parameter" variability="fixed">
      <Integer min="1" start="27"/>
    </ScalarVariable>
    <ScalarVariable name="n_planets" valueReference="117" description="Number of planets" causality="parameter" variability="fixed">
      <Integer min="1" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="m_planetary" valueReference="120" description="Module of the planetary stage (Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.012"/>
    </ScalarVariable>
    <ScalarVariable name="m_4" valueReference="121" description="Module of stage 2 (Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="m_5" valueReference="122" description="Module of stage 3 (Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.006"/>
    </ScalarVariable>
    <ScalarVariable name="J_rotor" valueReference="130" description="Rotor inertia with hub and main shaft (NREL WindPACT 1.5 MW)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="2950000.0"/>
    </ScalarVariable>
    <ScalarVariable name="J_carrier" valueReference="131" description="Planet-carrier inertia (without the orbiting planets)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="255.134"/>
    </ScalarVariable>
    <ScalarVariable name="J_planet" valueReference="132" description="Inertia of one planet about its own axis" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="14.5177"/>
    </ScalarVariable>
    <ScalarVariable name="J_sun" valueReference="133" description="Sun-gear inertia" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="1.31849"/>
    </ScalarVariable>
    <ScalarVariable name="J_4" valueReference="134" description="Stage-2 wheel inertia (far end of the sun shaft)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="185.076"/>
    </ScalarVariable>
    <ScalarVariable name="J_int" valueReference="135" description="Intermediate-shaft inertia (pinion 4' with wheel 5)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="19.2558"/>
    </ScalarVariable>
    <ScalarVariable name="J_5p" valueReference="136" description="High-speed pinion 5' inertia" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="0.326009"/>
    </ScalarVariable>
    <ScalarVariable name="J_gen" valueReference="137" description="Generator rotor inertia (NREL WindPACT 1.5 MW)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="56.0"/>
    </ScalarVariable>
    <ScalarVariable name="m_planet" valueReference="138" description="Mass of one planet (orbits on the carrier arm)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="326.005"/>
    </ScalarVariable>
    <ScalarVariable name="k_lss" valueReference="140" description="Low-speed shaft stiffness, rotor to carrier" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0.0" start="2046660000.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_s" valueReference="141" description="Sun-shaft stiffness (the paper's k_s1); ignored when k_s_from_geometry" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0.0" start="1100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_hss" valueReference="142" description="High-speed shaft / coupling stiffness, pinion 5' to generator" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0.0" start="2000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_sp" valueReference="143" description="Sun-planet mesh stiffness, per mesh, along the line of action" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0.0" start="5335290000.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_rp" valueReference="144" description="Ring-planet mesh stiffness, per mesh, along the line of action" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0.0" start="5335290000.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_4" valueReference="145" description="Stage-2 mesh stiffness along the line of action" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0.0" start="4446070000.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_5" valueReference="146" description="Stage-3 mesh stiffness along the line of action" causality="parameter" variability="fixed">
      <Real unit="N/m" min="0.0" start="2845490000.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_rotor_start" valueReference="150" description="Initial rotor speed; every shaft starts at its rigid kinematic speed" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="preload" valueReference="151" description="Start from the quasi-static deflection under the inputs set before initialization ends" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="k_s_from_geometry" valueReference="160" description="Compute the sun-shaft stiffness from G, D, D1, D2, l1, l2 (eq. 2) instead of k_s" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="G" valueReference="161" description="Shear modulus of the sun shaft" causality="parameter" variability="fixed">
      <Real unit="Pa" min="0.0" start="80000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="D" valueReference="162" description="Bore (inner diameter) of the sun shaft" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="D1" valueReference="163" description="Outer diameter of sun-shaft segment 1; must exceed D" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.35"/>
    </ScalarVariable>
    <ScalarVariable name="D2" valueReference="164" description="Outer diameter of sun-shaft segment 2; must exceed D" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="l1" valueReference="165" description="Length of sun-shaft segment 1" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.08"/>
    </ScalarVariable>
    <ScalarVariable name="l2" valueReference="166" description="Length of sun-shaft segment 2" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="i_p" valueReference="200" description="Planetary ratio 1 + z_ring/z_sun, carrier to sun (eq. 10)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1" min="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="i_2" valueReference="201" description="Stage-2 ratio z_4/z_4p (eq. 11)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1" min="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="i_3" valueReference="202" description="Stage-3 ratio z_5/z_5p (eq. 11)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1" min="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="N" valueReference="203" description="Total ratio i_p*i_2*i_3, rotor to generator" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1" min="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_s_effective" valueReference="204" description="Sun-shaft stiffness in use: k_s, or eq. 2 of the geometry when k_s_from_geometry" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N.m/rad" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[1]" valueReference="210" description="Natural frequency 1 (eq. 25): the rigid-body mode, 0" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[2]" valueReference="211" description="Natural frequency 2 (eq. 25); the sun-shaft mode of the two-mass model" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[3]" valueReference="212" description="Natural frequency 3 (eq. 25); 0 for the two-mass model" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[4]" valueReference="213" description="Natural frequency 4 (eq. 25); 0 for the two-mass model" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[5]" valueReference="214" description="Natural frequency 5 (eq. 25); 0 for the two-mass model" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[6]" valueReference="215" description="Natural frequency 6 (eq. 25); 0 for the two-mass model" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[7]" valueReference="216" description="Natural frequency 7 (eq. 25); 0 for the two-mass model" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[8]" valueReference="217" description="Natural frequency 8 (eq. 25); 0 for the two-mass model" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="x[1]" valueReference="300" description="Continuous state 1: rotor angle theta_rotor" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="x[2]" valueReference="301" description="Continuous state 2: deflection d_1 of chain body 2 from its rigid position s_1*theta_rotor (two-mass model: x[2] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad" nominal="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="x[3]" valueReference="302" description="Continuous state 3: deflection d_2 of chain body 3 from its rigid position s_2*theta_rotor (two-mass model: x[2] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad" nominal="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="x[4]" valueReference="303" description="Continuous state 4: deflection d_3 of chain body 4 from its rigid position s_3*theta_rotor (two-mass model: x[2] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad" nominal="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="x[5]" valueReference="304" description="Continuous state 5: deflection d_4 of chain body 5 from its rigid position s_4*theta_rotor (two-mass model: x[2] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad" nominal="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="x[6]" valueReference="305" description="Continuous state 6: deflection d_5 of chain body 6 from its rigid position s_5*theta_rotor (two-mass model: x[2] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad" nominal="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="x[7]" valueReference="306" description="Continuous state 7: deflection d_6 of chain body 7 from its rigid position s_6*theta_rotor (two-mass model: x[2] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad" nominal="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="x[8]" valueReference="307" description="Continuous state 8: deflection d_7 of chain body 8 from its rigid position s_7*theta_rotor (two-mass model: x[2] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad" nominal="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="x[9]" valueReference="308" description="Continuous state 9: rotor speed omega_rotor" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="x[10]" valueReference="309" description="Continuous state 10: deflection rate d_1' of chain body 2 (two-mass model: x[10] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="x[11]" valueReference="310" description="Continuous state 11: deflection rate d_2' of chain body 3 (two-mass model: x[10] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="x[12]" valueReference="311" description="Continuous state 12: deflection rate d_3' of chain body 4 (two-mass model: x[10] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="x[13]" valueReference="312" description="Continuous state 13: deflection rate d_4' of chain body 5 (two-mass model: x[10] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="x[14]" valueReference="313" description="Continuous state 14: deflection rate d_5' of chain body 6 (two-mass model: x[10] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="x[15]" valueReference="314" description="Continuous state 15: deflection rate d_6' of chain body 7 (two-mass model: x[10] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="x[16]" valueReference="315" description="Continuous state 16: deflection rate d_7' of chain body 8 (two-mass model: x[10] only; the others stay 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[1])" valueReference="320" description="Time derivative of x[1]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="62"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[2])" valueReference="321" description="Time derivative of x[2]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="63"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[3])" valueReference="322" description="Time derivative of x[3]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="64"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[4])" valueReference="323" description="Time derivative of x[4]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="65"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[5])" valueReference="324" description="Time derivative of x[5]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="66"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[6])" valueReference="325" description="Time derivative of x[6]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="67"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[7])" valueReference="326" description="Time derivative of x[7]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="68"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[8])" valueReference="327" description="Time derivative of x[8]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="69"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[9])" valueReference="328" description="Time derivative of x[9]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="70"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[10])" valueReference="329" description="Time derivative of x[10]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="71"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[11])" valueReference="330" description="Time derivative of x[11]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="72"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[12])" valueReference="331" description="Time derivative of x[12]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="73"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[13])" valueReference="332" description="Time derivative of x[13]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="74"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[14])" valueReference="333" description="Time derivative of x[14]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="75"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[15])" valueReference="334" description="Time derivative of x[15]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="76"/>
    </ScalarVariable>
    <ScalarVariable name="der(x[16])" valueReference="335" description="Time derivative of x[16]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="77"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="63 64 65 66 67 68 69" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="4" dependencies="1 2" dependenciesKind="fixed fixed"/>
      <Unknown index="5" dependencies="1 2 63 64 65 66 67 68 69" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="6" dependencies="63 64 65 66 67 68 69" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="7" dependencies="1 2 63 64 65 66 67 68 69 71 72 73 74 75 76 77" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="8" dependencies="70" dependenciesKind="fixed"/>
      <Unknown index="9" dependencies="70 71 72 73 74 75 76 77" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed"/>
    </Outputs>
    <Derivatives>
      <Unknown index="78" dependencies="70" dependenciesKind="fixed"/>
      <Unknown index="79" dependencies="71" dependenciesKind="fixed"/>
      <Unknown index="80" dependencies="72" dependenciesKind="fixed"/>
      <Unknown index="81" dependencies="73" dependenciesKind="fixed"/>
      <Unknown index="82" dependencies="74" dependenciesKind="fixed"/>
      <Unknown index="83" dependencies="75" dependenciesKind="fixed"/>
      <Unknown index="84" dependencies="76" dependenciesKind="fixed"/>
      <Unknown index="85" dependencies="77" dependenciesKind="fixed"/>
      <Unknown index="86" dependencies="1 2 63 64 65 66 67 68 69 71 72 73 74 75 76 77" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="87" dependencies="1 2 63 64 65 66 67 68 69 71 72 73 74 75 76 77" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="88" dependencies="1 2 63 64 65 66 67 68 69 71 72 73 74 75 76 77" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="89" dependencies="1 2 63 64 65 66 67 68 69 71 72 73 74 75 76 77" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="90" dependencies="1 2 63 64 65 66 67 68 69 71 72 73 74 75 76 77" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="91" dependencies="1 2 63 64 65 66 67 68 69 71 72 73 74 75 76 77" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="92" dependencies="1 2 63 64 65 66 67 68 69 71 72 73 74 75 76 77" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
      <Unknown index="93" dependencies="1 2 63 64 65 66 67 68 69 71 72 73 74 75 76 77" dependenciesKind="fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed fixed"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
