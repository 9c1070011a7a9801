"""Symbolic derivation (SymPy): symbols, algebra, DH chains, both arms' models (the mirror),
kinematics, gravity and pointing. Imports the model data layer only."""
