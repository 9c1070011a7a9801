"""Optimization (CasADi/IPOPT): the CasADi model, position IK, SOLVE, tool pointing and the
workspace bounds. Imports the model, symbolic and numeric layers."""
