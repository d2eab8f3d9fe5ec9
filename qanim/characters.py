"""Ready-made skeletons for the chapters and exercises: a 3-link arm and a small humanoid.

Both are z up, facing +x, with the character's left along +y; lengths in metres; limits typed
in degrees (``degrees=True``; rough human ranges, for teaching rather than biomechanics).
"""

from __future__ import annotations

from qanim.joints import Joint
from qanim.skeleton import Skeleton

__all__ = ["arm", "humanoid"]


def arm() -> Skeleton:
    """Shoulder (3 DOF, ZYX limits), elbow (1 DOF about y), wrist (2 DOF), fingertip.

    The shoulder's middle (Y) angle goes from −60° to 170°: past the gimbal lock at 90°, on
    purpose. Chapter 07 needs it (an allowed pose such as ``(0°, 120°, 0°)`` whose
    ``to_euler`` triple is the other representative, so clamping that triple is wrong), and
    chapter 10 checks what it means for IK: at the lock the shoulder's three Euler columns
    span two directions, but the arm's position Jacobian keeps rank 3 (6 parameters for 3
    numbers), and the Euler-parameterised DLS reaches its targets; the stall of chapter 10
    is shown on a shoulder alone with an orientation target.
    """
    return Skeleton.from_tree(
        {
            "name": "shoulder",
            "offset": (0, 0, 1.4),
            "joint": Joint.ball("ZYX", (-90, -60, -80), (90, 170, 80), degrees=True),
            "children": [
                {
                    "name": "elbow",
                    "offset": (0.3, 0, 0),
                    "joint": Joint.hinge("Y", -150, 0, degrees=True),
                    "children": [
                        {
                            "name": "wrist",
                            "offset": (0.25, 0, 0),
                            "joint": Joint.universal("ZY", (-30, -70), (30, 70), degrees=True),
                            "children": [
                                {"name": "fingertip", "offset": (0.1, 0, 0), "joint": Joint.fixed()}
                            ],
                        }
                    ],
                }
            ],
        }
    )


def _limb(side: str, sign: float) -> tuple[dict, dict]:
    """Arm and leg of one side (``sign`` +1 for the left, −1 for the right)."""
    hand = {
        "name": f"{side}_hand",
        "offset": (0, sign * 0.25, 0),
        "joint": Joint.universal("ZY", (-30, -70), (30, 70), degrees=True),
    }
    arm_ = {
        "name": f"{side}_clavicle",
        "offset": (0, sign * 0.05, 0.15),
        "joint": Joint.universal("ZX", (-15, -10), (15, 30), degrees=True),
        "children": [
            {
                "name": f"{side}_upper_arm",
                "offset": (0, sign * 0.15, 0),
                "joint": Joint.cone((0, sign, 0), 110, -80, 80, degrees=True),
                "children": [
                    {
                        "name": f"{side}_forearm",
                        "offset": (0, sign * 0.28, 0),
                        "joint": Joint.hinge("Z", *sorted((0, sign * 150)), degrees=True),
                        "children": [hand],
                    }
                ],
            }
        ],
    }
    foot = {
        "name": f"{side}_foot",
        "offset": (0, 0, -0.42),
        "joint": Joint.universal("YX", (-45, -20), (30, 20), degrees=True),
        "children": [
            {
                "name": f"{side}_toe",
                "offset": (0.14, 0, -0.06),
                "joint": Joint.hinge("Y", -40, 60, degrees=True),
            }
        ],
    }
    leg = {
        "name": f"{side}_thigh",
        "offset": (0, sign * 0.1, -0.05),
        "joint": Joint.cone((0, 0, -1), 100, -40, 40, degrees=True),
        "children": [
            {
                "name": f"{side}_shin",
                "offset": (0, 0, -0.44),
                "joint": Joint.hinge("Y", 0, 150, degrees=True),
                "children": [foot],
            }
        ],
    }
    return arm_, leg


def humanoid() -> Skeleton:
    """21 joints: hips, spine, chest, neck, head, and per side clavicle, upper arm, forearm,
    hand, thigh, shin, foot and toe — each with a joint kind and limits."""
    left_arm, left_leg = _limb("left", 1.0)
    right_arm, right_leg = _limb("right", -1.0)
    chest = {
        "name": "chest",
        "offset": (0, 0, 0.2),
        "joint": Joint.ball("ZYX", (-30, -20, -20), (30, 30, 20), degrees=True),
        "children": [
            {
                "name": "neck",
                "offset": (0, 0, 0.22),
                "joint": Joint.ball("ZYX", (-70, -40, -30), (70, 60, 30), degrees=True),
                "children": [{"name": "head", "offset": (0, 0, 0.1), "joint": Joint.fixed()}],
            },
            left_arm,
            right_arm,
        ],
    }
    return Skeleton.from_tree(
        {
            "name": "hips",
            "offset": (0, 0, 0.95),
            "joint": Joint.ball("ZYX", (-180, -90, -180), (180, 90, 180), degrees=True),
            "children": [
                {
                    "name": "spine",
                    "offset": (0, 0, 0.12),
                    "joint": Joint.ball("ZYX", (-30, -30, -25), (30, 60, 25), degrees=True),
                    "children": [chest],
                },
                left_leg,
                right_leg,
            ],
        }
    )
