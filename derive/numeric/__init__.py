"""The numeric API: NumPy functions compiled from the symbolic expressions, input validation, and
the sensor conversions. Imports the model data and the symbolic derivation."""
