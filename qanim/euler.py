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
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike

from qanim._validate import as_float_array
from qanim.quaternion import Quaternion, validate_rotation_matrix

__all__ = [
    "LOCK_TOLERANCE",
    "ORDERS",
    "GimbalLockWarning",
    "angular_velocity_jacobian",
    "clamp",
    "from_matrix",
    "is_gimbal_lock",
    "to_matrix",
    "wrap_angle",
]

TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
PROPER_EULER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
ORDERS = TAIT_BRYAN + PROPER_EULER
LOCK_TOLERANCE = 5e-13  # |cos β| or |sin β|; a lock then reproduces R to 2·5e-13 = 1e-12


class GimbalLockWarning(UserWarning):
    """The angles of a matrix at gimbal lock are not unique; the third was set to 0.

    Silence it with ``warnings.simplefilter("ignore", qanim.euler.GimbalLockWarning)``.
    """


def _check_order(order: str) -> tuple[int, int, int]:
    """Axis indices of a valid order, or a ``ValueError`` that says what orders look like."""
    if not isinstance(order, str) or order not in ORDERS:
        hint = ""
        if isinstance(order, str) and order.upper() in ORDERS:
            hint = " (upper case only: scipy's lower-case extrinsic orders are intrinsic=False)"
        raise ValueError(
            f"unknown Euler order {order!r}{hint}: expected three axis letters with no axis "
            f"repeated twice in a row, one of {', '.join(ORDERS)}"
        )
    return tuple("XYZ".index(letter) for letter in order)


def _angles(angles: ArrayLike, degrees: bool) -> np.ndarray:
    a = as_float_array(angles, "Euler angles", (3,))
    return np.deg2rad(a) if degrees else a


def to_quaternion(
    angles: ArrayLike, order: str, *, intrinsic: bool = True, degrees: bool = False
) -> Quaternion:
    """Unit quaternions ``(...)`` of Euler angles ``(..., 3)`` (see the module docstring).

    The product of the three single-axis quaternions ``(cos θ/2, sin θ/2 e_axis)``:
    ``q = q_1 q_2 q_3`` (intrinsic) or ``q_3 q_2 q_1`` (extrinsic).
    """
    axes = _check_order(order)
    half = 0.5 * _angles(angles, degrees)
    parts = []
    for n, axis in enumerate(axes):
        q = np.zeros(half.shape[:-1] + (4,))
        q[..., 0] = np.cos(half[..., n])
        q[..., 1 + axis] = np.sin(half[..., n])
        parts.append(Quaternion._wrap(q))
    first, second, third = parts if intrinsic else parts[::-1]
    return first * second * third


def to_matrix(
    angles: ArrayLike, order: str, *, intrinsic: bool = True, degrees: bool = False
) -> np.ndarray:
    """Rotation matrices ``(..., 3, 3)`` of Euler angles ``(..., 3)``.

    Intrinsic "XYZ" with angles (a, b, c) is ``R_X(a) @ R_Y(b) @ R_Z(c)``; extrinsic is the
    reversed product ``R_Z(c) @ R_Y(b) @ R_X(a)`` (chapter 02).
    """
    return to_quaternion(angles, order, intrinsic=intrinsic, degrees=degrees).to_matrix()


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Map angles in [−2π, 2π] into (−π, π]."""
    angle = np.where(angle > np.pi, angle - 2 * np.pi, angle)
    return np.where(angle <= -np.pi, angle + 2 * np.pi, angle)


def _parity(i: int, j: int) -> int:
    """+1 if (i, j, remaining axis) is a cyclic permutation of (0, 1, 2), else −1."""
    return 1 if (j - i) % 3 == 1 else -1


def _intrinsic_from_matrix(r: np.ndarray, axes: tuple[int, int, int]) -> tuple[np.ndarray, ...]:
    """Intrinsic angles of ``r`` for axes (i, j, k), third angle 0 at the lock; and the lock.

    Step 1 reads the middle angle ``b`` and the third angle ``c`` off row ``i`` of ``R``
    (well conditioned away from the lock). Step 2 removes ``R_k(c)`` and reads the first
    angle from column ``j`` of ``M = R R_k(c)ᵀ = R_i(a) R_j(b)``, whose entries are
    ``cos a`` and ``± sin a``: so ``a`` absorbs whatever error ``c`` has, and the angles
    reproduce ``R`` even where ``c`` alone is ill-conditioned, next to the lock.
    """
    i, j, k = axes
    m = 3 - i - j  # the axis that is neither i nor j
    s = _parity(i, j)
    if i != k:  # Tait–Bryan: R[i, k] = s sin b, row i = (cos b cos c, −s cos b sin c) on (i, j)
        cos_b = np.hypot(r[..., i, i], r[..., i, j])
        b = np.arctan2(s * r[..., i, k], cos_b)
        c = np.arctan2(-s * r[..., i, j], r[..., i, i])
        locked = cos_b <= LOCK_TOLERANCE
    else:  # proper Euler: R[i, i] = cos b, row i on (j, m) = (sin b sin c, s sin b cos c)
        sin_b = np.hypot(r[..., i, j], r[..., i, m])
        b = np.arctan2(sin_b, r[..., i, i])
        c = np.arctan2(r[..., i, j], s * r[..., i, m])
        locked = sin_b <= LOCK_TOLERANCE
    c = np.where(locked, 0.0, c)
    column = Quaternion.from_axis_angle(np.eye(3)[k], -c).rotate(np.eye(3)[j])  # R_k(c)ᵀ e_j
    m_mj = np.einsum("...l,...l->...", r[..., m, :], column)  # entries (m, j) and (j, j) of M
    m_jj = np.einsum("...l,...l->...", r[..., j, :], column)
    a = np.arctan2(s * m_mj, m_jj)
    return a, b, c, locked


def from_matrix(
    matrix: ArrayLike, order: str, *, intrinsic: bool = True, degrees: bool = False
) -> np.ndarray:
    """Euler angles ``(..., 3)`` of rotation matrices ``(..., 3, 3)``.

    Ranges and the gimbal-lock rule are in the module docstring: at a lock the third angle
    (of ``order`` as given, intrinsic or extrinsic) is 0 and a :class:`GimbalLockWarning` is
    issued. The angles reproduce the matrix: ``to_matrix(from_matrix(R, o), o) ≈ R``.

    Raises
    ------
    ValueError
        For an unknown order or a matrix that is not a rotation (see
        :meth:`qanim.Quaternion.from_matrix`).
    """
    axes = _check_order(order)
    r = validate_rotation_matrix(as_float_array(matrix, "matrix", (3, 3)))
    if intrinsic:
        a, b, c, locked = _intrinsic_from_matrix(r, axes)
    else:  # extrinsic "abc"(α, β, γ) of R  ==  −(intrinsic "abc" of Rᵀ)
        a, b, c, locked = _intrinsic_from_matrix(np.swapaxes(r, -1, -2), axes)
        a, b, c = -a, -b, -c
    if axes[0] == axes[2]:  # proper Euler: bring a negative middle angle back into [0, π]
        flip = b < 0
        b = np.where(flip, -b, b)
        a = np.where(flip & ~locked, a + np.pi, a)
        c = np.where(flip & ~locked, c + np.pi, c)
    if np.any(locked):
        warnings.warn(
            f"{int(np.sum(locked))} matrix(es) at gimbal lock for order {order!r}: the first and "
            "third axes are aligned, so only their combined angle is defined; the third angle "
            "was set to 0",
            GimbalLockWarning,
            stacklevel=2,
        )
    angles = np.stack([wrap_angle(a), b, wrap_angle(c)], axis=-1) + 0.0  # no -0.0 in printouts
    return np.rad2deg(angles) if degrees else angles


def is_gimbal_lock(
    angles: ArrayLike, order: str, *, degrees: bool = False, tolerance: float = LOCK_TOLERANCE
) -> np.ndarray:
    """Whether Euler angles ``(..., 3)`` are at a singularity (gimbal lock).

    Tait–Bryan orders lock at a middle angle of ±90° (``|cos β| ≤ tolerance``), proper Euler
    orders at 0° and 180° (``|sin β| ≤ tolerance``). The same holds intrinsic or extrinsic.
    """
    axes = _check_order(order)
    middle = _angles(angles, degrees)[..., 1]
    measure = np.abs(np.cos(middle)) if axes[0] != axes[2] else np.abs(np.sin(middle))
    return measure <= tolerance


def angular_velocity_jacobian(
    angles: ArrayLike,
    order: str,
    *,
    intrinsic: bool = True,
    frame: str = "world",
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
    axes = _check_order(order)
    theta = _angles(angles, degrees)
    if not intrinsic:  # extrinsic "abc"(α, β, γ) = intrinsic "cba"(γ, β, α)
        return angular_velocity_jacobian(theta[..., ::-1], order[::-1], frame=frame)[..., ::-1]
    basis = np.eye(3)
    partial = Quaternion.identity(theta.shape[:-1])
    columns = []
    for n, axis in enumerate(axes):
        columns.append(partial.rotate(basis[axis]))
        partial = partial * Quaternion.from_axis_angle(basis[axis], theta[..., n])
    jacobian = np.stack(columns, axis=-1)
    if frame == "body":
        jacobian = np.swapaxes(partial.to_matrix(), -1, -2) @ jacobian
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
