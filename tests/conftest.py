"""Shared test set-up: hypothesis profiles and strategies for quaternions."""

from __future__ import annotations

import os

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from qanim import Quaternion

# CI replays the same examples every run (a red CI is then reproducible); locally hypothesis
# explores new examples each time.
settings.register_profile(
    "ci", derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")

finite = st.floats(-1.0, 1.0, allow_nan=False, allow_subnormal=False)


@st.composite
def quaternions(draw: st.DrawFn, unit: bool = False, min_norm: float = 1e-3) -> Quaternion:
    """Quaternions with components in [-1, 1] and norm at least ``min_norm``."""
    a = draw(arrays(np.float64, 4, elements=finite).filter(lambda a: np.linalg.norm(a) >= min_norm))
    return Quaternion(a / np.linalg.norm(a) if unit else a)


def rotations() -> st.SearchStrategy[Quaternion]:
    """Unit quaternions, i.e. rotations."""
    return quaternions(unit=True, min_norm=0.1)


vectors = arrays(np.float64, 3, elements=st.floats(-10.0, 10.0, allow_subnormal=False))
