<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BpvWeather" guid="{83c25554-afcf-45d7-92a8-ae2cead37eb8}" description="Weather from an NREL TMY3, EnergyPlus EPW or plain CSV file: irradiance, air temperature and wind, linear between the hourly midpoints and periodic over the year (MODEL.md section 11)" author="BPV FMU project" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="BpvWeather" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Mode switches, limits reached, initialisation"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard (failed steps)"/>
    <Category name="logStatusError" description="Messages with status fmi2Error (always reported)"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal (always reported)"/>
    <Category name="logAll" description="Every message, including a trace of every call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="31536000" stepSize="60"/>
  <ModelVariables>
    <ScalarVariable name="file" valueReference="100" description="Weather file: an absolute path, or relative to the FMU's resources folder (default: the TMY3 file shipped there, so the FMU runs on its defaults)" causality="parameter" variability="fixed" initial="exact">
      <String start="723170TYA.CSV"/>
    </ScalarVariable>
    <ScalarVariable name="format" valueReference="101" description="File format. 0 = auto: by extension and content; 1 = tmy3: NREL TMY3 CSV; 2 = epw: EnergyPlus EPW; 3 = csv: plain CSV time,dni,dhi,ghi,t_amb,wind_speed[,wind_dir]" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="csv.latitude" valueReference="110" description="Site latitude of a plain CSV, which has no header (site.latitude echoes it; TMY3 and EPW take their header's)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="-90" max="90" start="23.5"/>
    </ScalarVariable>
    <ScalarVariable name="csv.longitude" valueReference="111" description="Site longitude, east positive, of a plain CSV (site.longitude echoes it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" min="-180" max="180" start="120"/>
    </ScalarVariable>
    <ScalarVariable name="csv.utc_offset" valueReference="112" description="Local standard time minus UTC of a plain CSV (site.utc_offset echoes it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="h" min="-14" max="14" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="csv.elevation" valueReference="113" description="Site elevation of a plain CSV (site.elevation echoes it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-500" max="9000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="site.latitude" valueReference="200" description="Site latitude, north positive (file header; for CSV the csv.* parameter)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="site.longitude" valueReference="201" description="Site longitude, east positive (file header; for CSV the csv.* parameter)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="site.utc_offset" valueReference="202" description="Local standard time minus UTC (file header; for CSV the csv.* parameter)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="h"/>
    </ScalarVariable>
    <ScalarVariable name="site.elevation" valueReference="203" description="Site elevation (file header; for CSV the csv.* parameter)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="dni" valueReference="300" description="Direct normal irradiance" causality="output" variability="continuous" initial="calculated">
      <Real unit="W/m2"/>
    </ScalarVariable>
    <ScalarVariable name="dhi" valueReference="301" description="Diffuse horizontal irradiance" causality="output" variability="continuous" initial="calculated">
      <Real unit="W/m2"/>
    </ScalarVariable>
    <ScalarVariable name="ghi" valueReference="302" description="Global horizontal irradiance" causality="output" variability="continuous" initial="calculated">
      <Real unit="W/m2"/>
    </ScalarVariable>
    <ScalarVariable name="t_amb" valueReference="303" description="Dry-bulb air temperature" causality="output" variability="continuous" initial="calculated">
      <Real unit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="wind_speed" valueReference="304" description="Wind speed" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_dir" valueReference="305" description="Wind direction, clockwise from north" causality="output" variability="continuous" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies="1 2 3 4 5 6"/>
      <Unknown index="8" dependencies="1 2 3 4 5 6"/>
      <Unknown index="9" dependencies="1 2 3 4 5 6"/>
      <Unknown index="10" dependencies="1 2 3 4 5 6"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
