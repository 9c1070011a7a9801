"""Shared fixtures: random in-limit joint vectors per arm, with a fixed seed."""

import numpy as np
import pytest

import derive

ARMS = ("left", "right")


@pytest.fixture(params=ARMS)
def arm(request) -> str:
    return request.param


def random_q(arm: str, n: int, seed: int = 0) -> np.ndarray:
    """n joint vectors drawn uniformly within the joint limits of ``arm`` (rad)."""
    m = derive.load_model(arm)
    return np.random.default_rng(seed).uniform(m.q_min, m.q_max, (n, 4))
