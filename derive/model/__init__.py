"""Model data: the model file, its parsing and validation, and the immutable objects every later stage
reads. Imports nothing of the derivation (the right arm is completed by derive.symbolic.arms)."""

from derive.model.parse import ARMS, DATA_FILE, ArmModel, Body, DHRow, FixedFrame, check_arm

__all__ = ["ARMS", "DATA_FILE", "ArmModel", "Body", "DHRow", "FixedFrame", "check_arm"]
