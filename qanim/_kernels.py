"""The array-kernel layer: rotation math as plain NumPy functions on arrays.

Every function here works on float64 arrays whose trailing axes are ``(4,)`` for quaternions
``(w, x, y, z)`` (scalar first, Hamilton algebra), ``(3,)`` for vectors and ``(3, 3)`` for
rotation matrices acting on column vectors; leading (batch) axes broadcast like numpy's.
:class:`qanim.Quaternion` is a thin immutable facade over these functions, and the modules
above it (Euler angles, interpolation, joints, skeletons, BVH, viz) compute on arrays with
them and wrap into ``Quaternion`` once, at their public return. This module imports only
NumPy and :mod:`qanim._validate`, so the layers depend one way (``docs/DEVELOPING.md``).

Inputs are assumed finite and of the right trailing shape (the public layer checks them with
:mod:`qanim._validate`); the few functions that take what a person types (:func:`unit_vector`,
:func:`axes_rotation`) check their own arguments. Euler angles are :mod:`qanim.euler`, one
floor up: it imports only this module, and :class:`qanim.Quaternion` uses it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from qanim._validate import as_float_array

__all__ = [
    "axes_rotation",
    "axis_angle",
    "axis_matrix",
    "blockwise",
    "conjugate",
    "dot",
    "exp",
    "from_matrix",
    "inverse",
    "join",
    "log",
    "multiply",
    "norm",
    "normalize",
    "power",
    "rotate",
    "rotvec_to_quaternion",
    "to_matrix",
    "unit_matrices",
    "unit_vector",
    "validate_rotation_matrix",
    "vector_norm",
    "wrap_angle",
]

# --------------------------------------------------------------------------------------------
# The cache-blocked runner
# --------------------------------------------------------------------------------------------

_BLOCK = 8192


def blockwise(
    kernel: Callable[..., np.ndarray], *arrays: np.ndarray, core: tuple[int, ...]
) -> np.ndarray:
    """Evaluate ``kernel`` on blocks of ``_BLOCK`` batch elements at a time.

    numpy evaluates a formula one operation at a time over whole arrays. For a million
    quaternions each temporary is 8 MB and falls out of the CPU cache between operations;
    the same formula on blocks of 8192 elements stays in cache and runs 2–3× faster
    (``benchmarks/bench_core.py``). The arithmetic is unchanged.

    ``core[i]`` is the number of trailing (non-batch) axes of ``arrays[i]``, e.g. 1 for
    ``(..., 4)`` and 2 for ``(..., 3, 3)``; the batch axes broadcast together.
    """
    tails = [x.shape[x.ndim - c :] for x, c in zip(arrays, core)]
    lead = np.broadcast_shapes(*(x.shape[: x.ndim - c] for x, c in zip(arrays, core)))
    n = math.prod(lead)
    if n <= _BLOCK:
        return kernel(*arrays)
    flat = [np.broadcast_to(x, lead + t).reshape((n,) + t) for x, t in zip(arrays, tails)]
    first = kernel(*(f[:_BLOCK] for f in flat))
    out = np.empty((n,) + first.shape[1:])
    out[:_BLOCK] = first
    for start in range(_BLOCK, n, _BLOCK):
        out[start : start + _BLOCK] = kernel(*(f[start : start + _BLOCK] for f in flat))
    return out.reshape(lead + first.shape[1:])


# --------------------------------------------------------------------------------------------
# Algebra (chapter 04)
# --------------------------------------------------------------------------------------------


def _components(a: np.ndarray) -> tuple[np.ndarray, ...]:
    """Split ``(..., 4)`` into the four component arrays ``w, x, y, z``."""
    return a[..., 0], a[..., 1], a[..., 2], a[..., 3]


def _assemble(*columns: np.ndarray, trailing: tuple[int, ...]) -> np.ndarray:
    """Write component arrays into one array of shape ``(..., *trailing)``."""
    shape = np.broadcast_shapes(*(np.shape(c) for c in columns))
    out = np.empty(shape + (len(columns),))
    for k, column in enumerate(columns):
        out[..., k] = column
    return out.reshape(shape + trailing)


def multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    r"""Hamilton product of quaternion arrays (chapter 04, slide "Quaternion Product").

    .. math:: (w_1, \mathbf v_1)(w_2, \mathbf v_2) =
              (w_1 w_2 - \mathbf v_1\cdot\mathbf v_2,\;
               w_1 \mathbf v_2 + w_2 \mathbf v_1 + \mathbf v_1\times\mathbf v_2)

    >>> multiply(np.array([0.0, 1, 0, 0]), np.array([0.0, 0, 1, 0]))  # i j = k
    array([0., 0., 0., 1.])
    """
    w1, x1, y1, z1 = _components(a)
    w2, x2, y2, z2 = _components(b)
    return _assemble(
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        trailing=(4,),
    )


_CONJUGATE_SIGNS = np.array([1.0, -1.0, -1.0, -1.0])


def conjugate(a: np.ndarray) -> np.ndarray:
    r""":math:`q^* = (w, -\mathbf v)` of ``(..., 4)``."""
    return a * _CONJUGATE_SIGNS


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Euclidean dot product over the trailing axis, ``(...)``."""
    return np.einsum("...i,...i->...", a, b)


def join(scalar: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """Quaternions ``(..., 4)`` from scalar parts ``(..., 1)`` and vector parts ``(..., 3)``.

    The leading axes of the two parts broadcast together.
    """
    lead = np.broadcast_shapes(scalar.shape[:-1], vector.shape[:-1])
    out = np.empty(lead + (4,))
    out[..., :1] = scalar
    out[..., 1:] = vector
    return out


def vector_norm(a: np.ndarray) -> np.ndarray:
    """Length of the last three components: the vector part of ``(..., 4)``, or ``(..., 3)``.

    ``hypot`` scales internally, so components of 1e-160 (whose squares underflow) or 1e160
    (whose squares overflow) still give the exact length.
    """
    return np.hypot(np.hypot(a[..., -3], a[..., -2]), a[..., -1])


def norm(a: np.ndarray) -> np.ndarray:
    """``|q|`` of ``(..., 4)``, without underflow or overflow (see :func:`vector_norm`)."""
    return np.hypot(a[..., 0], vector_norm(a))


def _require_nonzero(length: np.ndarray, what: str) -> np.ndarray:
    """``length`` with a trailing axis, or ``ValueError`` if any entry is zero."""
    if np.any(length == 0.0):
        raise ValueError(f"cannot {what} a zero quaternion: expected a non-zero quaternion")
    return length[..., np.newaxis]


_TINY = np.finfo(float).tiny  # the smallest normal float


def normalize(a: np.ndarray) -> np.ndarray:
    """``q / |q|``, unit quaternions ``(..., 4)``; ``ValueError`` for a zero quaternion.

    Where ``|q|`` overflows (components near 1e308, finite but with a length above the
    largest float) or is subnormal (below 2.2e-308, with fewer significant bits), the
    quaternion is first divided by its largest component: ``q / |q|`` is unchanged by that
    scale.
    """
    with np.errstate(over="ignore"):
        length = norm(a)
    scaled = (np.isinf(length) | (length < _TINY)) & np.isfinite(a).all(axis=-1) & (length > 0)
    if np.any(scaled):
        a = np.array(a, dtype=float)
        a[scaled] /= np.abs(a[scaled]).max(axis=-1, keepdims=True)
        length = norm(a)
    return a / _require_nonzero(length, "normalize")


def inverse(a: np.ndarray) -> np.ndarray:
    r""":math:`q^{-1} = q^* / |q|^2`, computed as :math:`(q^*/|q|)/|q|` so that neither
    1e-160 nor 1e160 under- or overflows; ``ValueError`` for a zero quaternion.
    """
    n = _require_nonzero(norm(a), "invert")
    return conjugate(a) / n / n


# --------------------------------------------------------------------------------------------
# exp, log and powers (chapter 06)
# --------------------------------------------------------------------------------------------

# exp and powers evaluate their per-quaternion scalars (|v|, e^w, cos, sin) in extended
# precision where the platform has it (x86: 64-bit mantissa), so that each component of the
# result is rounded about once: within 3 ulp of the exact value even where sin and cos are
# ill-conditioned in float64 (|v| of several radians). Elsewhere this is float64.
_EXTENDED = (
    np.longdouble if np.finfo(np.longdouble).nmant > np.finfo(np.float64).nmant else np.float64
)
# e^w overflows float64 above this; in the precision the exponents are computed in (the float64
# log of the maximum is rounded down, which refused |q| = the maximum to the power 1)
_EXP_MAX = np.log(_EXTENDED(np.finfo(np.float64).max))


def _length(x: np.ndarray) -> np.ndarray:
    """Euclidean length over the last axis, in ``x``'s precision, without overflow."""
    if x.dtype == np.float64:
        return norm(x) if x.shape[-1] == 4 else vector_norm(x)
    return np.sqrt(np.sum(x * x, axis=-1))  # extended range: squares of 1e±300 are fine


def _sin_over(theta: np.ndarray) -> np.ndarray:
    """``sin θ / θ``, with a Taylor branch for small θ (exact where ``np.sinc`` loses ulps)."""
    small = theta < 1e-4
    safe = np.where(small, 1.0, theta)
    t2 = np.where(small, theta, 0.0) ** 2
    return np.where(small, 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0), np.sin(safe) / safe)


def _overflow_check(exponent: np.ndarray, what: str) -> None:
    if np.any(exponent > _EXP_MAX):
        raise ValueError(
            f"{what} overflows float64: its scalar part would be e^{np.max(exponent):.6g}, "
            f"expected an exponent of at most {_EXP_MAX:.6g}"
        )


def exp(a: np.ndarray) -> np.ndarray:
    r"""Quaternion exponential of ``(..., 4)`` (chapter 06).

    .. math:: e^{(w, \mathbf v)} = e^w (\cos|\mathbf v|,\;
              \tfrac{\sin|\mathbf v|}{|\mathbf v|}\,\mathbf v)

    ``sin θ / θ`` has a Taylor branch near 0 (``np.sinc(θ/π)`` would lose a few ulp); the
    scalars are computed in extended precision (see ``_EXTENDED``), so every component is
    within 3 ulp of the exact result. ``ValueError`` if ``e^w`` overflows (``w > 709.78``).
    """
    _overflow_check(a[..., 0], "exp")
    x = a.astype(_EXTENDED)
    theta = _length(x[..., 1:])
    scale = np.exp(x[..., 0])
    out = np.empty(a.shape)
    out[..., 0] = scale * np.cos(theta)
    out[..., 1:] = (scale * _sin_over(theta)).astype(np.float64)[..., np.newaxis] * a[..., 1:]
    return out


def log(a: np.ndarray) -> np.ndarray:
    r"""Quaternion logarithm, :math:`\log q = (\ln|q|,\ \operatorname{atan2}(|\mathbf v|, w)\,
    \hat{\mathbf v})`, the principal value (vector part of length in ``[0, π]``).

    For a negative real ``q`` (no axis) the x axis is used; a zero quaternion raises
    ``ValueError``.
    """
    n = _require_nonzero(norm(a), "take the logarithm of")
    s = vector_norm(a)
    w = a[..., 0]
    has_axis = s > 0.0
    ratio = np.where(has_axis, np.arctan2(s, w) / np.where(has_axis, s, 1.0), 0.0)
    vector = ratio[..., np.newaxis] * a[..., 1:]
    negative_real = ~has_axis & (w < 0.0)
    vector = np.where(negative_real[..., np.newaxis], [np.pi, 0.0, 0.0], vector)
    return join(np.log(n), vector)


def power(a: np.ndarray, t: np.ndarray) -> np.ndarray:
    r"""``q ** t = exp(t log q)`` for quaternions ``(..., 4)`` and exponents ``(...)``.

    Evaluated as :math:`|q|^t (\cos t\alpha,\ \sin t\alpha\,\hat{\mathbf v})` with
    :math:`\alpha = \operatorname{atan2}(|\mathbf v|, w)`, in extended precision like
    :func:`exp` (within 3 ulp). For unit ``q`` this is the rotation by ``t`` times its
    angle; a negative real ``q`` turns about the x axis, as in :func:`log`. ``ValueError``
    for a zero ``q`` or if ``|q|^t`` overflows.
    """
    x = a.astype(_EXTENDED)
    t = np.asarray(t).astype(_EXTENDED)
    n = _require_nonzero(_length(x), "take a power of")[..., 0]
    log_r = t * np.log(n)
    _overflow_check(log_r, "q ** t")
    s = _length(x[..., 1:])
    phi = t * np.arctan2(s, x[..., 0])
    r = np.exp(log_r)
    out = np.empty(np.broadcast_shapes(a.shape[:-1], t.shape) + (4,))
    out[..., 0] = r * np.cos(phi)
    has_axis = s > 0.0
    along = r * np.sin(phi)  # the vector part's length (signed)
    # along times the unit axis v/|v|: the ratio along/|v| itself can overflow (|q|^t ~ 1e300
    # with |v| ~ 1e-110) where the result does not
    axis = x[..., 1:] / np.where(has_axis, s, 1.0)[..., np.newaxis]
    out[..., 1:] = np.where(has_axis[..., np.newaxis], along[..., np.newaxis] * axis, 0.0)
    negative_real = ~has_axis & (a[..., 0] < 0.0)
    out[..., 1] = np.where(negative_real, along.astype(np.float64), out[..., 1])
    return out


# --------------------------------------------------------------------------------------------
# Rotations (chapter 05)
# --------------------------------------------------------------------------------------------

_SAFE_SQUARED = (1e-150, 1e150)  # |q|² outside this range: rescale before squaring


def _rescaled(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``a`` (rescaled by a power of 2 if ``|q|²`` would under/overflow) and ``|q|²``.

    The rotation of ``q`` is that of ``c q`` for any ``c > 0``; a power of two is exact.
    """
    n2 = dot(a, a)
    low, high = _SAFE_SQUARED
    if np.all((n2 > low) & (n2 < high)):
        return a, n2
    biggest = np.max(np.abs(a), axis=-1, keepdims=True)
    exponent = np.frexp(np.where(biggest > 0.0, biggest, 1.0))[1]
    a = np.ldexp(a, -exponent)
    return a, dot(a, a)


def to_matrix(a: np.ndarray) -> np.ndarray:
    r"""Rotation matrices ``(..., 3, 3)`` of quaternions ``(..., 4)`` (chapter 05).

    Uses the normalised form of the slides, so a non-unit ``q`` gives the rotation of
    ``q / |q|``; with :math:`s = 2 / |q|^2`:

    .. math:: R = \begin{pmatrix}
              1 - s(y^2+z^2) & s(xy - wz) & s(xz + wy)\\
              s(xy + wz) & 1 - s(x^2+z^2) & s(yz - wx)\\
              s(xz - wy) & s(yz + wx) & 1 - s(x^2+y^2) \end{pmatrix}

    This is the transpose of the slide's matrix, which acts on row vectors.
    """
    a, n2 = _rescaled(a)
    w, x, y, z = _components(a)
    s = 2.0 / n2
    sx, sy, sz = s * x, s * y, s * z
    wx, wy, wz = w * sx, w * sy, w * sz
    xx, xy, xz = x * sx, x * sy, x * sz
    yy, yz, zz = y * sy, y * sz, z * sz
    return _assemble(
        1.0 - (yy + zz),
        xy - wz,
        xz + wy,
        xy + wz,
        1.0 - (xx + zz),
        yz - wx,
        xz - wy,
        yz + wx,
        1.0 - (xx + yy),
        trailing=(3, 3),
    )


def _quadratic_form() -> np.ndarray:
    """``T`` ``(16, 9)`` with ``R(q) = (q ⊗ q) T`` for unit ``q``: :func:`to_matrix` written as
    the quadratic form it is, ``T_ij = (H(e_i + e_j) − H(e_i) − H(e_j)) / 2`` for
    ``H(x) = |x|² to_matrix(x)`` (polarisation), so that the formula lives in one place."""
    e = np.eye(4)
    pairs = (e[:, None] + e[None, :]).reshape(16, 4)
    homogeneous = 2.0 * to_matrix(pairs).reshape(4, 4, 9)
    homogeneous[np.arange(4), np.arange(4)] *= 2.0  # |e_i + e_i|² = 4, not 2
    single = to_matrix(e).reshape(4, 9)
    return ((homogeneous - single[:, None] - single[None, :]) / 2.0).reshape(16, 9)


_QUADRATIC_FORM = _quadratic_form()


def unit_matrices(q: np.ndarray) -> np.ndarray:
    """:func:`to_matrix` of unit quaternions ``(n, 4)``, ``(n, 3, 3)``: one outer product and
    one matrix product, a tenth of its cost on a few rows (the IK solvers' inner loops)."""
    n = len(q)
    return ((q[:, :, None] * q[:, None, :]).reshape(n, 16) @ _QUADRATIC_FORM).reshape(n, 3, 3)


def axis_matrix(letter: str, angle: float) -> np.ndarray:
    """The 3 × 3 rotation by ``angle`` about the coordinate axis ``letter`` (``"X"``, ``"Y"``
    or ``"Z"``), with exact zeros and ones off its plane (:func:`to_matrix` of
    :func:`axes_rotation` up to rounding)."""
    k = _AXIS_LETTERS.index(letter)
    i, j = (k + 1) % 3, (k + 2) % 3
    c, s = math.cos(angle), math.sin(angle)
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def rotate(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    r"""Rotate vectors ``v`` ``(..., 3)`` by quaternions ``a`` ``(..., 4)`` (chapter 05).

    Expands :math:`q\,(0, \mathbf v)\,q^{-1}` without building the matrix: with
    :math:`\mathbf t = \frac{2}{|q|^2}\,\mathbf u \times \mathbf v`,
    :math:`\mathbf v' = \mathbf v + w\,\mathbf t + \mathbf u \times \mathbf t`
    (``u`` the vector part). Valid for non-unit ``q`` (it rotates by ``q / |q|``).
    """
    a, n2 = _rescaled(a)
    w, x, y, z = _components(a)
    vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
    s = 2.0 / n2
    tx = s * (y * vz - z * vy)
    ty = s * (z * vx - x * vz)
    tz = s * (x * vy - y * vx)
    return _assemble(
        vx + w * tx + (y * tz - z * ty),
        vy + w * ty + (z * tx - x * tz),
        vz + w * tz + (x * ty - y * tx),
        trailing=(3,),
    )


def from_matrix(r: np.ndarray) -> np.ndarray:
    r"""Quaternions ``(..., 4)`` with ``w ≥ 0`` from rotation matrices ``(..., 3, 3)``.

    Shepperd's method: of the four quantities :math:`4w^2 = 1 + \operatorname{tr} R`,
    :math:`4x^2 = 1 + 2R_{00} - \operatorname{tr} R`, … the largest is used to build an
    unnormalised quaternion from sums and differences of off-diagonal terms, which is then
    normalised. No square root of a small number is ever taken, so rotations by 180° are as
    accurate as small ones.
    """
    flat = r.reshape(-1, 3, 3)
    diagonal = np.einsum("nii->ni", flat)
    trace = diagonal.sum(axis=-1)
    choice = np.argmax(np.column_stack([trace, diagonal]), axis=-1)
    out = np.empty((flat.shape[0], 4))
    for case in range(4):
        rows = np.flatnonzero(choice == case)
        if rows.size:
            out[rows] = _shepperd_case(flat[rows], trace[rows], case)
    out /= np.linalg.norm(out, axis=-1, keepdims=True)
    out *= np.where(out[:, :1] < 0, -1.0, 1.0)
    return out.reshape(r.shape[:-2] + (4,))


def _shepperd_case(m: np.ndarray, trace: np.ndarray, case: int) -> np.ndarray:
    """Unnormalised quaternion for one branch of Shepperd's method (``case`` 0 = w largest)."""
    d21, d02, d10 = m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]
    s01, s02, s12 = m[:, 0, 1] + m[:, 1, 0], m[:, 0, 2] + m[:, 2, 0], m[:, 1, 2] + m[:, 2, 1]
    if case == 0:
        return np.column_stack([1.0 + trace, d21, d02, d10])
    big = 1.0 + 2.0 * m[:, case - 1, case - 1] - trace
    if case == 1:
        return np.column_stack([d21, big, s01, s02])
    if case == 2:
        return np.column_stack([d02, s01, big, s12])
    return np.column_stack([d10, s02, s12, big])


def _rotation_defects(r: np.ndarray) -> np.ndarray:
    """Per matrix: ``max |RᵀR − I|`` and ``det R`` (as ``(..., 2)``), from the columns."""
    c0, c1, c2 = r[..., :, 0], r[..., :, 1], r[..., :, 2]
    gram = [dot(c0, c0) - 1.0, dot(c1, c1) - 1.0, dot(c2, c2) - 1.0]
    gram += [dot(c0, c1), dot(c0, c2), dot(c1, c2)]
    error = np.max(np.abs(gram), axis=0)
    det = dot(np.cross(c0, c1), c2)
    return np.stack([error, det], axis=-1)


def validate_rotation_matrix(
    r: np.ndarray, atol: float = 1e-6, orthogonalize: bool = False
) -> np.ndarray:
    """Return ``r`` if it is a rotation (within ``atol``), its projection, or raise.

    Parameters
    ----------
    r
        Finite matrices ``(..., 3, 3)``.
    atol
        Tolerance on ``|RᵀR − I|`` when ``orthogonalize`` is false.
    orthogonalize
        Return the nearest rotations (SVD) instead of checking orthogonality; a
        determinant ≤ 0 still raises.
    """
    with np.errstate(over="ignore", invalid="ignore"):  # entries of 1e300: not a rotation
        defects = blockwise(_rotation_defects, r, core=(2,))
    error, det = defects[..., 0], defects[..., 1]
    if not np.all(det > 0.0):
        bad = tuple(int(i) for i in np.argwhere(np.atleast_1d(~(det > 0.0)))[0])
        raise ValueError(
            "expected rotation matrices (orthogonal, determinant +1); matrix at index "
            f"{bad} has determinant {np.atleast_1d(det)[bad]:.6g}"
        )
    if orthogonalize:
        u, _, vt = np.linalg.svd(r)
        return u @ vt  # det(u @ vt) = +1 here because det(r) > 0
    if not np.all(error <= atol):
        raise ValueError(
            "expected rotation matrices (R.T @ R == I within atol="
            f"{atol:g}); the worst is off by {error.max():.3g}. Pass orthogonalize=True to "
            "project a nearly orthogonal matrix onto the nearest rotation"
        )
    return r


# --------------------------------------------------------------------------------------------
# Axes and angles
# --------------------------------------------------------------------------------------------


def unit_vector(v: ArrayLike, name: str = "axis") -> np.ndarray:
    """``v / |v|`` for anything of shape ``(..., 3)``: the one check of a rotation axis.

    Raises
    ------
    ValueError
        "axis must be a finite non-zero 3-vector, got …" for a zero, NaN or infinite
        vector (or one of the wrong shape or type).

    >>> unit_vector([0, 3, 4])
    array([0. , 0.6, 0.8])
    """
    expected = f"{name} must be a finite non-zero 3-vector"
    try:
        array = as_float_array(v, name, (3,), finite=False)
    except ValueError as error:
        raise ValueError(f"{expected}: {error}") from None
    length = vector_norm(array)
    bad = ~(np.isfinite(length) & (length > 0.0))
    if np.any(bad):
        where = tuple(int(i) for i in np.argwhere(np.atleast_1d(bad))[0])
        got = array[where] if array.ndim > 1 else array
        at = f" at index {where}" if array.ndim > 1 else ""
        raise ValueError(f"{expected}, got {got}{at}")
    return array / length[..., np.newaxis]


def axis_angle(unit_axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    r"""Quaternions ``(..., 4)`` of the rotation by ``angle`` ``(...)`` about ``unit_axis``.

    .. math:: q = (\cos\tfrac\theta2,\; \sin\tfrac\theta2\,\hat{\mathbf r})
    """
    half = 0.5 * np.asarray(angle)[..., np.newaxis]
    return join(np.cos(half), np.sin(half) * unit_axis)


def rotvec_to_quaternion(rotvec: np.ndarray) -> np.ndarray:
    r"""Quaternions of rotation vectors ``θ r̂`` ``(..., 3)`` (direction axis, length angle).

    :math:`q = (\cos\tfrac\theta2,\ \tfrac{\sin(\theta/2)}{\theta}\,\boldsymbol\theta)`, with
    ``sin(θ/2)/θ`` from a Taylor branch near 0 (the zero vector gives the identity) and the
    length from ``hypot``, so even ``[1e200, 0, 0]`` gives the rotation by that (float) angle.
    """
    theta = vector_norm(rotvec)[..., np.newaxis]
    return join(np.cos(0.5 * theta), 0.5 * _sin_over(0.5 * theta) * rotvec)


_AXIS_LETTERS = "XYZ"


def axes_rotation(letters: str, angles: np.ndarray) -> np.ndarray:
    """The rotation about named axes in order: ``q = q_{l0}(θ0) q_{l1}(θ1) …`` ``(..., 4)``.

    The one primitive behind Euler angles, joint channels and gimbal rings: with
    ``letters = "ZYX"`` and ``angles[..., :] = (a, b, c)``, ``R = R_Z(a) @ R_Y(b) @ R_X(c)``
    (intrinsic reading: each turn is about an axis already carried by the turns before it).

    Parameters
    ----------
    letters
        One or more of ``"X"``, ``"Y"``, ``"Z"`` (upper case), e.g. ``"ZXY"``.
    angles
        Radians, shape ``(..., len(letters))``.

    >>> axes_rotation("Z", np.array([np.pi]))  # 180° about z
    array([6.123234e-17, 0.000000e+00, 0.000000e+00, 1.000000e+00])
    """
    if not isinstance(letters, str) or not letters or set(letters) - set(_AXIS_LETTERS):
        raise ValueError(
            f"axis letters must be a non-empty string of 'X', 'Y', 'Z' (upper case), "
            f"got {letters!r}"
        )
    angles = np.asarray(angles, dtype=np.float64)
    if angles.ndim == 0 or angles.shape[-1] != len(letters):
        raise ValueError(
            f"expected angles of shape (..., {len(letters)}) for axes {letters!r}, "
            f"got shape {angles.shape}"
        )
    return blockwise(lambda x: _axes_product(letters, x), angles, core=(1,))


def _axes_product(letters: str, angles: np.ndarray) -> np.ndarray:
    """:func:`axes_rotation` on one block: the single-axis quaternions, multiplied in order."""
    half = 0.5 * angles
    cos, sin = np.cos(half), np.sin(half)
    out = None
    for n, letter in enumerate(letters):
        factor = np.zeros(angles.shape[:-1] + (4,))
        factor[..., 0] = cos[..., n]
        factor[..., 1 + _AXIS_LETTERS.index(letter)] = sin[..., n]
        out = factor if out is None else multiply(out, factor)
    return out


def wrap_angle(angle: ArrayLike) -> np.ndarray:
    """Map any finite angle (radians) into ``(−π, π]``.

    Angles already in range are returned unchanged (no rounding).

    >>> wrap_angle(np.array([10.0, -np.pi, np.pi, 3 * np.pi]))
    array([-2.56637061,  3.14159265,  3.14159265,  3.14159265])
    """
    angle = np.asarray(angle, dtype=np.float64)
    inside = (angle > -np.pi) & (angle <= np.pi)
    wrapped = np.pi - np.mod(np.pi - angle, 2.0 * np.pi)
    wrapped = np.where(wrapped <= -np.pi, wrapped + 2.0 * np.pi, wrapped)
    return np.where(inside, angle, wrapped)
