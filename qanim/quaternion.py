"""The quaternion type of the book: an immutable facade over :mod:`qanim._kernels`.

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

from collections.abc import Iterator
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from qanim import _kernels as kernels
from qanim import euler
from qanim._validate import as_float_array, as_tolerance, finite_result, require_nonzero

__all__ = ["Quaternion"]


def _batch_shape(shape: int | tuple[int, ...]) -> tuple[int, ...]:
    return (shape,) if isinstance(shape, (int, np.integer)) else tuple(shape)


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

    >>> Quaternion(1, 0, 0, 0) * np.array([0, 1, 0, 0])  # doctest: +IGNORE_EXCEPTION_DETAIL
    Traceback (most recent call last):
    ...
    TypeError: ... wrap it: q * Quaternion(array) ...

    Notes
    -----
    Instances are immutable: every operation returns a new quaternion. Conventions are in
    the module docstring and in chapter 04.

    **What** ``q * x`` **means.** ``q * p`` with ``p`` a ``Quaternion`` is the Hamilton
    product. Any other ``x`` (on either side) is a *scale factor*: a number, or an array
    whose shape broadcasts against ``q.shape`` (one factor per quaternion), so
    ``2 * q`` and ``q * weights`` (``weights.shape == q.shape``) scale. An array whose last
    axis has length 4 is never taken as scale factors, because it reads as a quaternion
    (``q * np.array([0, 1, 0, 0])`` would otherwise make four scaled copies of ``q``): that,
    and any shape that does not broadcast against ``q.shape``, raises ``TypeError`` telling
    to write ``q * Quaternion(x)``. ``q / x`` follows the same rule; ``q / p`` is refused.

    Non-finite or non-real input (NaN, inf, strings, booleans, complex, ``10**400``) raises
    ``ValueError``; so does a result that would overflow float64 (e.g. ``exp`` of a scalar
    part above 709.78), instead of returning inf or NaN.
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
    def wrap(cls, array: np.ndarray) -> Quaternion:
        """Wrap a freshly computed float64 array ``(..., 4)``, without copying or checking.

        For library code that computes with :mod:`qanim._kernels` and wraps its result once,
        at the public return. The array is made read-only and must not be changed afterwards
        (it is not copied). User code should call ``Quaternion(array)``, which validates.
        """
        if array.dtype != np.float64 or array.shape[-1:] != (4,):
            raise ValueError(
                f"wrap expects a float64 array of shape (..., 4), got {array.dtype} "
                f"{array.shape}"
            )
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
        return cls.wrap(array)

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
        return cls.wrap(g / np.linalg.norm(g, axis=-1, keepdims=True))

    @classmethod
    def from_axis_angle(
        cls, axis: ArrayLike, angle: ArrayLike, *, degrees: bool = False
    ) -> Quaternion:
        r"""Rotation by ``angle`` about ``axis`` (slide "Axis-angle rotation as a quaternion").

        .. math:: q = (\cos\tfrac\theta2,\; \sin\tfrac\theta2\,\hat{\mathbf r})

        ``axis`` ``(..., 3)`` need not be unit length but must not be zero; ``angle`` ``(...)``
        broadcasts against it (right-hand rule, radians unless ``degrees=True``).
        """
        unit = kernels.unit_vector(axis)
        angle = as_float_array(angle, "angle")
        return cls.wrap(kernels.axis_angle(unit, np.deg2rad(angle) if degrees else angle))

    @classmethod
    def from_rotvec(cls, rotvec: ArrayLike, *, degrees: bool = False) -> Quaternion:
        r"""Rotation from a rotation vector ``θ r̂`` (direction = axis, length = angle).

        Exact for tiny angles (the zero vector gives the identity) and for huge ones
        (:func:`qanim._kernels.rotvec_to_quaternion`).
        """
        v = as_float_array(rotvec, "rotvec", (3,))
        return cls.wrap(kernels.rotvec_to_quaternion(np.deg2rad(v) if degrees else v))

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
        r = as_float_array(matrix, "matrix", (3, 3))
        r = kernels.validate_rotation_matrix(r, as_tolerance(atol, "atol"), orthogonalize)
        return cls.wrap(kernels.blockwise(kernels.from_matrix, r, core=(2,)))

    @classmethod
    def from_euler(
        cls,
        angles: ArrayLike,
        order: euler.EulerOrder,
        *,
        intrinsic: bool = True,
        degrees: bool = False,
    ) -> Quaternion:
        """Rotation from Euler angles ``(..., 3)``: :func:`qanim.euler.to_quaternion_array`
        (chapter 02).

        ``order`` is e.g. ``"XYZ"`` or ``"ZXZ"``; intrinsic ``"XYZ"`` (a, b, c) is
        ``R_X(a) R_Y(b) R_Z(c)``, extrinsic the reversed product: the product of the three
        single-axis quaternions ``(cos θ/2, sin θ/2 e_axis)`` in that order.
        """
        return cls.wrap(
            euler.to_quaternion_array(angles, order, intrinsic=intrinsic, degrees=degrees)
        )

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
        return Quaternion.wrap(self._array[key + tail])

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

    def _factors(self, other: Any, name: str) -> np.ndarray:
        """Scale factors with a trailing axis of 1, by the rule in the class docstring."""
        factors = as_float_array(other, name)
        looks_like_quaternions = factors.ndim > 0 and factors.shape[-1] == 4
        try:
            np.broadcast_shapes(factors.shape, self.shape)
        except ValueError:
            looks_like_quaternions = True
        if looks_like_quaternions:
            raise TypeError(
                f"q * array multiplies by scale factors only, one per quaternion of q (batch "
                f"shape {self.shape}), and never takes a last axis of 4 as quaternions; got "
                f"shape {factors.shape}. For the quaternion product wrap it: "
                "q * Quaternion(array); for scale factors of a batch whose last axis is 4, "
                "write Quaternion(factors[..., None] * q.array)"
            )
        return factors[..., np.newaxis]

    def __mul__(self, other: Any) -> Quaternion:
        with finite_result("the product"):
            if isinstance(other, Quaternion):
                return Quaternion.wrap(
                    kernels.blockwise(kernels.multiply, self._array, other._array, core=(1, 1))
                )
            return Quaternion.wrap(self._array * self._factors(other, "a scalar factor"))

    def __rmul__(self, other: Any) -> Quaternion:
        with finite_result("the product"):
            return Quaternion.wrap(self._factors(other, "a scalar factor") * self._array)

    def __truediv__(self, other: Any) -> Quaternion:
        if isinstance(other, Quaternion):
            raise TypeError(
                "q / p is ambiguous for quaternions (q p⁻¹ or p⁻¹ q): "
                "write q * p.inverse() or p.inverse() * q"
            )
        divisor = self._factors(other, "a scalar divisor")
        require_nonzero(divisor, "divisor", "divide by")
        with finite_result("the quotient"):
            return Quaternion.wrap(self._array / divisor)

    def __add__(self, other: Quaternion) -> Quaternion:
        if not isinstance(other, Quaternion):
            return NotImplemented
        with finite_result("the sum"):
            return Quaternion.wrap(self._array + other._array)

    def __sub__(self, other: Quaternion) -> Quaternion:
        if not isinstance(other, Quaternion):
            return NotImplemented
        with finite_result("the difference"):
            return Quaternion.wrap(self._array - other._array)

    def __neg__(self) -> Quaternion:
        return Quaternion.wrap(-self._array)

    def __eq__(self, other: object) -> Any:
        if not isinstance(other, Quaternion):
            return NotImplemented
        return np.all(self._array == other._array, axis=-1)

    def __pow__(self, t: ArrayLike) -> Quaternion:
        r"""``q ** t = exp(t log q)``: for unit ``q`` the rotation by ``t`` times its angle.

        ``t`` broadcasts against the batch shape. Defined for any non-zero ``q``
        (:math:`|q^t| = |q|^t`); ``ValueError`` if the result overflows float64.
        """
        t = as_float_array(t, "exponent")
        with finite_result("q ** t"):
            return Quaternion.wrap(kernels.power(self._array, t))

    def conjugate(self) -> Quaternion:
        r""":math:`q^* = (w, -\mathbf v)`; :math:`(pq)^* = q^* p^*` (chapter 04)."""
        return Quaternion.wrap(kernels.conjugate(self._array))

    def norm(self) -> np.ndarray:
        r""":math:`|q| = \sqrt{w^2 + x^2 + y^2 + z^2}` (no underflow or overflow)."""
        return kernels.norm(self._array)

    def inverse(self) -> Quaternion:
        r""":math:`q^{-1} = q^* / |q|^2` — divided by the *squared* norm (slide erratum).

        Valid for any non-zero quaternion (computed as ``(q*/|q|)/|q|``, so 1e±155 are
        fine); for unit quaternions it equals the conjugate.
        """
        with finite_result("the inverse"):
            return Quaternion.wrap(kernels.inverse(self._array))

    def normalized(self) -> Quaternion:
        """``q / |q|``, the unit quaternion of the same rotation."""
        return Quaternion.wrap(kernels.normalize(self._array))

    def dot(self, other: Quaternion | ArrayLike) -> np.ndarray:
        """Euclidean 4-vector dot product, ``(...)``, with quaternions or arrays ``(..., 4)``.

        For unit ``q``, ``p`` it is the cosine of half the angle between the rotations.
        """
        if isinstance(other, Quaternion):
            other = other._array
        else:
            other = as_float_array(other, "the other quaternion(s) of dot", (4,))
        with finite_result("the dot product"):
            out = kernels.dot(self._array, other)
        if not np.isfinite(out).all():  # einsum does not raise on overflow
            raise ValueError("the dot product overflows float64: the inputs are too large")
        return out

    def exp(self) -> Quaternion:
        r"""Quaternion exponential (chapter 06).

        .. math:: e^{(w, \mathbf v)} = e^w (\cos|\mathbf v|,\;
                  \tfrac{\sin|\mathbf v|}{|\mathbf v|}\,\mathbf v)

        ``sin θ / θ`` has a Taylor branch for tiny ``θ``; an overflow raises ``ValueError``.
        """
        with finite_result("exp"):
            return Quaternion.wrap(kernels.exp(self._array))

    def log(self) -> Quaternion:
        r"""Quaternion logarithm, :math:`\log q = (\ln|q|,\ \operatorname{atan2}(|\mathbf v|, w)\,
        \hat{\mathbf v})`.

        The principal value: the vector part has length in ``[0, π]``. For a negative real
        ``q`` (no axis), the x axis is used. A zero quaternion raises ``ValueError``.
        """
        return Quaternion.wrap(kernels.log(self._array))

    def canonical(self) -> Quaternion:
        """The sign representative with ``w > 0`` (or, if ``w == 0``, first non-zero > 0)."""
        a = self._array
        lead = np.take_along_axis(a, np.argmax(a != 0.0, axis=-1)[..., np.newaxis], axis=-1)
        return Quaternion.wrap(np.where(lead < 0.0, -a, a))

    # ---- rotations ----------------------------------------------------------------------

    def _require_rotation(self, operation: str) -> None:
        a = self._array
        if not np.all(kernels.dot(a, a) > 0.0):  # zero, or |q|² underflows: look closer
            require_nonzero(kernels.norm(a), "quaternion", operation)

    def angle(self) -> np.ndarray:
        r"""Rotation angle in ``[0, π]``: :math:`2\operatorname{atan2}(|\mathbf v|, |w|)`."""
        self._require_rotation("take the rotation angle of")
        return 2.0 * np.arctan2(kernels.vector_norm(self._array), np.abs(self.w))

    def angle_to(self, other: Quaternion) -> np.ndarray:
        """Angle in ``[0, π]`` of the rotation taking ``self`` to ``other`` (sign-invariant)."""
        return (self.conjugate() * other).angle()

    def rotate(self, vectors: ArrayLike) -> np.ndarray:
        """Rotate vectors ``(..., 3)``: ``q v q⁻¹`` (a non-unit q rotates by ``q / |q|``)."""
        self._require_rotation("rotate by")
        v = as_float_array(vectors, "vectors", (3,))
        with finite_result("rotate"):
            return kernels.blockwise(kernels.rotate, self._array, v, core=(1, 1))

    def to_matrix(self) -> np.ndarray:
        """Rotation matrices ``(..., 3, 3)`` for column vectors, ``v' = R @ v``.

        A non-unit q gives the matrix of ``q / |q|`` (the slides' normalised form).
        """
        self._require_rotation("build a rotation matrix from")
        return kernels.blockwise(kernels.to_matrix, self._array, core=(1,))

    def to_axis_angle(self, *, degrees: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """Unit axes ``(..., 3)`` and angles ``(...)`` in ``[0, π]``.

        The identity has no axis; it is reported as the x axis with angle 0.
        """
        q = self.normalized().canonical()._array
        s = kernels.vector_norm(q)
        angle = 2.0 * np.arctan2(s, q[..., 0])
        safe = np.where(s > 0.0, s, 1.0)[..., np.newaxis]
        axis = np.where(s[..., np.newaxis] > 0.0, q[..., 1:] / safe, [1.0, 0.0, 0.0])
        return axis, (np.rad2deg(angle) if degrees else angle)

    def to_rotvec(self, *, degrees: bool = False) -> np.ndarray:
        """Rotation vectors ``θ r̂`` ``(..., 3)``, ``θ ∈ [0, π]`` (exact for tiny angles)."""
        q = self.normalized().canonical()._array
        s = kernels.vector_norm(q)
        ratio = np.where(s > 0.0, 2.0 * np.arctan2(s, q[..., 0]) / np.where(s > 0.0, s, 1.0), 2.0)
        rotvec = ratio[..., np.newaxis] * q[..., 1:]
        return np.rad2deg(rotvec) if degrees else rotvec

    def to_euler(
        self, order: euler.EulerOrder, *, intrinsic: bool = True, degrees: bool = False
    ) -> np.ndarray:
        """Euler angles ``(..., 3)`` of this rotation: :func:`qanim.euler.from_quaternion`
        (ranges, gimbal lock: :mod:`qanim.euler`)."""
        return euler.from_quaternion(self._array, order, intrinsic=intrinsic, degrees=degrees)

    def to_scipy(self) -> Any:
        """A ``scipy.spatial.transform.Rotation`` (scipy is imported only here)."""
        from scipy.spatial.transform import Rotation

        return Rotation.from_quat(np.roll(self._array, -1, axis=-1))

