"""The quaternion type of the book, and the array kernels behind it.

A quaternion ``q = w + x i + y j + z k`` is stored scalar first, ``(w, x, y, z)``, as on the
slides (chapter 04). Conventions (the same card as in chapter 04 and the README):

* Hamilton algebra: ``i² = j² = k² = ijk = −1``, so ``ij = k``.
* Active rotations of column vectors: ``v' = R @ v = q v q⁻¹``.
* ``q1 * q2`` applies ``q2`` first, then ``q1``, like ``R1 @ R2``.
* ``q`` and ``−q`` are the same rotation; ``canonical()`` picks ``w ≥ 0``.
* scipy's ``Rotation`` is scalar *last*: use :meth:`Quaternion.to_scipy` and
  :meth:`Quaternion.from_scipy` rather than reordering by hand.

Every operation is vectorised: a ``Quaternion`` holds an array of shape ``(..., 4)`` and
operands broadcast over the leading axes like numpy arrays do.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from qanim._validate import as_float_array, require_nonzero

__all__ = ["Quaternion"]


# --------------------------------------------------------------------------------------------
# Array kernels: plain numpy on arrays of shape (..., 4), scalar first.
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


def hamilton_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    r"""Hamilton product of quaternion arrays (chapter 04, slide "Quaternion Product").

    .. math:: (w_1, \mathbf v_1)(w_2, \mathbf v_2) =
              (w_1 w_2 - \mathbf v_1\cdot\mathbf v_2,\;
               w_1 \mathbf v_2 + w_2 \mathbf v_1 + \mathbf v_1\times\mathbf v_2)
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


def _join(scalar: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """Quaternions from scalar parts ``(..., 1)`` and vector parts ``(..., 3)`` (broadcast)."""
    lead = np.broadcast_shapes(scalar.shape[:-1], vector.shape[:-1])
    out = np.empty(lead + (4,))
    out[..., :1] = scalar
    out[..., 1:] = vector
    return out


def _squared_norm(a: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, a)


def _vector_norm(a: np.ndarray) -> np.ndarray:
    """Length of the vector part ``|(x, y, z)|`` of ``(..., 4)``.

    ``hypot`` scales internally, so components of 1e-160 (whose squares underflow) or 1e160
    (whose squares overflow) still give the exact length.
    """
    return np.hypot(np.hypot(a[..., 1], a[..., 2]), a[..., 3])


def _norm(a: np.ndarray) -> np.ndarray:
    """``|q|`` of ``(..., 4)``, without underflow or overflow (see :func:`_vector_norm`)."""
    return np.hypot(a[..., 0], _vector_norm(a))


def rotation_matrix(a: np.ndarray) -> np.ndarray:
    r"""Rotation matrices ``(..., 3, 3)`` for column vectors (chapter 05, "Matrix Form").

    Uses the normalised form of the slides, so a non-unit ``q`` gives the rotation of
    ``q / |q|``; with :math:`s = 2 / |q|^2`:

    .. math:: R = \begin{pmatrix}
              1 - s(y^2+z^2) & s(xy - wz) & s(xz + wy)\\
              s(xy + wz) & 1 - s(x^2+z^2) & s(yz - wx)\\
              s(xz - wy) & s(yz + wx) & 1 - s(x^2+y^2) \end{pmatrix}

    This is the transpose of the slide's matrix, which acts on row vectors.
    """
    w, x, y, z = _components(a)
    s = 2.0 / _squared_norm(a)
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


def rotate_vectors(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    r"""Rotate vectors ``(..., 3)`` by quaternions ``(..., 4)`` (chapter 05).

    Expands :math:`q\,(0, \mathbf v)\,q^{-1}` without building the matrix: with
    :math:`\mathbf t = \frac{2}{|q|^2}\,\mathbf u \times \mathbf v`,
    :math:`\mathbf v' = \mathbf v + w\,\mathbf t + \mathbf u \times \mathbf t`
    (``u`` the vector part). Valid for non-unit ``q`` (it rotates by ``q / |q|``).
    """
    w, x, y, z = _components(a)
    vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
    s = 2.0 / _squared_norm(a)
    tx = s * (y * vz - z * vy)
    ty = s * (z * vx - x * vz)
    tz = s * (x * vy - y * vx)
    return _assemble(
        vx + w * tx + (y * tz - z * ty),
        vy + w * ty + (z * tx - x * tz),
        vz + w * tz + (x * ty - y * tx),
        trailing=(3,),
    )


def _matrix_to_quaternion(r: np.ndarray) -> np.ndarray:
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

    def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]

    gram = [dot(c0, c0) - 1.0, dot(c1, c1) - 1.0, dot(c2, c2) - 1.0]
    gram += [dot(c0, c1), dot(c0, c2), dot(c1, c2)]
    error = np.max(np.abs(gram), axis=0)
    cross = (
        c0[..., 1] * c1[..., 2] - c0[..., 2] * c1[..., 1],
        c0[..., 2] * c1[..., 0] - c0[..., 0] * c1[..., 2],
        c0[..., 0] * c1[..., 1] - c0[..., 1] * c1[..., 0],
    )
    det = cross[0] * c2[..., 0] + cross[1] * c2[..., 1] + cross[2] * c2[..., 2]
    return np.stack([error, det], axis=-1)


def validate_rotation_matrix(
    r: np.ndarray, atol: float = 1e-6, orthogonalize: bool = False
) -> np.ndarray:
    """Return ``r`` if it is a rotation (within ``atol``), its projection, or raise."""
    defects = blockwise(_rotation_defects, r, core=(2,))
    error, det = defects[..., 0], defects[..., 1]
    if np.any(det <= 0.0):
        bad = tuple(int(i) for i in np.argwhere(np.atleast_1d(det <= 0.0))[0])
        raise ValueError(
            "expected rotation matrices (orthogonal, determinant +1); matrix at index "
            f"{bad} has determinant {np.atleast_1d(det)[bad]:.6g}"
        )
    if orthogonalize:
        u, _, vt = np.linalg.svd(r)
        return u @ vt  # det(u @ vt) = +1 here because det(r) > 0
    if np.any(error > atol):
        raise ValueError(
            "expected rotation matrices (R.T @ R == I within atol="
            f"{atol:g}); the worst is off by {error.max():.3g}. Pass orthogonalize=True to "
            "project a nearly orthogonal matrix onto the nearest rotation"
        )
    return r


def _unit_axes(axis: ArrayLike) -> np.ndarray:
    axis = as_float_array(axis, "axis", (3,))
    length = np.linalg.norm(axis, axis=-1, keepdims=True)
    require_nonzero(length, "axis", "rotate about")
    return axis / length


def _batch_shape(shape: int | tuple[int, ...]) -> tuple[int, ...]:
    return (shape,) if isinstance(shape, (int, np.integer)) else tuple(shape)


def _leading(value: ArrayLike, name: str) -> np.ndarray:
    """A finite array that broadcasts against leading (batch) axes, with a trailing 1."""
    return as_float_array(value, name)[..., np.newaxis]


# --------------------------------------------------------------------------------------------
# The type
# --------------------------------------------------------------------------------------------


class Quaternion:
    """Quaternions ``w + xi + yj + zk`` (scalar first), one or an array of them.

    Parameters
    ----------
    w, x, y, z
        Either four components (scalars or arrays that broadcast together) or, as the single
        argument ``w``, anything of shape ``(..., 4)`` in the order ``(w, x, y, z)``, or
        another ``Quaternion``.

    Examples
    --------
    >>> import numpy as np
    >>> Quaternion.from_axis_angle([1, 0, 0], np.pi / 2)
    Quaternion(w=0.7071, x=0.7071, y=0, z=0)
    >>> Quaternion(0, 1, 0, 0) * Quaternion(0, 0, 1, 0)      # i j = k
    Quaternion(w=0, x=0, y=0, z=1)

    Notes
    -----
    Instances are immutable: every operation returns a new quaternion. Conventions are in
    the module docstring and in chapter 04.
    """

    __slots__ = ("_array",)
    __array_ufunc__ = None  # numpy defers ``array * q`` to Quaternion.__rmul__
    __hash__ = None  # type: ignore[assignment]  # == is elementwise, like numpy's

    def __init__(self, w: Any, x: Any = None, y: Any = None, z: Any = None) -> None:
        if isinstance(w, Quaternion) and x is None:
            self._array = w._array
            return
        if x is None and y is None and z is None:
            array = as_float_array(w, "a quaternion array (w, x, y, z)", (4,))
        elif x is None or y is None or z is None:
            raise ValueError("give all four components w, x, y, z, or one array of shape (..., 4)")
        else:
            parts = np.broadcast_arrays(*(as_float_array(c, "a component") for c in (w, x, y, z)))
            array = np.stack(parts, axis=-1)
        self._array = np.array(array)  # a private copy, so the caller's array may change
        self._array.flags.writeable = False

    @classmethod
    def _wrap(cls, array: np.ndarray) -> Quaternion:
        """Wrap a freshly computed ``(..., 4)`` array without validating it again."""
        q = object.__new__(cls)
        array.flags.writeable = False
        q._array = array
        return q

    # ---- constructors -------------------------------------------------------------------

    @classmethod
    def identity(cls, shape: int | tuple[int, ...] = ()) -> Quaternion:
        """The identity rotation ``(1, 0, 0, 0)``, repeated to ``shape``."""
        array = np.zeros(_batch_shape(shape) + (4,))
        array[..., 0] = 1.0
        return cls._wrap(array)

    @classmethod
    def random(
        cls, shape: int | tuple[int, ...] = (), rng: np.random.Generator | int | None = None
    ) -> Quaternion:
        """Rotations drawn uniformly (Haar measure) from SO(3).

        A 4-vector of independent standard normals, normalised, is uniform on S³ because the
        normal distribution is rotation invariant; S³ covers SO(3) twice, evenly.

        Parameters
        ----------
        shape
            Batch shape of the result.
        rng
            A ``numpy.random.Generator``, a seed, or ``None`` for fresh entropy.
        """
        g = np.random.default_rng(rng).standard_normal(_batch_shape(shape) + (4,))
        return cls._wrap(g / np.linalg.norm(g, axis=-1, keepdims=True))

    @classmethod
    def from_axis_angle(
        cls, axis: ArrayLike, angle: ArrayLike, *, degrees: bool = False
    ) -> Quaternion:
        r"""Rotation by ``angle`` about ``axis`` (slide "Axis-angle rotation as a quaternion").

        .. math:: q = (\cos\tfrac\theta2,\; \sin\tfrac\theta2\,\hat{\mathbf r})

        ``axis`` ``(..., 3)`` need not be unit length but must not be zero; ``angle`` ``(...)``
        broadcasts against it (right-hand rule, radians unless ``degrees=True``).
        """
        unit = _unit_axes(axis)
        half = 0.5 * _leading(np.deg2rad(angle) if degrees else angle, "angle")
        return cls._wrap(_join(np.cos(half), np.sin(half) * unit))

    @classmethod
    def from_rotvec(cls, rotvec: ArrayLike, *, degrees: bool = False) -> Quaternion:
        r"""Rotation from a rotation vector ``θ r̂`` (direction = axis, length = angle).

        Uses :math:`\sin(\theta/2)/\theta = \tfrac12\operatorname{sinc}(\theta/2\pi)`, which
        stays exact for tiny angles and gives the identity for the zero vector.
        """
        v = as_float_array(rotvec, "rotvec", (3,))
        v = np.deg2rad(v) if degrees else v
        theta = np.linalg.norm(v, axis=-1, keepdims=True)
        scale = 0.5 * np.sinc(theta / (2.0 * np.pi))
        return cls._wrap(_join(np.cos(0.5 * theta), scale * v))

    @classmethod
    def from_matrix(
        cls, matrix: ArrayLike, *, orthogonalize: bool = False, atol: float = 1e-6
    ) -> Quaternion:
        """Quaternions (with ``w ≥ 0``) from rotation matrices ``(..., 3, 3)``.

        Column-vector convention (``v' = R @ v``). Robust at 180° (Shepperd's method).

        Parameters
        ----------
        matrix
            Rotation matrices. Each must be orthogonal within ``atol`` with determinant +1.
        orthogonalize
            Project each matrix onto the nearest rotation first (SVD), for matrices that are
            only nearly orthogonal, e.g. after rounding. A determinant ≤ 0 still raises.
        atol
            Tolerance on ``|RᵀR − I|`` when ``orthogonalize`` is false.
        """
        r = validate_rotation_matrix(as_float_array(matrix, "matrix", (3, 3)), atol, orthogonalize)
        return cls._wrap(blockwise(_matrix_to_quaternion, r, core=(2,)))

    @classmethod
    def from_euler(
        cls, angles: ArrayLike, order: str, *, intrinsic: bool = True, degrees: bool = False
    ) -> Quaternion:
        """Rotation from Euler angles ``(..., 3)``; see :mod:`qanim.euler` (chapter 02).

        ``order`` is e.g. ``"XYZ"`` or ``"ZXZ"``; intrinsic ``"XYZ"`` (a, b, c) is
        ``R_X(a) R_Y(b) R_Z(c)``, extrinsic the reversed product.
        """
        from qanim import euler

        return euler.to_quaternion(angles, order, intrinsic=intrinsic, degrees=degrees)

    @classmethod
    def from_scipy(cls, rotation: Any) -> Quaternion:
        """From a ``scipy.spatial.transform.Rotation`` (which stores ``(x, y, z, w)``)."""
        if not hasattr(rotation, "as_quat"):
            raise TypeError(
                f"expected a scipy.spatial.transform.Rotation, got {type(rotation).__name__}"
            )
        return cls(np.roll(rotation.as_quat(), 1, axis=-1))

    # ---- access -------------------------------------------------------------------------

    @property
    def array(self) -> np.ndarray:
        """The read-only ``(..., 4)`` array ``(w, x, y, z)``."""
        return self._array

    @property
    def w(self) -> np.ndarray:
        """Scalar part(s)."""
        return self._array[..., 0]

    @property
    def x(self) -> np.ndarray:
        """Coefficient(s) of ``i``."""
        return self._array[..., 1]

    @property
    def y(self) -> np.ndarray:
        """Coefficient(s) of ``j``."""
        return self._array[..., 2]

    @property
    def z(self) -> np.ndarray:
        """Coefficient(s) of ``k``."""
        return self._array[..., 3]

    @property
    def vector(self) -> np.ndarray:
        """Vector part(s) ``(x, y, z)``, shape ``(..., 3)``."""
        return self._array[..., 1:]

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape (the array's shape without the trailing 4)."""
        return self._array.shape[:-1]

    @property
    def ndim(self) -> int:
        """Number of batch axes."""
        return self._array.ndim - 1

    def __len__(self) -> int:
        if not self.shape:
            raise TypeError(
                "a single quaternion has no len(); its components are q.w, q.x, q.y, q.z"
            )
        return self.shape[0]

    def __getitem__(self, key: Any) -> Quaternion:
        if not self.shape:
            raise TypeError(
                "a single quaternion cannot be indexed; use q.w, q.x, q.y, q.z or q.array"
            )
        key = key if isinstance(key, tuple) else (key,)
        tail = (slice(None),) if any(k is Ellipsis for k in key) else (Ellipsis, slice(None))
        return Quaternion._wrap(self._array[key + tail])

    def __iter__(self) -> Iterator[Quaternion]:
        for i in range(len(self)):
            yield self[i]

    def __array__(self, dtype: Any = None, copy: bool | None = None) -> np.ndarray:
        return np.array(self._array, dtype=dtype, copy=True)

    def __repr__(self) -> str:
        if not self.shape:
            parts = (f"{name}={round(float(v), 4) + 0.0:g}" for name, v in zip("wxyz", self._array))
            return f"Quaternion({', '.join(parts)})"
        body = np.array2string(self._array, precision=4, suppress_small=True, separator=", ")
        return f"Quaternion(shape={self.shape}, wxyz=\n{body})"

    # ---- algebra ------------------------------------------------------------------------

    def __mul__(self, other: Any) -> Quaternion:
        if isinstance(other, Quaternion):
            return Quaternion._wrap(
                blockwise(hamilton_product, self._array, other._array, core=(1, 1))
            )
        return Quaternion._wrap(self._array * _leading(other, "a scalar factor"))

    def __rmul__(self, other: Any) -> Quaternion:
        return Quaternion._wrap(_leading(other, "a scalar factor") * self._array)

    def __truediv__(self, other: Any) -> Quaternion:
        if isinstance(other, Quaternion):
            raise TypeError(
                "q / p is ambiguous for quaternions (q p⁻¹ or p⁻¹ q): "
                "write q * p.inverse() or p.inverse() * q"
            )
        divisor = _leading(other, "a scalar divisor")
        require_nonzero(divisor, "divisor", "divide by")
        return Quaternion._wrap(self._array / divisor)

    def __add__(self, other: Quaternion) -> Quaternion:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return Quaternion._wrap(self._array + other._array)

    def __sub__(self, other: Quaternion) -> Quaternion:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return Quaternion._wrap(self._array - other._array)

    def __neg__(self) -> Quaternion:
        return Quaternion._wrap(-self._array)

    def __eq__(self, other: object) -> Any:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return np.all(self._array == other._array, axis=-1)

    def __pow__(self, t: ArrayLike) -> Quaternion:
        r"""``q ** t = exp(t log q)``: for unit ``q`` the rotation by ``t`` times its angle.

        ``t`` broadcasts against the batch shape. Defined for any non-zero ``q``
        (:math:`|q^t| = |q|^t`).
        """
        return Quaternion._wrap(_exp(_leading(t, "exponent") * _log(self._array)))

    def conjugate(self) -> Quaternion:
        r""":math:`q^* = (w, -\mathbf v)`; :math:`(pq)^* = q^* p^*` (chapter 04)."""
        return Quaternion._wrap(self._array * np.array([1.0, -1.0, -1.0, -1.0]))

    def norm(self) -> np.ndarray:
        r""":math:`|q| = \sqrt{w^2 + x^2 + y^2 + z^2}` (no underflow or overflow)."""
        return _norm(self._array)

    def inverse(self) -> Quaternion:
        r""":math:`q^{-1} = q^* / |q|^2` — divided by the *squared* norm (slide erratum).

        Valid for any non-zero quaternion; for unit quaternions it equals the conjugate.
        """
        n2 = _squared_norm(self._array)[..., np.newaxis]
        require_nonzero(n2, "quaternion", "invert")
        return Quaternion._wrap(self.conjugate()._array / n2)

    def normalized(self) -> Quaternion:
        """``q / |q|``, the unit quaternion of the same rotation."""
        n = self.norm()[..., np.newaxis]
        require_nonzero(n, "quaternion", "normalize")
        return Quaternion._wrap(self._array / n)

    def dot(self, other: Quaternion) -> np.ndarray:
        """Euclidean 4-vector dot product, ``(...)``.

        For unit ``q``, ``p`` it is the cosine of half the angle between the rotations.
        """
        return np.sum(self._array * other._array, axis=-1)

    def exp(self) -> Quaternion:
        r"""Quaternion exponential (chapter 06).

        .. math:: e^{(w, \mathbf v)} = e^w (\cos|\mathbf v|,\;
                  \tfrac{\sin|\mathbf v|}{|\mathbf v|}\,\mathbf v)

        ``sin θ / θ`` is evaluated with ``numpy.sinc``, exact for tiny ``θ``.
        """
        return Quaternion._wrap(_exp(self._array))

    def log(self) -> Quaternion:
        r"""Quaternion logarithm, :math:`\log q = (\ln|q|,\ \operatorname{atan2}(|\mathbf v|, w)\,
        \hat{\mathbf v})`.

        The principal value: the vector part has length in ``[0, π]``. For a negative real
        ``q`` (no axis), the x axis is used. A zero quaternion raises ``ValueError``.
        """
        return Quaternion._wrap(_log(self._array))

    def canonical(self) -> Quaternion:
        """The sign representative with ``w > 0`` (or, if ``w == 0``, first non-zero > 0)."""
        a = self._array
        lead = np.take_along_axis(a, np.argmax(a != 0.0, axis=-1)[..., np.newaxis], axis=-1)
        return Quaternion._wrap(np.where(lead < 0.0, -a, a))

    # ---- rotations ----------------------------------------------------------------------

    def _require_rotation(self, operation: str) -> None:
        require_nonzero(_squared_norm(self._array), "quaternion", operation)

    def angle(self) -> np.ndarray:
        r"""Rotation angle in ``[0, π]``: :math:`2\operatorname{atan2}(|\mathbf v|, |w|)`."""
        self._require_rotation("take the rotation angle of")
        return 2.0 * np.arctan2(_vector_norm(self._array), np.abs(self.w))

    def angle_to(self, other: Quaternion) -> np.ndarray:
        """Angle in ``[0, π]`` of the rotation taking ``self`` to ``other`` (sign-invariant)."""
        return (self.conjugate() * other).angle()

    def rotate(self, vectors: ArrayLike) -> np.ndarray:
        """Rotate vectors ``(..., 3)``: ``q v q⁻¹`` (a non-unit q rotates by ``q / |q|``)."""
        self._require_rotation("rotate by")
        v = as_float_array(vectors, "vectors", (3,))
        return blockwise(rotate_vectors, self._array, v, core=(1, 1))

    def to_matrix(self) -> np.ndarray:
        """Rotation matrices ``(..., 3, 3)`` for column vectors, ``v' = R @ v``.

        A non-unit q gives the matrix of ``q / |q|`` (the slides' normalised form).
        """
        self._require_rotation("build a rotation matrix from")
        return blockwise(rotation_matrix, self._array, core=(1,))

    def to_axis_angle(self, *, degrees: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """Unit axes ``(..., 3)`` and angles ``(...)`` in ``[0, π]``.

        The identity has no axis; it is reported as the x axis with angle 0.
        """
        q = self.normalized().canonical()._array
        s = _vector_norm(q)
        angle = 2.0 * np.arctan2(s, q[..., 0])
        safe = np.where(s > 0.0, s, 1.0)[..., np.newaxis]
        axis = np.where(s[..., np.newaxis] > 0.0, q[..., 1:] / safe, [1.0, 0.0, 0.0])
        return axis, (np.rad2deg(angle) if degrees else angle)

    def to_rotvec(self, *, degrees: bool = False) -> np.ndarray:
        """Rotation vectors ``θ r̂`` ``(..., 3)``, ``θ ∈ [0, π]`` (exact for tiny angles)."""
        q = self.normalized().canonical()._array
        s = _vector_norm(q)
        ratio = np.where(s > 0.0, 2.0 * np.arctan2(s, q[..., 0]) / np.where(s > 0.0, s, 1.0), 2.0)
        rotvec = ratio[..., np.newaxis] * q[..., 1:]
        return np.rad2deg(rotvec) if degrees else rotvec

    def to_euler(self, order: str, *, intrinsic: bool = True, degrees: bool = False) -> np.ndarray:
        """Euler angles ``(..., 3)`` of this rotation (ranges, gimbal lock: :mod:`qanim.euler`)."""
        from qanim import euler

        return euler.from_matrix(self.to_matrix(), order, intrinsic=intrinsic, degrees=degrees)

    def to_scipy(self) -> Any:
        """A ``scipy.spatial.transform.Rotation`` (scipy is imported only here)."""
        from scipy.spatial.transform import Rotation

        return Rotation.from_quat(np.roll(self._array, -1, axis=-1))


def _exp(a: np.ndarray) -> np.ndarray:
    theta = _vector_norm(a)[..., np.newaxis]
    scale = np.exp(a[..., :1])
    return _join(scale * np.cos(theta), scale * np.sinc(theta / np.pi) * a[..., 1:])


def _log(a: np.ndarray) -> np.ndarray:
    n = _norm(a)
    require_nonzero(n, "quaternion", "take the logarithm of")
    s = _vector_norm(a)
    w = a[..., 0]
    has_axis = s > 0.0
    ratio = np.where(has_axis, np.arctan2(s, w) / np.where(has_axis, s, 1.0), 0.0)
    vector = ratio[..., np.newaxis] * a[..., 1:]
    negative_real = ~has_axis & (w < 0.0)
    vector = np.where(negative_real[..., np.newaxis], [np.pi, 0.0, 0.0], vector)
    return _join(np.log(n)[..., np.newaxis], vector)
