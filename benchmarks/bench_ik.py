"""Inverse kinematics: solve times, iterations and residuals per solver (issue 14).

Run ``python benchmarks/bench_ik.py [count]`` (default 40 random targets per chain). Every
solve aims at 1e-6 m. Rows, per solver (``ccd``, ``dls``, ``dls-euler``, ``fabrik``):

* **random reachable targets** for two chains of :func:`qanim.characters.humanoid`: the left
  arm from the shoulder, ``left_upper_arm → left_forearm → left_hand`` (cone+twist and
  hinge: 4 DOF), and the same from the clavicle (a universal joint more: 6 DOF). Each target
  is the hand's position in a random allowed pose of the chain (:func:`qanim.ik.random_pose`,
  seeded); every solve starts cold from the middle pose (:func:`qanim.ik.middle_pose`);
* **chapter 10's tasks**: the arm reaching the fingertip of ``random_pose(arm, rng=0)`` from
  its middle pose; the humanoid's hand reaching ``(0.25, 0.45, 1.25)``; the free shoulder
  asked for a position and an orientation 10° past gimbal lock (the DLS methods only) —
  each of these three solved 5 times; and the live target — the hand tracing a circle of
  20 targets 3 cm apart, each solve warm started from the last pose, as the interactive
  explorer does (there without its cap of 12 iterations per slider event).

Columns: median wall time and median CPU time of this process (``time.process_time``: less
disturbed than wall time when other processes share the cores), the median and largest
iteration count (over all attempts of a solve), the median residual, how many converged,
and the median and largest number of restarts (``solve``'s default ``restarts``; the lock and
the live target run once, ``restarts=0``, as chapter 10 and its explorer do). Issue 14's
target: ≤ 5 ms median per solver for a reachable target of the humanoid's arm.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from qanim import Quaternion, characters, ik
from qanim.joints import Joint
from qanim.skeleton import Skeleton

Task = tuple[Skeleton, list[Quaternion], str, list[np.ndarray], str | None, dict]


def _row(label: str, method: str, task: Task, warm: bool = False) -> None:
    skeleton, starts, end, targets, root, extra = task
    wall, cpu, iterations, residuals, converged, restarts = [], [], [], [], 0, []
    pose = starts[0]
    for k, target in enumerate(targets):
        start = pose if warm else starts[k % len(starts)]
        begin, begin_cpu = time.perf_counter(), time.process_time()
        result = ik.solve(skeleton, start, end, target, method, root, **extra)
        wall.append(time.perf_counter() - begin)
        cpu.append(time.process_time() - begin_cpu)
        pose = result.rotations
        iterations.append(result.iterations)
        residuals.append(result.residual)
        restarts.append(getattr(result, "restarts", 0))  # 0 before solve had restarts
        converged += result.converged
    print(
        f"  {label:22s} {method:10s} {1e3 * np.median(wall):7.2f} ms  cpu "
        f"{1e3 * np.median(cpu):7.2f} ms   iterations {np.median(iterations):5.1f} "
        f"max {max(iterations):4d}   residual "
        f"{np.median(residuals):8.1e}   converged {converged:2d}/{len(targets)}   restarts "
        f"{np.median(restarts):3.1f} max {max(restarts):2d}"
    )


def _random_tasks(count: int) -> dict[str, Task]:
    body = characters.humanoid()
    start = ik.middle_pose(body)
    tasks = {}
    for root in ("left_upper_arm", "left_clavicle"):
        path = body.chain("left_hand")
        chain = path[path.index(body.index(root)) :]
        rng = np.random.default_rng(0)
        poses = [ik.random_pose(body, rng, start, chain) for _ in range(count)]
        targets = [body.forward_kinematics(p)[1][body.index("left_hand")] for p in poses]
        tasks[f"{root.removeprefix('left_')} (random)"] = (
            body,
            [start],
            "left_hand",
            targets,
            root,
            {},
        )
    return tasks


def _chapter_tasks() -> dict[str, Task]:
    arm, body = characters.arm(), characters.humanoid()
    arm_target = arm.forward_kinematics(ik.random_pose(arm, rng=0))[1][arm.index("fingertip")]
    body_start = ik.middle_pose(body)
    reach = ik.solve(body, body_start, "left_hand", [0.25, 0.45, 1.25], "dls", "left_upper_arm")
    centre = body.forward_kinematics(reach.rotations)[1][body.index("left_hand")]
    angles = np.linspace(0, 2 * np.pi, 21)[1:]
    circle = centre + 0.1 * np.stack([np.cos(angles) - 1, np.sin(angles), 0 * angles], -1)
    ball = Joint.ball("ZYX", (-180, -90, -180), (180, 90, 180), degrees=True)
    free = Skeleton(["shoulder", "hand"], [-1, 0], [[0, 0, 0], [0.5, 0, 0]], [ball, Joint.fixed()])
    goal = Quaternion.from_euler([40, 100, -30], "ZYX", degrees=True)
    return {
        "arm (ch. 10)": (arm, [ik.middle_pose(arm)], "fingertip", [arm_target] * 5, None, {}),
        "humanoid reach": (
            body,
            [body_start],
            "left_hand",
            [np.array([0.25, 0.45, 1.25])] * 5,
            "left_upper_arm",
            {},
        ),
        "lock (orientation)": (
            free,
            [free.rest_pose()],
            "hand",
            [goal.rotate([0.5, 0, 0])] * 5,
            None,
            {"target_rotation": goal, "restarts": 0},
        ),
        "live target (warm)": (
            body,
            [reach.rotations],
            "left_hand",
            list(circle),
            "left_upper_arm",
            {"restarts": 0},
        ),
    }


def main(argv: list[str]) -> None:
    count = int(argv[0]) if argv else 40
    load = os.getloadavg()[0]
    print(f"load average {load:.1f}; {count} random targets per chain, tolerance 1e-6 m")
    for label, task in {**_random_tasks(count), **_chapter_tasks()}.items():
        methods = ("dls", "dls-euler") if "target_rotation" in task[5] else ik.METHODS
        for method in methods:
            _row(label, method, task, warm=label.endswith("(warm)"))
    print("target (issue 14): ≤ 5 ms median per solver for the humanoid arm's random targets")


if __name__ == "__main__":
    main(sys.argv[1:])
