"""Skinning 10 000 vertices × 4 influences per frame (issue 26): LBS and DQS.

Run ``python benchmarks/bench_skinning.py`` from the repository root. The mesh is the
humanoid's (:func:`qanim.skinning.humanoid_mesh`, one tube per bone, about 10 000 vertices)
with 4 influences per vertex (``falloff_weights(..., cutoff=0)``; the 40 tube-end centres lie
on a bone and have fewer: 32, at a joint, follow the two joints whose bones meet there by
half, 8 follow one joint alone; but every vertex fills its 4 slots), in one random
pose. Times in ms: per row the median over 25 rounds of its best of 3 calls, the rows of a
method taking turns in each round (the machine is shared: a burst of load then hits them all):

* ``qanim``: :meth:`SkinnedMesh.lbs_motions` / :meth:`SkinnedMesh.dqs_motions` from the
  joints' motions (and with normals), and the whole frame from local rotations
  (:meth:`SkinnedMesh.lbs` / :meth:`SkinnedMesh.dqs`, forward kinematics included);
* ``straightforward NumPy``: the textbook formulation — gather each influence's 4×4 matrix
  (or dual quaternion), blend with ``einsum``, apply (for DQS: the sign test against the
  first influence, the dual norm, a rotation matrix per vertex and Kavan's translation);
* ``pytransform3d``: DQS with the blend in NumPy and the points moved by
  ``batch_dq_prod_vector``; pytransform3d has no per-vertex matrix blend, so no LBS row.

Targets: LBS ≤ 3 ms, DQS ≤ 6 ms per frame. No assertion on time: the figures are printed
with the machine's load (the machine is shared).

``--explorer``: one drag frame of chapter 11's arm explorer in the kernel (both arms skinned
with normals, two draft renders at 400×300 and their JPEGs, the readout) against one of
chapter 07's cone explorer (600×400), alternating the two over rounds so both see the same
load: the arm explorer's target is the drag speed of the other 3D explorers.
"""

from __future__ import annotations

import argparse
import os
import timeit

import numpy as np

from qanim import Quaternion
from qanim.skinning import SkinnedMesh, arm_mesh, arm_pose, falloff_weights, humanoid_mesh


def round_robin_ms(functions: dict, rounds: int = 25) -> dict[str, float]:
    """Median over ``rounds`` of each function's best of 3 calls, the functions taking turns
    in every round, so that a burst of load on the shared machine hits them all alike."""
    times: dict[str, list[float]] = {name: [] for name in functions}
    for _ in range(rounds):
        for name, function in functions.items():
            times[name].append(1e3 * min(timeit.repeat(function, number=1, repeat=3)))
    return {name: float(np.median(ms)) for name, ms in times.items()}


def mesh() -> SkinnedMesh:
    body = humanoid_mesh(rings=32, segments=16)
    bones, weights = falloff_weights(body.skeleton, body.vertices, cutoff=0.0)
    return SkinnedMesh(body.skeleton, body.vertices, body.faces, bones, weights)


def lbs_numpy(bones, weights, matrices, vertices):
    blended = np.einsum("vk,vkij->vij", weights, matrices[bones])
    return np.einsum("vij,vj->vi", blended[:, :3, :3], vertices) + blended[:, :3, 3]


def dqs_numpy(bones, weights, dq, vertices):
    q = dq[bones]  # (V, K, 8)
    signs = np.where(np.einsum("vki,vi->vk", q[..., :4], q[:, 0, :4]) < 0, -1.0, 1.0)
    b = np.einsum("vk,vki->vi", weights * signs, q)
    n = np.linalg.norm(b[:, :4], axis=1, keepdims=True)
    c0, ce = b[:, :4] / n, b[:, 4:] / n
    w, x, y, z = c0.T
    rot = np.stack(
        [
            1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
            2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
            2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
        ],
        axis=-1,
    ).reshape(-1, 3, 3)  # fmt: skip
    t = 2 * (c0[:, :1] * ce[:, 1:] - ce[:, :1] * c0[:, 1:] + np.cross(c0[:, 1:], ce[:, 1:]))
    return np.einsum("vij,vj->vi", rot, vertices) + t


def dqs_pytransform3d(bones, weights, dq, vertices):
    from pytransform3d.trajectories import batch_dq_prod_vector

    q = dq[bones]
    signs = np.where(np.einsum("vki,vi->vk", q[..., :4], q[:, 0, :4]) < 0, -1.0, 1.0)
    b = np.einsum("vk,vki->vi", weights * signs, q)
    b /= np.linalg.norm(b[:, :4], axis=1, keepdims=True)
    r, d = b[:, :4], b[:, 4:]
    b[:, 4:] = d - np.einsum("vi,vi->v", r, d)[:, None] * r  # r · d = 0, as it requires
    return batch_dq_prod_vector(b, vertices)


def main() -> None:
    body = mesh()
    pose = Quaternion.random(len(body.skeleton), rng=26)
    motions = body.bone_motions(pose)
    matrices, dq = motions.to_matrix(), motions.array
    args = (body.bones, body.weights)
    lbs, dqs = body.lbs_motions(motions), body.dqs_motions(motions)
    assert np.allclose(lbs, lbs_numpy(*args, matrices, body.vertices))
    assert np.allclose(dqs, dqs_numpy(*args, dq, body.vertices))
    rows = {
        "LBS": [
            ("qanim lbs_motions", lambda: body.lbs_motions(motions)),
            ("qanim lbs_motions + normals", lambda: body.lbs_motions(motions, normals=True)),
            ("qanim lbs (with FK)", lambda: body.lbs(pose)),
            ("straightforward NumPy", lambda: lbs_numpy(*args, matrices, body.vertices)),
        ],
        "DQS": [
            ("qanim dqs_motions", lambda: body.dqs_motions(motions)),
            ("qanim dqs_motions + normals", lambda: body.dqs_motions(motions, normals=True)),
            ("qanim dqs (with FK)", lambda: body.dqs(pose)),
            ("straightforward NumPy", lambda: dqs_numpy(*args, dq, body.vertices)),
        ],
    }
    try:
        assert np.allclose(dqs, dqs_pytransform3d(*args, dq, body.vertices))
        rows["DQS"].append(
            ("pytransform3d points", lambda: dqs_pytransform3d(*args, dq, body.vertices))
        )
    except ImportError:
        print("(pytransform3d is not installed: its row is skipped)")
    print(
        f"{len(body.vertices)} vertices × {body.bones.shape[1]} influences, "
        f"{len(body.skeleton)} joints; load average {os.getloadavg()[0]:.1f} on "
        f"{os.cpu_count()} cores"
    )
    for method, entries in rows.items():
        times = round_robin_ms(dict(entries))
        ours = times[entries[0][0]]
        for name, ms in times.items():
            print(f"{method}  {name:30s} {ms:7.2f} ms   {ms / ours:5.2f} × qanim's")


def explorer_frames(rounds: int = 7, frames: int = 10) -> None:
    from qanim.figures.ch07 import HeldShoulder, cone_explorer
    from qanim.figures.ch11 import SkinnedArms, skinning_explorer
    from qanim.joints import Joint
    from qanim.skinning import ring_areas, volume

    arm = arm_mesh()
    arms = SkinnedArms(arm)
    rest_volume, rest_areas = volume(arm.vertices, arm.faces), ring_areas(arm.vertices, arm.rings)

    def show_arms(twist, bend):  # chapter 11's update function
        pose = arm_pose(twist, bend, degrees=True)
        joints = arm.skeleton.forward_kinematics(pose)[1]
        lines = []
        for method, skin in (("lbs", arm.lbs), ("dqs", arm.dqs)):
            points, normals = skin(pose, normals=True)
            arms.show(method, points, normals, joints)
            kept = volume(points, arm.faces) / rest_volume
            thin = (ring_areas(points, arm.rings) / rest_areas).min()
            lines.append(f"{method}: volume {kept:.1%}, narrowest {thin:.1%}")
        return {"numbers": "<br>".join(lines)}

    joint = Joint.cone([1, 0, 0], 50, -40, 40, degrees=True)
    shoulder = HeldShoulder(joint)

    def show_shoulder(direction, swing, twist):  # chapter 07's
        asked = joint.rotation([direction, swing, twist], degrees=True)
        return shoulder.show(asked, joint.limit(asked))

    explorers = {
        "ch11 arms (2 scenes)": (skinning_explorer(show_arms, arms), "twist"),
        "ch07 cone (1 scene)": (cone_explorer(show_shoulder, shoulder), "swing"),
    }
    times: dict[str, list[float]] = {name: [] for name in explorers}
    for _ in range(rounds):
        for name, (explorer, slider) in explorers.items():
            control = explorer.controls[slider]
            for value in np.linspace(10, 120, frames):
                control.value = float(value)
                start = timeit.default_timer()
                explorer.redraw(draft=True)
                times[name].append(1e3 * (timeit.default_timer() - start))
    print(f"explorer drag frames (kernel, draft); load average {os.getloadavg()[0]:.1f}")
    for name, ms in times.items():
        slow = np.percentile(ms, 90)
        print(f"  {name:22s} median {np.median(ms):6.1f} ms, 90th percentile {slow:6.1f} ms")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--explorer", action="store_true", help="also time explorer frames")
    main()
    if parser.parse_args().explorer:
        explorer_frames()
