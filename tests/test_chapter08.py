"""The sweeps behind chapter 08's sentences (each test quotes the sentence it checks).

``ANSWERS``: answers to the chapter's checkers, one :class:`tests.checkers.Answer` each, run by
``tests/test_checkers.py``; below the table, the checkers' own tests."""

from __future__ import annotations

import numpy as np
import pytest

from qanim import Quaternion
from qanim.exercises import ch08
from qanim.exercises.ch08 import ARM
from qanim.figures.ch08 import ArmView, ClipPlayer, arm_controls
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer, near


def pose(shoulder, elbow, wrist):
    """The chapter's pose: shoulder ZYX angles, elbow and wrist hinges about y (degrees)."""
    return Quaternion(
        np.array(
            [
                Quaternion.from_euler(shoulder, "ZYX", degrees=True).array,
                Quaternion.from_axis_angle([0, 1, 0], -elbow, degrees=True).array,
                Quaternion.from_axis_angle([0, 1, 0], -wrist, degrees=True).array,
                [1.0, 0, 0, 0],
            ]
        )
    )


def test_elbow_bends_and_shoulder_turns_on_random_poses():
    """Checks "`tests/test_chapter08.py` checks both on 300 random poses: an elbow bend leaves
    shoulder and elbow in place, a shoulder turn keeps every joint's distance from the
    shoulder"."""
    rng = np.random.default_rng(80)

    def reach(p):
        return np.linalg.norm(p - p[0], axis=-1)

    for _ in range(300):
        shoulder, elbow, wrist = rng.uniform(-90, 90, 3), rng.uniform(0, 150), rng.uniform(-70, 70)
        _, before = ARM.forward_kinematics(pose(shoulder, elbow, wrist))
        _, bent = ARM.forward_kinematics(pose(shoulder, elbow + rng.uniform(-60, 60), wrist))
        _, turned = ARM.forward_kinematics(pose(shoulder + rng.uniform(-60, 60, 3), elbow, wrist))
        assert np.abs(bent[:2] - before[:2]).max() < 1e-12
        assert np.abs(reach(turned) - reach(before)).max() < 1e-12


# ---- the checkers: answers a student might write, and the verdict each gets ---------------


def hand_rotation(local):
    return local[0] * local[1] * local[2]  # a Quaternion: accepted as an array-like


def sensor_velocity(local, rate, h=1e-6):  # by central differences
    turn = Quaternion(0, 0, h * rate / 2, 0).exp()
    ahead, behind = local.array.copy(), local.array.copy()
    ahead[1], behind[1] = (local[1] * turn).array, (local[1] * turn.inverse()).array
    arm, s = ch08.ARM, ch08.SENSOR
    sensor = [arm.sensor_position("wrist", s, Quaternion(a)) for a in (ahead, behind)]
    return (sensor[0] - sensor[1]) / (2 * h)


def local_from_world(world):
    return np.array(
        [world[j].array if p < 0 else (world[p].conjugate() * world[j]).array
         for j, p in enumerate(ch08.ARM.parents)]
    )


def _velocity(local, rate, axis_frame, pivot):
    """ω × (s − p_pivot), ω = rate · ŷ turned by joint ``axis_frame``'s world rotation
    (``None``: not turned)."""
    world, positions = ch08.ARM.forward_kinematics(local)
    y = np.array([0.0, 1.0, 0.0])
    omega = rate * (y if axis_frame is None else world[axis_frame].rotate(y))
    sensor = ch08.ARM.sensor_position("wrist", ch08.SENSOR, local)
    return np.cross(omega, sensor - positions[pivot])


def _local_from_world_right(world):
    return np.array(
        [world[j].array if p < 0 else (world[j] * world[p].conjugate()).array
         for j, p in enumerate(ch08.ARM.parents)]
    )


def _sensor_at(local, rate, t):
    """The sensor's world position when the elbow has turned for ``t`` seconds."""
    turned = local.array.copy()
    turned[1] = (local[1] * Quaternion.from_axis_angle([0, 1, 0], rate * t)).array
    return ch08.ARM.sensor_position("wrist", ch08.SENSOR, Quaternion(turned))


def _velocity_by_matrices(local, rate):
    world, positions = ch08.ARM.forward_kinematics(local)
    r = world[1].to_matrix()
    y_hat = np.array([[0, 0, 1], [0, 0, 0], [-1, 0, 0]])  # [ŷ]×
    lever = ch08.ARM.sensor_position("wrist", ch08.SENSOR, local) - positions[1]
    return rate * r @ y_hat @ r.T @ lever


ANSWERS = [
    Answer(ch08.check_hand_rotation, "right (1)", hand_rotation, RIGHT),
    Answer(ch08.check_hand_rotation, "right, as lists",
        lambda *args: np.asarray(hand_rotation(*args)).tolist(),
        RIGHT),
    Answer(ch08.check_hand_rotation, "right, the other sign",
        lambda *args: -np.asarray(hand_rotation(*args)),
        RIGHT),
    Answer(ch08.check_hand_rotation, "near miss in one entry",
        near(hand_rotation, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch08.check_sensor_velocity, "right (1)", sensor_velocity, RIGHT),
    Answer(ch08.check_sensor_velocity, "right, as lists",
        lambda *args: np.asarray(sensor_velocity(*args)).tolist(),
        RIGHT),
    Answer(ch08.check_sensor_velocity, "near miss in one entry",
        near(sensor_velocity, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch08.check_local_from_world, "right (1)", local_from_world, RIGHT),
    Answer(ch08.check_local_from_world, "right, as lists",
        lambda *args: np.asarray(local_from_world(*args)).tolist(),
        RIGHT),
    Answer(ch08.check_local_from_world, "near miss in one entry",
        near(local_from_world, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch08.check_hand_rotation, "local[2] * local[1] * local[0]",
        lambda local: local[2] * local[1] * local[0],
        MISTAKE, "root's rotation"),
    Answer(ch08.check_hand_rotation, "local[2]",
        lambda local: local[2],
        MISTAKE, "wrist's local rotation"),
    Answer(ch08.check_hand_rotation, "local[0] * local[1] * local[2] * local[3]",
        lambda local: local[0] * local[1] * local[2] * local[3],
        MISTAKE, "fingertip"),
    Answer(ch08.check_sensor_velocity, "_velocity(q, r, 1, 0)",
        lambda q, r: _velocity(q, r, 1, 0),
        MISTAKE, "not about the shoulder"),
    Answer(ch08.check_sensor_velocity, "_velocity(q, r, 1, 2)",
        lambda q, r: _velocity(q, r, 1, 2),
        MISTAKE, "lever arm"),
    Answer(ch08.check_sensor_velocity, "_velocity(q, r, 0, 1)",
        lambda q, r: _velocity(q, r, 0, 1),
        MISTAKE, "the elbow's rotation"),
    Answer(ch08.check_sensor_velocity, "_velocity(q, r, None, 1)",
        lambda q, r: _velocity(q, r, None, 1),
        MISTAKE, "into the world"),
    Answer(ch08.check_sensor_velocity, "-_velocity(q, r, 1, 1)",
        lambda q, r: -_velocity(q, r, 1, 1),
        MISTAKE, "ω × r"),
    Answer(ch08.check_local_from_world, "local from world right",
        _local_from_world_right,
        MISTAKE, "wrong order"),
    Answer(ch08.check_local_from_world, "world.array",
        lambda world: world.array,
        MISTAKE, "unchanged"),
    Answer(ch08.check_hand_rotation, "ch08.ARM.forward_kinematics(local)[0][2]",
        lambda local: ch08.ARM.forward_kinematics(local)[0][2],
        RIGHT),
    Answer(ch08.check_hand_rotation, "-(local[0] * local[1] * local[2]).array",
        lambda local: -(local[0] * local[1] * local[2]).array,
        RIGHT),
    Answer(ch08.check_hand_rotation, "right (2)",
        lambda local: Quaternion.from_matrix(
            local[0].to_matrix() @ local[1].to_matrix() @ local[2].to_matrix()),
        RIGHT),
    Answer(ch08.check_hand_rotation, "local[0] * local[1]",
        lambda local: local[0] * local[1],
        MISTAKE, "compose the chain"),
    Answer(ch08.check_hand_rotation, "(local[0] * local[1] * local[2]).inverse()",
        lambda local: (local[0] * local[1] * local[2]).inverse(),
        MISTAKE, "compose the chain"),
    Answer(ch08.check_sensor_velocity, "velocity by matrices", _velocity_by_matrices, RIGHT),
    Answer(ch08.check_sensor_velocity, "right (2)",
        lambda q, r: (_sensor_at(q, r, 1e-5) - _sensor_at(q, r, -1e-5)) / 2e-5,
        RIGHT),
    Answer(ch08.check_sensor_velocity, "right (3)",
        lambda q, r: (_sensor_at(q, r, 1e-4) - _sensor_at(q, r, -1e-4)) / 2e-4,
        RIGHT),
    Answer(ch08.check_sensor_velocity, "right (4)",
        lambda q, r: (_sensor_at(q, r, 1e-7) - _sensor_at(q, r, 0)) / 1e-7,
        RIGHT),
    Answer(ch08.check_sensor_velocity, "which joint is the pivot",
        lambda q, r: (_sensor_at(q, r, 1e-2) - _sensor_at(q, r, 0)) / 1e-2,
        MISTAKE, "which joint is the pivot"),
    Answer(ch08.check_sensor_velocity, "_velocity(q, r / 2, 1, 1)",
        lambda q, r: _velocity(q, r / 2, 1, 1),
        MISTAKE, "half the speed"),
    Answer(ch08.check_local_from_world, "Quaternion(local_from_world(world))",
        lambda world: Quaternion(local_from_world(world)),
        RIGHT),
    Answer(ch08.check_local_from_world, "local_from_world(world) * [[1], [-1], [1], [-1]]",
        lambda world: local_from_world(world) * [[1], [-1], [1], [-1]],
        RIGHT),
    Answer(ch08.check_local_from_world, "solve world[j] (1)",
        lambda world: np.array(
            [world[0].array] + [(world[0].inverse() * world[j]).array for j in range(1, 4)]),
        MISTAKE, "solve world[j]"),
    Answer(ch08.check_local_from_world, "local_from_world(world)[1:]",
        lambda world: local_from_world(world)[1:],
        MISTAKE, "solve world[j]"),
    Answer(ch08.check_local_from_world, "right (2)",
        lambda world: np.array(
            [Quaternion.from_matrix(world[0].to_matrix()).array]
            + [Quaternion.from_matrix(world[j - 1].to_matrix().T @ world[j].to_matrix()).array
            for j in range(1, 4)]),
        RIGHT),
    Answer(ch08.check_local_from_world, "solve world[j] (2)",
        lambda world: np.array(
            [world[0].array] + [(world[j - 1] * world[j]).array for j in range(1, 4)]),
        MISTAKE, "solve world[j]"),
]


def test_a_crash_in_the_answer_is_one_line():
    verdict = ch08.check_local_from_world(lambda world: world[7])
    assert verdict.status == "wrong" and "raised" in verdict.message
    assert "Traceback" not in str(verdict)


def test_the_arm_controls_have_the_names_the_update_function_takes():
    assert list(arm_controls()) == ["swing", "lift", "twist", "elbow", "wrist"]


def test_arm_view_places_the_sensor_apart_from_the_joints():
    view = ArmView([-1, 0, 1], extent=1.0)
    view.show([[0, 0, 0], [0.3, 0, 0], [0.5, 0, 0]], [0.55, 0.02, 0], [0.5, 0, 0])
    assert np.allclose(view.sensor_point.points, [[0.55, 0.02, 0]])
    assert np.allclose(view.tie.points, [[0.5, 0, 0], [0.55, 0.02, 0]])
    assert view.scene.image().mean() > 40


def test_clip_player_shows_the_chosen_frame():
    frames = np.random.default_rng(0).normal(size=(5, 3, 3))
    player = ClipPlayer(frames, [-1, 0, 1], traced=2)
    player.show(0)
    first = player.scene.image()
    player.show(3)
    assert np.abs(player.scene.image().astype(int) - first).sum() > 0
    assert player.slider.max == 4 and player.player.max == 4
    with pytest.raises(ValueError, match="frame from 0 to 4"):
        player.show(5)
