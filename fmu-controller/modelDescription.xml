<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BpvController" guid="{93b632dd-9f90-c1d2-3cf6-94c5a60a2382}" description="Dual-mode tilt controller of a bio-photovoltaic tube array: sampled PID on the tilt with irradiance-triggered defocusing (hysteresis), anti-windup, slew-rate limit and rigid dead zone" author="BPV FMU project" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="BpvController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="W/m2">
      <BaseUnit kg="1" s="-3"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="deg/s">
      <BaseUnit s="-1" rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Mode switches, limits reached, initialisation"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard (failed steps)"/>
    <Category name="logStatusError" description="Messages with status fmi2Error (always reported)"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal (always reported)"/>
    <Category name="logAll" description="Every message, including a trace of every call"/>
  </LogCategories>
  <DefaultExperiment startTime="28800" stopTime="64800" stepSize="1"/>
  <ModelVariables>
    <ScalarVariable name="I_av" valueReference="1" description="Reference-sensor beam irradiance inside the array (the switching signal)" causality="input" variability="continuous">
      <Real unit="W/m2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="beta" valueReference="2" description="Encoder tilt of the array" causality="input" variability="continuous">
      <Real unit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sun_zenith" valueReference="3" description="Solar zenith angle, the Mode I target" causality="input" variability="continuous">
      <Real unit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="I_dif" valueReference="4" description="Diffuse share of I_av, from the plant's I_dif_av: tilting attenuates only the rest (0: the paper's clear-sky law)" causality="input" variability="continuous">
      <Real unit="W/m2" min="0" max="10000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="strategy" valueReference="100" description="Control law. 1 = dual_mode: track the sun below I_sat, defocus above it (paper 2.3); 2 = tracking: continuous sun tracking (Baseline B); 3 = diffuse_optimal: dual mode on the closed-form optimum of beam plus diffuse light: face beta_opt (flat under overcast), defocus to I_sat toward the horizontal (MODEL.md 8.2)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="I_sat" valueReference="101" description="Saturation irradiance: the defocusing setpoint (must be &gt; 0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="W/m2" min="1" max="10000" start="450"/>
    </ScalarVariable>
    <ScalarVariable name="dI_hys" valueReference="102" description="Hysteresis half-band: Mode II above I_sat + dI_hys, Mode I below I_sat - dI_hys" causality="parameter" variability="tunable" initial="exact">
      <Real unit="W/m2" min="0" max="10000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="K_p" valueReference="103" description="Proportional gain" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0" max="1000000" start="1.25"/>
    </ScalarVariable>
    <ScalarVariable name="K_i" valueReference="104" description="Integral gain" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s2" min="0" max="1000000" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="K_d" valueReference="105" description="Derivative gain (derivative on the measured tilt)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0" max="1000000" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="Ts" valueReference="106" description="Sample period; samples at startTime + k*Ts (at least 1 ms: the work of a step grows with 1/Ts)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="86400" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="tau_f" valueReference="107" description="Time constant of the first-order filter on I_av (0: no filter)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1000000" start="15"/>
    </ScalarVariable>
    <ScalarVariable name="omega_max" valueReference="108" description="Slew-rate limit on the commanded tilt rate (must be &gt; 0)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="deg/s" min="0" max="1000" start="1.4"/>
    </ScalarVariable>
    <ScalarVariable name="beta_min" valueReference="109" description="Lower clamp on beta_ref: the plant's linkage.beta_min (within -beta_hw)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="-90" max="90" start="-55.636"/>
    </ScalarVariable>
    <ScalarVariable name="beta_max" valueReference="110" description="Upper clamp on beta_ref: the plant's linkage.beta_max (within beta_hw)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="-90" max="90" start="55.636"/>
    </ScalarVariable>
    <ScalarVariable name="beta_hw" valueReference="111" description="Rigid dead zone: the command never takes the tilt beyond +-beta_hw (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="0" max="90" start="70"/>
    </ScalarVariable>
    <ScalarVariable name="deadband" valueReference="112" description="Hold the axis (u_cmd = 0, no integral update) while |beta_ref - beta| &lt; deadband, so the tracker moves in steps (0: the paper's PID)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="deg" min="0" max="90" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_cmd" valueReference="300" description="Commanded tilt rate, held between samples (0 before the first sample)" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="301" description="1 tracking (Mode I), 2 defocusing (Mode II)" causality="output" variability="discrete" initial="calculated">
      <Integer min="1" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="beta_ref" valueReference="302" description="Target tilt at the last sample (0 before the first sample)" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="I_filt" valueReference="303" description="Filtered irradiance at the last sample (0 before the first sample)" causality="output" variability="discrete" initial="calculated">
      <Real unit="W/m2"/>
    </ScalarVariable>
    <ScalarVariable name="switches" valueReference="304" description="Mode switches so far" causality="output" variability="discrete" initial="calculated">
      <Integer min="0" max="2147483647"/>
    </ScalarVariable>
    <ScalarVariable name="error" valueReference="305" description="beta_ref - beta at the last sample (0 before the first sample)" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="I_max" valueReference="306" description="The most light any tilt gives at the last sample (strategy 3; strategies 1, 2: I_filt; 0 before the first sample)" causality="output" variability="discrete" initial="calculated">
      <Real unit="W/m2"/>
    </ScalarVariable>
    <ScalarVariable name="beta_opt" valueReference="307" description="The tilt that gives I_max at the last sample (strategy 3; strategies 1, 2: sun_zenith; 0 before the first sample)" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="18" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17"/>
      <Unknown index="19" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17"/>
      <Unknown index="20" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17"/>
      <Unknown index="21" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17"/>
      <Unknown index="22" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17"/>
      <Unknown index="23" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17"/>
      <Unknown index="24" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17"/>
      <Unknown index="25" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
