"""Emitters: the C library, the URDF, the README/doc blocks, and `generate` (everything `derive all`
writes). Imports every layer below it; only the CLI imports it."""
