<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BpvController" instantiationToken="{4f3602a0-bae0-d304-c49c-2a6083ddb15b}" description="Dual-mode tilt controller of a bio-photovoltaic tube array: sampled PID on the tilt with irradiance-triggered defocusing (hysteresis), anti-windup, slew-rate limit and rigid dead zone" author="BPV FMU project" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="BpvController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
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
    <Category name="logStatusWarning" description="Messages with status fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi3Discard (failed steps)"/>
    <Category name="logStatusError" description="Messages with status fmi3Error (always reported)"/>
    <Category name="logStatusFatal" description="Messages with status fmi3Fatal (always reported)"/>
    <Category name="logAll" description="Every message, including a trace of every call"/>
  </LogCategories>
  <DefaultExperiment startTime="28800" stopTime="64800" stepSize="1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="I_av" valueReference="1" description="Reference-sensor beam irradiance inside the array (the switching signal)" causality="input" variability="continuous" unit="W/m2" start="0"/>
    <Float64 name="beta" valueReference="2" description="Encoder tilt of the array" causality="input" variability="continuous" unit="deg" start="0"/>
    <Float64 name="sun_zenith" valueReference="3" description="Solar zenith angle, the Mode I target" causality="input" variability="continuous" unit="deg" start="0"/>
    <Float64 name="I_dif" valueReference="4" description="Diffuse share of I_av, from the plant's I_dif_av: tilting attenuates only the rest (0: the paper's clear-sky law)" causality="input" variability="continuous" unit="W/m2" min="0" max="10000" start="0"/>
    <Int32 name="strategy" valueReference="100" description="Control law. 1 = dual_mode: track the sun below I_sat, defocus above it (paper 2.3); 2 = tracking: continuous sun tracking (Baseline B); 3 = diffuse_optimal: dual mode on the closed-form optimum of beam plus diffuse light: face beta_opt (flat under overcast), defocus to I_sat toward the horizontal (MODEL.md 8.2)" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="1"/>
    <Float64 name="I_sat" valueReference="101" description="Saturation irradiance: the defocusing setpoint (must be &gt; 0)" causality="parameter" variability="tunable" initial="exact" unit="W/m2" min="1" max="10000" start="450"/>
    <Float64 name="dI_hys" valueReference="102" description="Hysteresis half-band: Mode II above I_sat + dI_hys, Mode I below I_sat - dI_hys" causality="parameter" variability="tunable" initial="exact" unit="W/m2" min="0" max="10000" start="20"/>
    <Float64 name="K_p" valueReference="103" description="Proportional gain" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0" max="1000000" start="1.25"/>
    <Float64 name="K_i" valueReference="104" description="Integral gain" causality="parameter" variability="tunable" initial="exact" unit="1/s2" min="0" max="1000000" start="0.05"/>
    <Float64 name="K_d" valueReference="105" description="Derivative gain (derivative on the measured tilt)" causality="parameter" variability="tunable" initial="exact" unit="1" min="0" max="1000000" start="0.1"/>
    <Float64 name="Ts" valueReference="106" description="Sample period; samples at startTime + k*Ts (at least 1 ms: the work of a step grows with 1/Ts)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="86400" start="1"/>
    <Float64 name="tau_f" valueReference="107" description="Time constant of the first-order filter on I_av (0: no filter)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1000000" start="15"/>
    <Float64 name="omega_max" valueReference="108" description="Slew-rate limit on the commanded tilt rate (must be &gt; 0)" causality="parameter" variability="tunable" initial="exact" unit="deg/s" min="0" max="1000" start="1.4"/>
    <Float64 name="beta_min" valueReference="109" description="Lower clamp on beta_ref: the plant's linkage.beta_min (within -beta_hw)" causality="parameter" variability="fixed" initial="exact" unit="deg" min="-90" max="90" start="-55.636"/>
    <Float64 name="beta_max" valueReference="110" description="Upper clamp on beta_ref: the plant's linkage.beta_max (within beta_hw)" causality="parameter" variability="fixed" initial="exact" unit="deg" min="-90" max="90" start="55.636"/>
    <Float64 name="beta_hw" valueReference="111" description="Rigid dead zone: the command never takes the tilt beyond +-beta_hw (must be &gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="deg" min="0" max="90" start="70"/>
    <Float64 name="deadband" valueReference="112" description="Hold the axis (u_cmd = 0, no integral update) while |beta_ref - beta| &lt; deadband, so the tracker moves in steps (0: the paper's PID)" causality="parameter" variability="tunable" initial="exact" unit="deg" min="0" max="90" start="0"/>
    <Float64 name="u_cmd" valueReference="300" description="Commanded tilt rate, held between samples (0 before the first sample)" causality="output" variability="discrete" initial="calculated" unit="deg/s"/>
    <Int32 name="mode" valueReference="301" description="1 tracking (Mode I), 2 defocusing (Mode II)" causality="output" variability="discrete" initial="calculated" min="1" max="2"/>
    <Float64 name="beta_ref" valueReference="302" description="Target tilt at the last sample (0 before the first sample)" causality="output" variability="discrete" initial="calculated" unit="deg"/>
    <Float64 name="I_filt" valueReference="303" description="Filtered irradiance at the last sample (0 before the first sample)" causality="output" variability="discrete" initial="calculated" unit="W/m2"/>
    <Int32 name="switches" valueReference="304" description="Mode switches so far" causality="output" variability="discrete" initial="calculated" min="0" max="2147483647"/>
    <Float64 name="error" valueReference="305" description="beta_ref - beta at the last sample (0 before the first sample)" causality="output" variability="discrete" initial="calculated" unit="deg"/>
    <Float64 name="I_max" valueReference="306" description="The most light any tilt gives at the last sample (strategy 3; strategies 1, 2: I_filt; 0 before the first sample)" causality="output" variability="discrete" initial="calculated" unit="W/m2"/>
    <Float64 name="beta_opt" valueReference="307" description="The tilt that gives I_max at the last sample (strategy 3; strategies 1, 2: sun_zenith; 0 before the first sample)" causality="output" variability="discrete" initial="calculated" unit="deg"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="300" dependencies=""/>
    <Output valueReference="301" dependencies=""/>
    <Output valueReference="302" dependencies=""/>
    <Output valueReference="303" dependencies=""/>
    <Output valueReference="304" dependencies=""/>
    <Output valueReference="305" dependencies=""/>
    <Output valueReference="306" dependencies=""/>
    <Output valueReference="307" dependencies=""/>
    <InitialUnknown valueReference="300" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112"/>
    <InitialUnknown valueReference="301" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112"/>
    <InitialUnknown valueReference="302" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112"/>
    <InitialUnknown valueReference="303" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112"/>
    <InitialUnknown valueReference="304" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112"/>
    <InitialUnknown valueReference="305" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112"/>
    <InitialUnknown valueReference="306" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112"/>
    <InitialUnknown valueReference="307" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112"/>
  </ModelStructure>
</fmiModelDescription>
