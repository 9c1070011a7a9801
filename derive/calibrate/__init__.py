"""Identification of the gravity parameters from sensor readings, measurement planning, and the
``derive identify`` command (docs/identify.md)."""
