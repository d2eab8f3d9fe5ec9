"""Chapter 07's scene preset: the held shoulder shows the asked and the allowed rotation."""

from __future__ import annotations

import re

import numpy as np

from qanim.joints import Joint
from qanim.viz.constraint_views import HeldShoulder, cone_explorer


def test_held_shoulder_readout_and_explorer():
    joint = Joint.cone([1, 0, 0], 50, -40, 40, degrees=True)
    view = HeldShoulder(joint)
    try:
        before = view.scene.image()
        asked = joint.rotation([30, 70, 60], degrees=True)
        readout = view.show(asked, joint.limit(asked))["numbers"]
        assert "nearest allowed rotation is … from it" in readout.moving
        text = readout.text()  # the nearest, searched once the sliders rest
        swings = [float(s) for s in re.findall(r"swing (−?\d+)°", text)]
        twists = [float(t) for t in re.findall(r"twist (−?\d+)°", text)]
        assert swings == [70, 50] and twists == [60, 40]  # asked, then held at the limits
        clamp, nearest = (float(d) for d in re.findall(r"is (\d+)° from", text))
        assert clamp >= nearest > 0
        assert not np.array_equal(view.scene.image(), before)  # the poses show
        explorer = cone_explorer(lambda **angles: view.show(asked, asked), view)
        assert set(explorer.controls) == {"direction", "swing", "twist"}
    finally:
        view.scene.close()
