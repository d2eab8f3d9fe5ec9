"""Euler angles: all 12 orders, intrinsic and extrinsic, gimbal lock and its Jacobian.

An Euler angle is a rotation about one coordinate axis; three of them, concatenated, give
any rotation (chapter 02). ``order`` is three upper-case axis letters:

* 6 **Tait–Bryan** orders use three different axes: XYZ, XZY, YXZ, YZX, ZXY, ZYX;
* 6 **proper Euler** orders repeat the first axis: XYX, XZX, YXY, YZY, ZXZ, ZYZ.

``intrinsic=True`` (rotating axes): each rotation is about an axis of the frame already
turned by the previous ones, and with angles ``(a, b, c)`` in order "XYZ"

    R = R_X(a) R_Y(b) R_Z(c)

``intrinsic=False`` (fixed axes): each rotation is about a world axis, so the product is
reversed, ``R = R_Z(c) R_Y(b) R_X(a)``. Hence **intrinsic XYZ(a, b, c) = extrinsic
ZYX(c, b, a)**, and the same for every order. (scipy writes intrinsic orders in upper case
and extrinsic ones in lower case: ``"XYZ"`` and ``"xyz"``.)

Ranges returned by :func:`from_matrix`: first and third angles in (−π, π]; the middle one in
[−π/2, π/2] for Tait–Bryan orders and [0, π] for proper Euler orders.

Gimbal lock (chapter 03) is the middle angle at ±π/2 (Tait–Bryan) or 0, π (proper Euler):
the first and third axes line up and only their sum (or difference) is determined.
:func:`from_matrix` treats a matrix as locked when ``|cos β|`` (Tait–Bryan) or ``|sin β|``
(proper Euler) is at most :data:`LOCK_TOLERANCE`; it then sets the **third** angle to 0,
puts the whole rotation about the aligned axes into the first, and warns with
:class:`GimbalLockWarning`. The returned angles always reproduce the matrix to about 1e-15
(at most ``2 · LOCK_TOLERANCE = 1e-12`` at a lock).

This module is all of qanim's Euler-angle code and imports only the kernels:
:meth:`qanim.Quaternion.from_euler` and :meth:`qanim.Quaternion.to_euler` are doors to
:func:`to_quaternion_array` and :func:`from_quaternion`.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from qanim import _kernels as kernels
from qanim._validate import as_float_array, as_tolerance, require_nonzero

__all__ = [
    "LOCK_TOLERANCE",
    "ORDERS",
    "PROPER_EULER",
    "TAIT_BRYAN",
    "EulerOrder",
    "GimbalLockWarning",
    "angular_velocity_jacobian",
    "clamp",
    "from_matrix",
    "from_quaternion",
    "is_gimbal_lock",
    "matrix_angles",
    "order_axes",
    "to_matrix",
    "to_quaternion_array",
    "wrap_angle",
]

EulerOrder = Literal[
    "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"
]
TAIT_BRYAN: tuple[EulerOrder, ...] = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
PROPER_EULER: tuple[EulerOrder, ...] = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
ORDERS = TAIT_BRYAN + PROPER_EULER
LOCK_TOLERANCE = 5e-13  # |cos β| or |sin β|; a lock then reproduces R to 2·5e-13 = 1e-12


class GimbalLockWarning(UserWarning):
    """The angles of a matrix at gimbal lock are not unique; the third was set to 0.

    Silence it with ``warnings.simplefilter("ignore", GimbalLockWarning)``.
    """


def order_axes(order: EulerOrder) -> tuple[int, int, int]:
    """Axis indices of a valid Euler order, or a ``ValueError`` naming the 12 valid orders."""
    if not isinstance(order, str) or order not in ORDERS:
        hint = ""
        if isinstance(order, str) and order.upper() in ORDERS:
            hint = " (upper case only: scipy's lower-case extrinsic orders are intrinsic=False)"
        raise ValueError(
            f"unknown Euler order {order!r}{hint}: expected three axis letters with no axis "
            f"repeated twice in a row, one of {', '.join(ORDERS)}"
        )
    return tuple("XYZ".index(letter) for letter in order)


def _parity(i: int, j: int) -> int:
    """+1 if (i, j, remaining axis) is a cyclic permutation of (0, 1, 2), else −1."""
    return 1 if (j - i) % 3 == 1 else -1


def _intrinsic_from_matrix(
    r: np.ndarray, axes: tuple[int, int, int], mirror: bool
) -> tuple[np.ndarray, ...]:
    """Intrinsic angles of ``r`` for axes (i, j, k), third angle 0 at the lock; and the lock.

    Step 1 reads the middle angle ``b`` and the third angle ``c`` off row ``i`` of ``R``
    (well conditioned away from the lock). Step 2 removes ``R_k(c)`` and reads the first
    angle from column ``j`` of ``M = R R_k(c)ᵀ = R_i(a) R_j(b)``, whose entries are
    ``cos a`` and ``± sin a``: so ``a`` absorbs whatever error ``c`` has, and the angles
    reproduce ``R`` even where ``c`` alone is ill-conditioned, next to the lock.

    With ``mirror`` the outer angles returned are ``a + π`` and ``c + π`` (away from the
    lock), computed exactly as ``atan2(−y, −x)`` instead of by adding π after rounding.
    """
    i, j, k = axes
    m = 3 - i - j  # the axis that is neither i nor j
    s = _parity(i, j)
    if i != k:  # Tait–Bryan: R[i, k] = s sin b, row i = (cos b cos c, −s cos b sin c) on (i, j)
        cos_b = np.hypot(r[..., i, i], r[..., i, j])
        b = np.arctan2(s * r[..., i, k], cos_b)
        c_y, c_x = -s * r[..., i, j], r[..., i, i]
        locked = cos_b <= LOCK_TOLERANCE
    else:  # proper Euler: R[i, i] = cos b, row i on (j, m) = (sin b sin c, s sin b cos c)
        sin_b = np.hypot(r[..., i, j], r[..., i, m])
        b = np.arctan2(sin_b, r[..., i, i])
        c_y, c_x = r[..., i, j], s * r[..., i, m]
        locked = sin_b <= LOCK_TOLERANCE
    c = np.where(locked, 0.0, np.arctan2(c_y, c_x))
    # The column R_k(c)ᵀ e_j = cos c e_j − sin c (e_k × e_j), and e_k × e_j = ±e_n:
    n = 3 - k - j
    sign = np.cross(np.eye(3)[k], np.eye(3)[j])[n]
    cos_c, sin_c = np.cos(c), sign * np.sin(c)
    a_y = s * (cos_c * r[..., m, j] - sin_c * r[..., m, n])  # s · (entry (m, j) of M)
    a_x = cos_c * r[..., j, j] - sin_c * r[..., j, n]  # entry (j, j) of M
    a = np.arctan2(a_y, a_x)
    if mirror:
        free = ~locked
        a = np.where(free, np.arctan2(-a_y, -a_x), a)
        c = np.where(free, np.arctan2(-c_y, -c_x), c)
    return a, b, c, locked


def matrix_angles(r: np.ndarray, order: EulerOrder, intrinsic: bool = True) -> np.ndarray:
    """Euler angles ``(..., 3)`` (radians) of float arrays ``r`` ``(..., 3, 3)`` that are
    rotation matrices by construction: :func:`from_matrix` without its check of ``r`` (which
    costs as much again, too much in :mod:`qanim.ik`'s inner loop; chapter 10).

    Ranges and the gimbal-lock rule are those of :func:`from_matrix`; at a lock a
    :class:`GimbalLockWarning` is issued, attributed to the first caller outside qanim.
    """
    axes = order_axes(order)
    proper = axes[0] == axes[2]
    if intrinsic:
        a, b, c, locked = _intrinsic_from_matrix(r, axes, mirror=False)
    else:  # extrinsic "abc"(α, β, γ) of R  ==  −(intrinsic "abc" of Rᵀ)
        # Proper Euler: the middle angle −b' < 0 is brought back into [0, π] with the other
        # representative (π − a', b', π − c'); mirror returns a' + π, c' + π to negate.
        a, b, c, locked = _intrinsic_from_matrix(np.swapaxes(r, -1, -2), axes, mirror=proper)
        a, c = -a, -c
        b = b if proper else -b
    if np.any(locked):
        warnings.warn(
            f"{int(np.sum(locked))} matrix(es) at gimbal lock for order {order!r}: the first and "
            "third axes are aligned, so only their combined angle is defined; the third angle "
            "was set to 0",
            GimbalLockWarning,
            stacklevel=_outside_qanim(),
        )
    angles = np.stack([kernels.wrap_angle(a), b, kernels.wrap_angle(c)], axis=-1)
    return angles + 0.0  # no -0.0 in printouts


_PACKAGE = Path(__file__).resolve().parent


def _outside_qanim() -> int:
    """The ``stacklevel`` of the first caller outside qanim, for a warning raised by the
    caller of this function: the warning names the student's line, whichever door of qanim
    (:func:`from_matrix`, :meth:`qanim.Quaternion.to_euler`, a joint) it came through."""
    frame, level = sys._getframe(2), 2
    while frame is not None and Path(frame.f_code.co_filename).resolve().is_relative_to(_PACKAGE):
        frame, level = frame.f_back, level + 1
    return level


def wrap_angle(angle: ArrayLike) -> np.ndarray:
    """Map any finite angles (radians) into ``(−π, π]``; angles in range are unchanged.

    >>> wrap_angle([10.0, -np.pi])
    array([-2.56637061,  3.14159265])
    """
    return kernels.wrap_angle(as_float_array(angle, "angle"))


def _angles(angles: ArrayLike, degrees: bool) -> np.ndarray:
    a = as_float_array(angles, "Euler angles", (3,))
    return np.deg2rad(a) if degrees else a


def to_quaternion_array(
    angles: ArrayLike, order: EulerOrder, *, intrinsic: bool = True, degrees: bool = False
) -> np.ndarray:
    """Unit quaternions ``(..., 4)`` ``(w, x, y, z)`` of Euler angles ``(..., 3)``, the arrays
    behind :meth:`qanim.Quaternion.from_euler`.

    The product of the three single-axis quaternions ``(cos θ/2, sin θ/2 e_axis)``:
    ``q = q_1 q_2 q_3`` (intrinsic) or ``q_3 q_2 q_1`` (extrinsic).

    >>> to_quaternion_array([90, 0, 0], "ZYX", degrees=True).round(4)
    array([0.7071, 0.    , 0.    , 0.7071])
    """
    order_axes(order)
    a = _angles(angles, degrees)
    if not intrinsic:  # extrinsic "abc"(α, β, γ) = intrinsic "cba"(γ, β, α)
        order, a = order[::-1], a[..., ::-1]
    return kernels.axes_rotation(order, a)


def from_quaternion(
    q: ArrayLike, order: EulerOrder, *, intrinsic: bool = True, degrees: bool = False
) -> np.ndarray:
    """Euler angles ``(..., 3)`` of quaternions ``(..., 4)`` ``(w, x, y, z)``, the arrays
    behind :meth:`qanim.Quaternion.to_euler`; a non-unit ``q`` is read as ``q / |q|``.

    Ranges and the gimbal-lock rule are those of :func:`from_matrix`.
    """
    order_axes(order)
    q = as_float_array(q, "quaternions", (4,))
    require_nonzero(kernels.norm(q), "quaternion", "take the Euler angles of")
    angles = matrix_angles(kernels.blockwise(kernels.to_matrix, q, core=(1,)), order, intrinsic)
    return np.rad2deg(angles) if degrees else angles


def to_matrix(
    angles: ArrayLike, order: EulerOrder, *, intrinsic: bool = True, degrees: bool = False
) -> np.ndarray:
    """Rotation matrices ``(..., 3, 3)`` of Euler angles ``(..., 3)``.

    Intrinsic "XYZ" with angles (a, b, c) is ``R_X(a) @ R_Y(b) @ R_Z(c)``; extrinsic is the
    reversed product ``R_Z(c) @ R_Y(b) @ R_X(a)`` (chapter 02).
    """
    q = to_quaternion_array(angles, order, intrinsic=intrinsic, degrees=degrees)
    return kernels.blockwise(kernels.to_matrix, q, core=(1,))


def from_matrix(
    matrix: ArrayLike, order: EulerOrder, *, intrinsic: bool = True, degrees: bool = False
) -> np.ndarray:
    """Euler angles ``(..., 3)`` of rotation matrices ``(..., 3, 3)``.

    Ranges and the gimbal-lock rule are in the module docstring: at a lock the third angle
    (of ``order`` as given, intrinsic or extrinsic) is 0 and a :class:`GimbalLockWarning` is
    issued. The angles reproduce the matrix: ``to_matrix(from_matrix(R, o), o) ≈ R``.
    Row ``i`` gives the middle and third angles; the first is read off ``R R_k(c)ᵀ`` so that
    it absorbs their error.

    Raises
    ------
    ValueError
        For an unknown order or a matrix that is not a rotation (see
        :meth:`qanim.Quaternion.from_matrix`).
    """
    order_axes(order)
    r = kernels.validate_rotation_matrix(as_float_array(matrix, "matrix", (3, 3)))
    angles = matrix_angles(r, order, intrinsic)
    return np.rad2deg(angles) if degrees else angles


def is_gimbal_lock(
    angles: ArrayLike,
    order: EulerOrder,
    *,
    degrees: bool = False,
    tolerance: float = LOCK_TOLERANCE,
) -> np.ndarray:
    """Whether Euler angles ``(..., 3)`` are at a singularity (gimbal lock).

    Tait–Bryan orders lock at a middle angle of ±90° (``|cos β| ≤ tolerance``), proper Euler
    orders at 0° and 180° (``|sin β| ≤ tolerance``). The same holds intrinsic or extrinsic.
    """
    axes = order_axes(order)
    tolerance = as_tolerance(tolerance, "tolerance")
    middle = _angles(angles, degrees)[..., 1]
    measure = np.abs(np.cos(middle)) if axes[0] != axes[2] else np.abs(np.sin(middle))
    return measure <= tolerance


def angular_velocity_jacobian(
    angles: ArrayLike,
    order: EulerOrder,
    *,
    intrinsic: bool = True,
    frame: Literal["world", "body"] = "world",
    degrees: bool = False,
) -> np.ndarray:
    r"""The 3×3 matrices ``J`` with ``ω = J θ̇``: Euler-angle rates → angular velocity.

    For intrinsic axes (i, j, k), :math:`R = R_i(a) R_j(b) R_k(c)` and

    .. math:: \omega_{world} = \dot a\,e_i + \dot b\,R_i(a)\,e_j + \dot c\,R_i(a) R_j(b)\,e_k,

    so the columns of ``J`` are those three axes; in the body frame ``J_body = Rᵀ J_world``.
    :math:`\det J = \pm\cos b` (Tait–Bryan) or :math:`\pm\sin b` (proper Euler): it vanishes
    at gimbal lock, where two columns are parallel and one direction of ω cannot be reached
    by any angle rates (chapter 03). Rates are per radian even with ``degrees=True``.

    Parameters
    ----------
    frame
        ``"world"`` (fixed axes) or ``"body"`` (the rotated frame).
    """
    if frame not in ("world", "body"):
        raise ValueError(f"frame must be 'world' or 'body', got {frame!r}")
    axes = order_axes(order)
    theta = _angles(angles, degrees)
    if not intrinsic:  # extrinsic "abc"(α, β, γ) = intrinsic "cba"(γ, β, α)
        return angular_velocity_jacobian(theta[..., ::-1], order[::-1], frame=frame)[..., ::-1]
    basis = np.eye(3)
    columns = [np.broadcast_to(basis[axes[0]], theta.shape)]
    for n in (1, 2):  # axis n is carried by the turns before it
        turned = kernels.axes_rotation(order[:n], theta[..., :n])
        columns.append(kernels.rotate(turned, basis[axes[n]]))
    jacobian = np.stack(columns, axis=-1)
    if frame == "body":
        rotation = kernels.to_matrix(kernels.axes_rotation(order, theta))
        jacobian = np.swapaxes(rotation, -1, -2) @ jacobian
    return jacobian


def clamp(angles: ArrayLike, low: ArrayLike, high: ArrayLike) -> np.ndarray:
    """Clamp each Euler angle to its joint limit ``[low, high]`` (chapter 02: easy joint limits).

    ``low`` and ``high`` are per-axis bounds ``(3,)`` (or broadcastable) in the unit of
    ``angles`` (degrees or radians: clamping does not care).
    """
    a = as_float_array(angles, "Euler angles", (3,))
    lo, hi = as_float_array(low, "low"), as_float_array(high, "high")
    if np.any(lo > hi):
        raise ValueError(f"every lower limit must be at most its upper limit, got {lo} and {hi}")
    return np.clip(a, lo, hi)
