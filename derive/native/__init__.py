"""The generated C library, compiled and loaded for Python (tests, benchmarks). Imports nothing of the
derivation: it only runs the committed generated C."""
