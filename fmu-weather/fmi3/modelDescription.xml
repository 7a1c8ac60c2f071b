<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BpvWeather" instantiationToken="{a426968e-fc24-840d-6754-517ad931ba77}" description="Weather from an NREL TMY3, EnergyPlus EPW or plain CSV file: irradiance, air temperature and wind, linear between the hourly midpoints and periodic over the year (MODEL.md section 11)" author="BPV FMU project" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="BpvWeather" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="h">
      <BaseUnit s="1" factor="3600"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="W/m2">
      <BaseUnit kg="1" s="-3"/>
    </Unit>
    <Unit name="degC">
      <BaseUnit K="1" offset="273.15"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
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
  <DefaultExperiment startTime="0" stopTime="31536000" stepSize="60"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <String name="file" valueReference="100" description="Weather file: an absolute path, or relative to the FMU's resources folder (default: the TMY3 file shipped there, so the FMU runs on its defaults)" causality="parameter" variability="fixed" initial="exact">
      <Start value="723170TYA.CSV"/>
    </String>
    <Int32 name="format" valueReference="101" description="File format. 0 = auto: by extension and content; 1 = tmy3: NREL TMY3 CSV; 2 = epw: EnergyPlus EPW; 3 = csv: plain CSV time,dni,dhi,ghi,t_amb,wind_speed[,wind_dir]" causality="parameter" variability="fixed" initial="exact" min="0" max="3" start="0"/>
    <Float64 name="csv.latitude" valueReference="110" description="Site latitude of a plain CSV, which has no header (site.latitude echoes it; TMY3 and EPW take their header's)" causality="parameter" variability="fixed" initial="exact" unit="deg" min="-90" max="90" start="23.5"/>
    <Float64 name="csv.longitude" valueReference="111" description="Site longitude, east positive, of a plain CSV (site.longitude echoes it)" causality="parameter" variability="fixed" initial="exact" unit="deg" min="-180" max="180" start="120"/>
    <Float64 name="csv.utc_offset" valueReference="112" description="Local standard time minus UTC of a plain CSV (site.utc_offset echoes it)" causality="parameter" variability="fixed" initial="exact" unit="h" min="-14" max="14" start="8"/>
    <Float64 name="csv.elevation" valueReference="113" description="Site elevation of a plain CSV (site.elevation echoes it)" causality="parameter" variability="fixed" initial="exact" unit="m" min="-500" max="9000" start="0"/>
    <Float64 name="site.latitude" valueReference="200" description="Site latitude, north positive (file header; for CSV the csv.* parameter)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="deg"/>
    <Float64 name="site.longitude" valueReference="201" description="Site longitude, east positive (file header; for CSV the csv.* parameter)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="deg"/>
    <Float64 name="site.utc_offset" valueReference="202" description="Local standard time minus UTC (file header; for CSV the csv.* parameter)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="h"/>
    <Float64 name="site.elevation" valueReference="203" description="Site elevation (file header; for CSV the csv.* parameter)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="dni" valueReference="300" description="Direct normal irradiance" causality="output" variability="continuous" initial="calculated" unit="W/m2"/>
    <Float64 name="dhi" valueReference="301" description="Diffuse horizontal irradiance" causality="output" variability="continuous" initial="calculated" unit="W/m2"/>
    <Float64 name="ghi" valueReference="302" description="Global horizontal irradiance" causality="output" variability="continuous" initial="calculated" unit="W/m2"/>
    <Float64 name="t_amb" valueReference="303" description="Dry-bulb air temperature" causality="output" variability="continuous" initial="calculated" unit="degC"/>
    <Float64 name="wind_speed" valueReference="304" description="Wind speed" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="wind_dir" valueReference="305" description="Wind direction, clockwise from north" causality="output" variability="continuous" initial="calculated" unit="deg"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="300" dependencies=""/>
    <Output valueReference="301" dependencies=""/>
    <Output valueReference="302" dependencies=""/>
    <Output valueReference="303" dependencies=""/>
    <Output valueReference="304" dependencies=""/>
    <Output valueReference="305" dependencies=""/>
    <InitialUnknown valueReference="200" dependencies="100 101 110 111 112 113"/>
    <InitialUnknown valueReference="201" dependencies="100 101 110 111 112 113"/>
    <InitialUnknown valueReference="202" dependencies="100 101 110 111 112 113"/>
    <InitialUnknown valueReference="203" dependencies="100 101 110 111 112 113"/>
    <InitialUnknown valueReference="300" dependencies="100 101 110 111 112 113"/>
    <InitialUnknown valueReference="301" dependencies="100 101 110 111 112 113"/>
    <InitialUnknown valueReference="302" dependencies="100 101 110 111 112 113"/>
    <InitialUnknown valueReference="303" dependencies="100 101 110 111 112 113"/>
    <InitialUnknown valueReference="304" dependencies="100 101 110 111 112 113"/>
    <InitialUnknown valueReference="305" dependencies="100 101 110 111 112 113"/>
  </ModelStructure>
</fmiModelDescription>
