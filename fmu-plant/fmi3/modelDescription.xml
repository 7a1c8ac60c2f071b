<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BpvPlant" instantiationToken="{2601f34a-e4fa-63c1-b3e5-ee5496fc646b}" description="Bio-photovoltaic tube array on a tilt tracker: sun position, clear-sky DNI, canyon factor, Steele biology, linkage limits, velocity servo with Stribeck friction (RK4 at mech.h), energy accounting" author="BPV FMU project" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="BpvPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="deg/s">
      <BaseUnit s="-1" rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="W/m2">
      <BaseUnit kg="1" s="-3"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kJ" factor="0.001"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="h">
      <BaseUnit s="1" factor="3600"/>
    </Unit>
    <Unit name="mm">
      <BaseUnit m="1" factor="0.001"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s/deg">
      <BaseUnit kg="1" m="2" s="-1" rad="-1" factor="57.29577951308232"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="J/m2">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="kJ/m2" factor="0.001"/>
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
  <DefaultExperiment startTime="28800" stopTime="64800" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="u_cmd" valueReference="1" description="Commanded tilt rate (velocity-servo set point)" causality="input" variability="continuous" unit="deg/s" min="-1000" max="1000" start="0"/>
    <Float64 name="dni_in" valueReference="2" description="External DNI, used when sky.source = 2 (input); a negative value reads as 0" causality="input" variability="continuous" unit="W/m2" max="10000" start="0"/>
    <Float64 name="tau_ext" valueReference="3" description="External torque on the tilt axis (wind, imbalance)" causality="input" variability="continuous" unit="N.m" min="-1000000" max="1000000" start="0"/>
    <Float64 name="bio_scale" valueReference="4" description="Multiplier on the biological power (from a thermal or electrochemical model)" causality="input" variability="continuous" unit="1" min="0" max="1000" start="1"/>
    <Float64 name="dhi_in" valueReference="5" description="Diffuse horizontal irradiance: isotropic sky, I_dif(tilt) = sky.diffuse_factor dhi_in (1 + cos tilt) / 2 on the aperture and on the sun-facing sensor" causality="input" variability="continuous" unit="W/m2" min="0" max="10000" start="0"/>
    <Float64 name="site.latitude" valueReference="100" description="Latitude, north positive" causality="parameter" variability="fixed" initial="exact" unit="deg" min="-90" max="90" start="23.5"/>
    <Float64 name="site.longitude" valueReference="101" description="Longitude, east positive" causality="parameter" variability="fixed" initial="exact" unit="deg" min="-180" max="180" start="120"/>
    <Float64 name="site.utc_offset" valueReference="102" description="UTC offset of the clock that simulation time counts (s since local midnight)" causality="parameter" variability="fixed" initial="exact" unit="h" min="-14" max="14" start="8"/>
    <Int32 name="site.day_of_year" valueReference="103" description="Day of year at t = 0 (later days follow for runs past midnight)" causality="parameter" variability="fixed" initial="exact" min="1" max="366" start="172"/>
    <Int32 name="sky.source" valueReference="110" description="Where the DNI comes from. 1 = clear_sky: clear-sky Meinel DNI, normalised to sky.I_peak at solar noon; 2 = input: DNI from the dni_in input (measured or TMY data)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="sky.I_peak" valueReference="111" description="DNI at solar noon; &lt;= 0 selects raw Meinel (sky.I_sc times transmittance)" causality="parameter" variability="fixed" initial="exact" unit="W/m2" max="10000" start="1000"/>
    <Float64 name="sky.I_sc" valueReference="112" description="Solar constant for raw Meinel (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="W/m2" min="0" max="10000" start="1353"/>
    <Float64 name="sky.diffuse_factor" valueReference="113" description="Share of the isotropic sky the tubes see between their neighbours (calibration)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" max="10" start="1"/>
    <Float64 name="array.D" valueReference="120" description="Tube outer diameter (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="mm" min="0" max="1000000" start="50"/>
    <Float64 name="array.P" valueReference="121" description="Tube centre-to-centre pitch (must exceed array.D)" causality="parameter" variability="fixed" initial="exact" unit="mm" min="0" max="1000000" start="69"/>
    <Float64 name="array.area" valueReference="122" description="Aperture area A (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0" max="1000000" start="8"/>
    <Float64 name="array.glass_transmittance" valueReference="123" description="Glass transmittance on I_eff, beam and diffuse (not on the sensor); 1: none" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" max="1" start="1"/>
    <Float64 name="linkage.L" valueReference="130" description="Link length (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="mm" min="0" max="1000000" start="300"/>
    <Float64 name="linkage.stroke" valueReference="131" description="Actuator stroke each way (0 &lt; stroke &lt;= 2 linkage.L)" causality="parameter" variability="fixed" initial="exact" unit="mm" min="0" max="1000000" start="280"/>
    <Float64 name="linkage.e" valueReference="132" description="Eccentricity (stroke + |e| &lt;= 2 linkage.L)" causality="parameter" variability="fixed" initial="exact" unit="mm" min="-1000000" max="1000000" start="0"/>
    <Float64 name="linkage.beta_offset" valueReference="133" description="Mounting angle added to the linkage tilt" causality="parameter" variability="fixed" initial="exact" unit="deg" min="-90" max="90" start="0"/>
    <Float64 name="linkage.beta_hw" valueReference="134" description="Rigid hardware tilt limit (0 &lt; beta_hw &lt;= 90)" causality="parameter" variability="fixed" initial="exact" unit="deg" min="0" max="90" start="70"/>
    <Int32 name="mount.type" valueReference="140" description="Tracker or fixed plane (Baseline A). 1 = tracker: tilt tracker on the linkage, azimuth following the sun; 2 = fixed: fixed plane (Baseline A): no dynamics, no actuator losses" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="mount.fixed_tilt" valueReference="141" description="Tilt of the fixed plane (mount.type = 2, fixed)" causality="parameter" variability="fixed" initial="exact" unit="deg" min="0" max="90" start="23.5"/>
    <Float64 name="mount.fixed_azimuth" valueReference="142" description="Facing of the fixed plane, clockwise from north (180 = south)" causality="parameter" variability="fixed" initial="exact" unit="deg" min="0" max="360" start="180"/>
    <Float64 name="bio.I_sat" valueReference="150" description="Saturation irradiance of the Steele response (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="W/m2" min="1" max="10000" start="450"/>
    <Float64 name="bio.P_max" valueReference="151" description="Peak areal electrical power density of the biofilm" causality="parameter" variability="fixed" initial="exact" unit="W/m2" min="0" max="10000" start="7.7"/>
    <Float64 name="bio.exposure_band" valueReference="152" description="Band above bio.I_sat for t_over_band (the paper's +-20 W/m2 regulation band)" causality="parameter" variability="fixed" initial="exact" unit="W/m2" min="0" max="10000" start="20"/>
    <Float64 name="bio.eta_ext" valueReference="153" description="Electrode extraction efficiency on P_bio (the paper's text: 0.82; 1: none)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" max="1" start="1"/>
    <Float64 name="mech.J" valueReference="160" description="Inertia of the tilting array (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" max="1000000000" start="770"/>
    <Float64 name="mech.K_v" valueReference="161" description="Velocity-servo stiffness, tau_drive = K_v (u_cmd - omega) (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/deg" min="0" max="1000000000" start="100"/>
    <Float64 name="mech.tau_s" valueReference="162" description="Static (break-away) friction torque (&gt;= mech.tau_c)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0" max="1000000000" start="65"/>
    <Float64 name="mech.tau_c" valueReference="163" description="Coulomb friction torque" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0" max="1000000000" start="40"/>
    <Float64 name="mech.omega_s" valueReference="164" description="Stribeck velocity (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="deg/s" min="0.000001" max="1000" start="0.1"/>
    <Float64 name="mech.b" valueReference="165" description="Viscous friction coefficient" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/deg" min="0" max="1000000000" start="5"/>
    <Float64 name="mech.eta_drive" valueReference="166" description="Drive-chain efficiency (0 &lt; eta &lt;= 1)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" max="1" start="0.6"/>
    <Float64 name="mech.P_standby" valueReference="167" description="Standby power of the tracker electronics (tracker only)" causality="parameter" variability="fixed" initial="exact" unit="W" min="0" max="1000000" start="3.5"/>
    <Float64 name="mech.h" valueReference="168" description="RK4 substep, aligned to startTime + k h (&gt; 0, within RK4's stability limit)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0001" start="0.1"/>
    <Boolean name="mech.start_aligned" valueReference="169" description="Start with the tilt aligned to the sun (clamped to the limits), else mech.beta_start" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="mech.beta_start" valueReference="170" description="Start tilt when mech.start_aligned = false (within the linkage limits)" causality="parameter" variability="fixed" initial="exact" unit="deg" min="-90" max="90" start="0"/>
    <Int32 name="mech.stiction" valueReference="171" description="Stick-slip rule of the tilt axis. 1 = capture: end-of-substep capture, the first version (ill-conditioned exposure and duty cycle); 2 = event_located: stops located inside the substep by bisection, at most 4 pieces per substep" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="2"/>
    <Int32 name="mech.standby_mode" valueReference="172" description="When the tracker electronics draw mech.P_standby. 1 = whole_run: the whole run (the paper); 2 = sun_up: only while the sun is above the horizon (electronics that sleep at night); 3 = sleep_when_idle: mech.P_standby while awake, mech.P_sleep once the axis has been idle (u_cmd = 0, omega = 0) for mech.sleep_delay" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="1"/>
    <Float64 name="mech.P_sleep" valueReference="173" description="Draw of the tracker electronics while asleep (mech.standby_mode = 3)" causality="parameter" variability="fixed" initial="exact" unit="W" min="0" max="1000000" start="0.35"/>
    <Float64 name="mech.sleep_delay" valueReference="174" description="Idle time after the last command or motion before the electronics sleep (mech.standby_mode = 3)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1000000000" start="300"/>
    <Float64 name="sensor.noise_sigma" valueReference="180" description="Standard deviation of the Gaussian noise on I_av (0: none)" causality="parameter" variability="fixed" initial="exact" unit="W/m2" min="0" max="10000" start="0"/>
    <Int32 name="sensor.noise_seed" valueReference="181" description="Seed of the counter-based noise generator" causality="parameter" variability="fixed" initial="exact" start="7"/>
    <Float64 name="sensor.noise_start" valueReference="182" description="Start of the noise window" causality="parameter" variability="fixed" initial="exact" unit="s" start="43200"/>
    <Float64 name="sensor.noise_stop" valueReference="183" description="End of the noise window (exclusive, &gt;= sensor.noise_start)" causality="parameter" variability="fixed" initial="exact" unit="s" start="45000"/>
    <Float64 name="sensor.noise_period" valueReference="184" description="Hold period of a noise draw (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0001" max="86400" start="1"/>
    <Float64 name="linkage.beta_min" valueReference="200" description="Lower tilt limit g(-stroke), clamped to -beta_hw" causality="calculatedParameter" variability="fixed" initial="calculated" unit="deg"/>
    <Float64 name="linkage.beta_max" valueReference="201" description="Upper tilt limit g(+stroke), clamped to +beta_hw" causality="calculatedParameter" variability="fixed" initial="calculated" unit="deg"/>
    <Float64 name="beta" valueReference="300" description="Tilt (encoder)" causality="output" variability="continuous" initial="calculated" unit="deg"/>
    <Float64 name="omega" valueReference="301" description="Tilt rate" causality="output" variability="continuous" initial="calculated" unit="deg/s"/>
    <Float64 name="s_actuator" valueReference="302" description="Actuator displacement for the current tilt (inverse of the linkage)" causality="output" variability="continuous" initial="calculated" unit="mm"/>
    <Boolean name="at_limit" valueReference="303" description="The tracker sits on a linkage limit" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="sun_zenith" valueReference="310" description="Solar zenith angle" causality="output" variability="continuous" initial="calculated" unit="deg"/>
    <Float64 name="sun_azimuth" valueReference="311" description="Solar azimuth, clockwise from north" causality="output" variability="continuous" initial="calculated" unit="deg"/>
    <Float64 name="sun_altitude" valueReference="312" description="Solar altitude (negative at night)" causality="output" variability="continuous" initial="calculated" unit="deg"/>
    <Float64 name="dni" valueReference="320" description="Direct normal irradiance" causality="output" variability="continuous" initial="calculated" unit="W/m2"/>
    <Float64 name="xi" valueReference="321" description="Canyon-effect factor of the tube array" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="I_av" valueReference="322" description="Reference-sensor irradiance xi DNI + I_dif_av plus sensor noise (the switching signal)" causality="output" variability="continuous" initial="calculated" unit="W/m2"/>
    <Float64 name="I_eff" valueReference="323" description="Effective irradiance on the array" causality="output" variability="continuous" initial="calculated" unit="W/m2"/>
    <Float64 name="f_bio" valueReference="324" description="Steele response f_bio(I_eff)" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="I_dif_av" valueReference="325" description="Diffuse irradiance on the sun-facing sensor, I_dif(theta_z) (to the controller's I_dif)" causality="output" variability="continuous" initial="calculated" unit="W/m2"/>
    <Float64 name="P_bio" valueReference="330" description="Biological electrical power" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="P_drive" valueReference="331" description="Drive electrical power" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="P_standby" valueReference="332" description="Standby power (tracker only)" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="P_net" valueReference="333" description="P_bio - P_drive - P_standby" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="E_bio" valueReference="340" description="Biological energy since startTime" causality="output" variability="continuous" initial="calculated" unit="J" displayUnit="kJ"/>
    <Float64 name="E_drive" valueReference="341" description="Drive energy since startTime" causality="output" variability="continuous" initial="calculated" unit="J" displayUnit="kJ"/>
    <Float64 name="E_standby" valueReference="342" description="Standby energy since startTime" causality="output" variability="continuous" initial="calculated" unit="J" displayUnit="kJ"/>
    <Float64 name="E_net" valueReference="343" description="E_bio - E_drive - E_standby" causality="output" variability="continuous" initial="calculated" unit="J" displayUnit="kJ"/>
    <Float64 name="t_over" valueReference="350" description="Time with I_eff &gt; bio.I_sat at substep starts (a knife-edge count in Mode II, where the controller holds I_eff at I_sat: judge exposure by H_over and t_over_band)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="t_moving" valueReference="351" description="Time the tilt axis slipped (the slipping pieces of the substeps)" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="t_over_band" valueReference="352" description="Time with I_eff &gt; bio.I_sat + bio.exposure_band at substep starts" causality="output" variability="continuous" initial="calculated" unit="s"/>
    <Float64 name="H_over" valueReference="353" description="Exposure dose above saturation, the integral of max(0, I_eff - bio.I_sat)" causality="output" variability="continuous" initial="calculated" unit="J/m2" displayUnit="kJ/m2"/>
    <Float64 name="t_awake" valueReference="354" description="Time the tracker electronics drew mech.P_standby (standby_mode 1: the whole run; 2: sun-up time; 3: time awake; fixed mount: 0)" causality="output" variability="continuous" initial="calculated" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="300" dependencies=""/>
    <Output valueReference="301" dependencies=""/>
    <Output valueReference="302" dependencies=""/>
    <Output valueReference="303" dependencies=""/>
    <Output valueReference="310" dependencies=""/>
    <Output valueReference="311" dependencies=""/>
    <Output valueReference="312" dependencies=""/>
    <Output valueReference="320" dependencies=""/>
    <Output valueReference="321" dependencies=""/>
    <Output valueReference="322" dependencies=""/>
    <Output valueReference="323" dependencies=""/>
    <Output valueReference="324" dependencies=""/>
    <Output valueReference="325" dependencies=""/>
    <Output valueReference="330" dependencies=""/>
    <Output valueReference="331" dependencies=""/>
    <Output valueReference="332" dependencies=""/>
    <Output valueReference="333" dependencies=""/>
    <Output valueReference="340" dependencies=""/>
    <Output valueReference="341" dependencies=""/>
    <Output valueReference="342" dependencies=""/>
    <Output valueReference="343" dependencies=""/>
    <Output valueReference="350" dependencies=""/>
    <Output valueReference="351" dependencies=""/>
    <Output valueReference="352" dependencies=""/>
    <Output valueReference="353" dependencies=""/>
    <Output valueReference="354" dependencies=""/>
    <InitialUnknown valueReference="200" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="201" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="300" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="301" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="302" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="303" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="310" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="311" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="312" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="320" dependencies="2 100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="321" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="322" dependencies="2 5 100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="323" dependencies="2 5 100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="324" dependencies="2 5 100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="325" dependencies="5 100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="330" dependencies="2 4 5 100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="331" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="332" dependencies="1 100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="333" dependencies="1 2 4 5 100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="340" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="341" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="342" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="343" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="350" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="351" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="352" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="353" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
    <InitialUnknown valueReference="354" dependencies="100 101 102 103 110 111 112 113 120 121 122 123 130 131 132 133 134 140 141 142 150 151 152 153 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 180 181 182 183 184"/>
  </ModelStructure>
</fmiModelDescription>
