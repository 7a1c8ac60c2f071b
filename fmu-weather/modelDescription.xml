<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BpvWeather" guid="{093e15d1-aade-b28e-fdc8-6dbbd57f3d24}" description="Weather from an NREL TMY3, EnergyPlus EPW or plain CSV file: irradiance, air temperature and wind, linear between the hourly midpoints and periodic over the year (MODEL.md section 11)" author="BPV FMU project" version="0.1.0" generationTool="fmu-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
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
    <ScalarVariable name="file" valueReference="100" description="Weather file: an absolute path, or relative to the FMU's resources folder" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="format" valueReference="101" description="File format. 0 = auto: by extension and content; 1 = tmy3: NREL TMY3 CSV; 2 = epw: EnergyPlus EPW; 3 = csv: plain CSV time,dni,dhi,ghi,t_amb,wind_speed[,wind_dir]" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="site.latitude" valueReference="200" description="Site latitude, north positive (file header; for CSV the default site)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="site.longitude" valueReference="201" description="Site longitude, east positive (file header; for CSV the default site)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="site.utc_offset" valueReference="202" description="Local standard time minus UTC (file header; for CSV the default site)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="h"/>
    </ScalarVariable>
    <ScalarVariable name="site.elevation" valueReference="203" description="Site elevation (file header; for CSV the default site)" causality="calculatedParameter" variability="fixed" initial="calculated">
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
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
