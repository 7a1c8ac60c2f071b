<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BpvThermal" instantiationToken="{8b2f46fe-c19f-b1c0-795e-94b5dcfec970}" description="Lumped heat balance of a bio-photovoltaic array's culture: absorbed sunlight, McAdams convection, Swinbank sky radiation, optional proportional cooling (RK4 at h), and the cardinal temperature factor f_T for the plant's bio_scale" author="BPV FMU project" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="BpvThermal" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="degC">
      <BaseUnit K="1" offset="273.15"/>
    </Unit>
    <Unit name="W/m2">
      <BaseUnit kg="1" s="-3"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="W/K">
      <BaseUnit kg="1" m="2" s="-3" K="-1"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kJ" factor="0.001"/>
    </Unit>
    <Unit name="J/K">
      <BaseUnit kg="1" m="2" s="-2" K="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="mm">
      <BaseUnit m="1" factor="0.001"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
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
    <Float64 name="I_eff" valueReference="1" description="Effective irradiance on the array, from the plant's I_eff" causality="input" variability="continuous" unit="W/m2" min="0" max="10000" start="0"/>
    <Float64 name="t_amb" valueReference="2" description="Ambient (dry-bulb) air temperature, from the weather FMU" causality="input" variability="continuous" unit="degC" min="-100" max="100" start="25"/>
    <Float64 name="wind_speed" valueReference="3" description="Wind speed, from the weather FMU" causality="input" variability="continuous" unit="m/s" min="0" max="100" start="1"/>
    <Float64 name="T_start" valueReference="100" description="Initial culture temperature, used when start_at_ambient is false" causality="parameter" variability="fixed" initial="exact" unit="degC" min="-100" max="150" start="25"/>
    <Boolean name="start_at_ambient" valueReference="101" description="Start at the input t_amb (at the start time) instead of T_start" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="C" valueReference="102" description="Heat capacity of culture, tubes and manifold" causality="parameter" variability="fixed" initial="exact" unit="J/K" min="1" max="1000000000000" start="1000000"/>
    <Float64 name="absorptance" valueReference="103" description="Solar absorptance of the culture (0 &lt; absorptance &lt;= 1)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" max="1" start="0.8"/>
    <Float64 name="emissivity" valueReference="104" description="Long-wave emissivity of the tube surface (0 &lt; emissivity &lt;= 1)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" max="1" start="0.9"/>
    <Float64 name="F_sky" valueReference="105" description="View factor from the tube surface to the sky" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" max="1" start="0.5"/>
    <Float64 name="area" valueReference="106" description="Aperture area A that receives I_eff (&gt;= 0.01 m2)" causality="parameter" variability="fixed" initial="exact" unit="m2" min="0.01" max="100000" start="8"/>
    <Int32 name="tubes" valueReference="107" description="Number of tubes N (outer surface A_s = N pi D L_tube)" causality="parameter" variability="fixed" initial="exact" min="1" max="1000000" start="77"/>
    <Float64 name="D" valueReference="108" description="Tube outer diameter (&gt;= 1 mm)" causality="parameter" variability="fixed" initial="exact" unit="mm" min="1" max="10000" start="50"/>
    <Float64 name="L_tube" valueReference="109" description="Tube length (&gt;= 0.01 m)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.01" max="10000" start="1.5"/>
    <Float64 name="T_min" valueReference="110" description="Minimum cardinal temperature: f_T = 0 at and below it" causality="parameter" variability="fixed" initial="exact" unit="degC" min="-100" max="150" start="5"/>
    <Float64 name="T_opt" valueReference="111" description="Optimum temperature: f_T = 1 (T_min &lt; T_opt &lt; T_max, T_opt &gt;= (T_min + T_max)/2)" causality="parameter" variability="fixed" initial="exact" unit="degC" min="-100" max="150" start="30"/>
    <Float64 name="T_max" valueReference="112" description="Maximum cardinal temperature: f_T = 0 at and above it" causality="parameter" variability="fixed" initial="exact" unit="degC" min="-100" max="150" start="42"/>
    <Boolean name="cool.enabled" valueReference="120" description="Proportional cooling on" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="cool.T_set" valueReference="121" description="Cooling set point: Q_cool = min(cool.Q_max, max(0, cool.K (T - cool.T_set)))" causality="parameter" variability="fixed" initial="exact" unit="degC" min="-100" max="150" start="32"/>
    <Float64 name="cool.K" valueReference="122" description="Cooling gain" causality="parameter" variability="fixed" initial="exact" unit="W/K" min="0" max="1000000000" start="2000"/>
    <Float64 name="cool.Q_max" valueReference="123" description="Cooling capacity" causality="parameter" variability="fixed" initial="exact" unit="W" min="0" max="1000000000" start="5000"/>
    <Float64 name="cool.COP" valueReference="124" description="Coefficient of performance: P_cool = Q_cool / cool.COP (&gt;= 0.1)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.1" max="100" start="3"/>
    <Float64 name="h" valueReference="130" description="RK4 substep, aligned to startTime + k h (within RK4's stability limit)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.001" max="86400" start="1"/>
    <Float64 name="T" valueReference="300" description="Culture temperature" causality="output" variability="continuous" initial="calculated" unit="degC"/>
    <Float64 name="T_peak" valueReference="301" description="Highest culture temperature so far (at substep ends)" causality="output" variability="continuous" initial="calculated" unit="degC"/>
    <Float64 name="f_T" valueReference="302" description="Cardinal temperature factor f_T(T), for the plant's bio_scale" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="Q_sun" valueReference="310" description="Absorbed sunlight, absorptance * area * I_eff" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="Q_conv" valueReference="311" description="Convection to the air, McAdams h_c = 5.7 + 3.8 wind_speed over A_s" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="Q_rad" valueReference="312" description="Long-wave exchange with the Swinbank sky" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="Q_cool" valueReference="313" description="Heat removed by cooling (0 unless cool.enabled)" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="P_cool" valueReference="314" description="Cooling electricity Q_cool / cool.COP" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Float64 name="E_cool" valueReference="320" description="Cooling electricity since startTime (subtract from the plant's E_net)" causality="output" variability="continuous" initial="calculated" unit="J" displayUnit="kJ"/>
    <Float64 name="t_above_T_max" valueReference="330" description="Time with T &gt;= T_max (culture at risk), counted by substep" causality="output" variability="continuous" initial="calculated" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="300" dependencies=""/>
    <Output valueReference="301" dependencies=""/>
    <Output valueReference="302" dependencies=""/>
    <Output valueReference="310" dependencies="1"/>
    <Output valueReference="311" dependencies="2 3"/>
    <Output valueReference="312" dependencies="2"/>
    <Output valueReference="313" dependencies=""/>
    <Output valueReference="314" dependencies=""/>
    <Output valueReference="320" dependencies=""/>
    <Output valueReference="330" dependencies=""/>
    <InitialUnknown valueReference="300" dependencies="2 100 101 102 103 104 105 106 107 108 109 110 111 112 120 121 122 123 124 130"/>
    <InitialUnknown valueReference="301" dependencies="2 100 101 102 103 104 105 106 107 108 109 110 111 112 120 121 122 123 124 130"/>
    <InitialUnknown valueReference="302" dependencies="2 100 101 102 103 104 105 106 107 108 109 110 111 112 120 121 122 123 124 130"/>
    <InitialUnknown valueReference="310" dependencies="1 100 101 102 103 104 105 106 107 108 109 110 111 112 120 121 122 123 124 130"/>
    <InitialUnknown valueReference="311" dependencies="2 3 100 101 102 103 104 105 106 107 108 109 110 111 112 120 121 122 123 124 130"/>
    <InitialUnknown valueReference="312" dependencies="2 100 101 102 103 104 105 106 107 108 109 110 111 112 120 121 122 123 124 130"/>
    <InitialUnknown valueReference="313" dependencies="2 100 101 102 103 104 105 106 107 108 109 110 111 112 120 121 122 123 124 130"/>
    <InitialUnknown valueReference="314" dependencies="2 100 101 102 103 104 105 106 107 108 109 110 111 112 120 121 122 123 124 130"/>
    <InitialUnknown valueReference="320" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112 120 121 122 123 124 130"/>
    <InitialUnknown valueReference="330" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112 120 121 122 123 124 130"/>
  </ModelStructure>
</fmiModelDescription>
