"""The co-simulation engine: the FMPy master, the FMU interface, the executor and the
day-simulation runner."""
