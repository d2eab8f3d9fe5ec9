"""Properties of qanim.keyframes that mutation testing found untested (issue 16).

Each test states a documented property or a hand-computed reference value.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from qanim.keyframes import ValueTrack, ease_in_out, frame_times


def test_frame_times_are_every_frame_at_or_before_the_duration():
    assert_allclose(frame_times(1.0, 4), [0.0, 0.25, 0.5, 0.75, 1.0])
    assert_allclose(frame_times(0.99, 4), [0.0, 0.25, 0.5, 0.75])
    assert_allclose(frame_times(0.1 * 3, 10), [0.0, 0.1, 0.2, 0.3])  # 0.30000000000000004
    with pytest.raises(ValueError, match="fps"):
        frame_times(1.0, 0)


def test_ease_in_out_is_the_smoothstep_of_its_docstring():
    # s(t) = D (3u² − 2u³), u = t / duration: zero slope at both ends, 1.5 × average mid-way
    timing = ease_in_out(2.0, 6.0)
    t = np.linspace(0.0, 2.0, 9)
    u = t / 2.0
    assert_allclose(timing.evaluate(t), 6.0 * (3 * u**2 - 2 * u**3), atol=1e-12)
    assert_allclose(timing.evaluate([0.0, 1.0, 2.0], nu=1), [0.0, 1.5 * 3.0, 0.0], atol=1e-12)
    same = ease_in_out(2.0)
    assert_allclose(same.evaluate(t), 2.0 * (3 * u**2 - 2 * u**3), atol=1e-12)


def test_a_step_track_holds_each_key_until_the_next():
    track = ValueTrack([0.0, 1.0, 3.0], [5.0, 7.0, 2.0], "step")
    got = track.evaluate([-1.0, 0.0, 0.5, 1.0, 2.9, 3.0, 9.0])
    assert_allclose(got, [5.0, 5.0, 5.0, 7.0, 7.0, 2.0, 2.0])
    assert_allclose(track.evaluate([0.5, 2.0], nu=1), [0.0, 0.0])
