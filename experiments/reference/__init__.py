"""The independent NumPy reference model and the FMI cross-check files made from it."""
