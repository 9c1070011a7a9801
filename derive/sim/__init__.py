"""Software in the loop: the arms in MuJoCo (the generated MJCF), held and moved at 1 kHz by the generated C
controller (ade_ctrl_*, compiled into the package), the command `derive sim` (docs/sim.md)."""
