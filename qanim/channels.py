"""Euclidean splines for channels: positions, joint angles — any numbers that add and scale.

Chapter 06 ("Splines for the other channels") compares them on one channel. Every curve here
is built once from keys and evaluated many times, like the rotation splines of
:mod:`qanim.interpolate`:

* ``values`` has shape ``(N, ...)``: one row per key, each row a scalar, a vector or any
  array (``(N, J, 3)`` for the positions of J joints);
* ``times`` are strictly increasing key times, default ``0, 1, …, N−1``;
* ``evaluate(t, nu=0)`` takes an array of times of any shape and returns
  ``t.shape + values.shape[1:]``: the value (``nu=0``) or its derivative per unit time
  (``nu=1``);
* **end policy:** before the first key and after the last the curve holds the end value, so
  the derivative there is 0.

One cubic, :class:`HermiteSpline`, takes slopes in and out of every key; the rules that
choose them are :func:`catmull_rom_tangents`, :func:`tcb_tangents` (Kochanek–Bartels) and
Bézier handles (:meth:`HermiteSpline.handles`); :mod:`qanim.keyframes`' value tracks use
them all. :class:`KeyTimes` (which segment a time falls in) is shared with
:mod:`qanim.interpolate`.
"""

from __future__ import annotations

from itertools import pairwise
from typing import Any, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from qanim._validate import as_float_array, frozen_copy

__all__ = [
    "BezierCurve",
    "CatmullRomSpline",
    "HermiteSpline",
    "KeyTimes",
    "LinearSpline",
    "Segments",
    "Spline",
    "catmull_rom_tangents",
    "key_times",
    "tcb_parameter",
    "tcb_tangents",
]

Order = Literal[0, 1]


class Segments(NamedTuple):
    """Where times fall among the keys: arrays of the shape of ``t``.

    ``index`` is the segment (key ``index`` to ``index + 1``), ``local`` the parameter in
    [0, 1] within it, ``duration`` the segment's length in time and ``inside`` whether the
    time lies within the key times (outside, the time was clamped to the nearest end).
    """

    index: np.ndarray
    local: np.ndarray
    duration: np.ndarray
    inside: np.ndarray


class KeyTimes:
    """Strictly increasing key times, and the segment lookup every spline shares.

    Parameters
    ----------
    times
        ``(n,)`` key times, or ``None`` for ``0, 1, …, n−1``.
    n
        Number of keys (at least 2).
    """

    def __init__(self, times: ArrayLike | None, n: int) -> None:
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 2:
            raise ValueError(f"n, the number of keys, must be an integer ≥ 2, got {n!r}")
        if times is None:
            times = np.arange(n, dtype=float)
        times = as_float_array(times, "times")
        if times.shape != (n,):
            raise ValueError(f"expected {n} key times (one per key), got shape {times.shape}")
        with np.errstate(over="ignore"):
            steps = np.diff(times)
        if not np.all(steps > 0):
            raise ValueError("key times must be strictly increasing")
        if not np.all(np.isfinite(steps)):
            raise ValueError("key times are too far apart: their differences overflow float64")
        self.times = frozen_copy(times)

    def locate(self, t: ArrayLike) -> Segments:
        """The segment, local parameter and duration for each time (clamped to the keys)."""
        t = as_float_array(t, "t")
        times = self.times
        clamped = np.clip(t, times[0], times[-1])
        index = np.clip(np.searchsorted(times, clamped, side="right") - 1, 0, len(times) - 2)
        duration = times[index + 1] - times[index]
        local = (clamped - times[index]) / duration
        return Segments(index, local, duration, clamped == t)

    @staticmethod
    def finite(result: np.ndarray, what: str) -> np.ndarray:
        """``result``, or ``ValueError`` if evaluating it overflowed float64."""
        if not np.all(np.isfinite(result)):
            raise ValueError(
                f"the {what} overflows float64: the keys are too large or too close in time"
            )
        return result


def _keys(values: ArrayLike, name: str) -> np.ndarray:
    p = as_float_array(values, name)
    if p.ndim == 0 or len(p) < 2:
        raise ValueError(f"{name} must have shape (N, ...) with N ≥ 2 keys, got shape {p.shape}")
    return frozen_copy(p)


def _column(x: np.ndarray, like_ndim: int) -> np.ndarray:
    """``x`` (of the shape of ``t``) with axes appended to broadcast against ``like_ndim``."""
    return x.reshape(x.shape + (1,) * (like_ndim - x.ndim))


class Spline:
    """A curve through keys at key times, built once and evaluated many times.

    Every spline of :mod:`qanim.channels` and :mod:`qanim.interpolate` has this shape:
    ``knots`` (:class:`KeyTimes`), ``times``, and ``evaluate(t, nu)``; outside the key times
    the end value is held and the derivative is 0. A subclass provides ``_value(where)``
    and ``_rate(where)`` (the derivative per unit time) for :class:`Segments` ``where``.
    """

    knots: KeyTimes

    @property
    def times(self) -> np.ndarray:
        """The key times ``(N,)``."""
        return self.knots.times

    def evaluate(self, t: ArrayLike, nu: Order = 0) -> Any:
        """The curve (``nu=0``) or its first derivative per unit time (``nu=1``) at ``t``.

        ``t`` is a scalar or an array of any shape; the result has the shape of ``t``
        followed by the shape of one key (of one angular velocity for ``nu=1`` on a
        rotation spline).
        """
        if isinstance(nu, bool) or nu not in (0, 1):
            raise ValueError(f"nu must be 0 (value) or 1 (first derivative), got {nu!r}")
        where = self.knots.locate(t)
        with np.errstate(over="ignore", invalid="ignore"):  # overflow: ValueError below
            if nu == 0:
                return self._wrap(KeyTimes.finite(self._value(where), "value"))
            rate = self._rate(where)
            return KeyTimes.finite(rate * _column(where.inside, rate.ndim), "derivative")

    def _value(self, where: Segments) -> np.ndarray:
        raise NotImplementedError

    def _rate(self, where: Segments) -> np.ndarray:
        raise NotImplementedError

    def _wrap(self, value: np.ndarray) -> Any:
        return value


class LinearSpline(Spline):
    """Straight lines between keys: continuous, with a kink (a jump in slope) at every key.

    >>> spline = LinearSpline([0.0, 2.0, 1.0], times=[0.0, 1.0, 3.0])
    >>> spline.evaluate([0.5, 2.0, 9.0])        # after the last key: held
    array([1. , 1.5, 1. ])
    >>> spline.evaluate([0.5, 2.0, 9.0], nu=1)
    array([ 2. , -0.5,  0. ])
    """

    def __init__(self, values: ArrayLike, times: ArrayLike | None = None) -> None:
        self.values = _keys(values, "values")
        self.knots = KeyTimes(times, len(self.values))

    def _step(self, where: Segments) -> np.ndarray:
        return self.values[where.index + 1] - self.values[where.index]

    def _value(self, where: Segments) -> np.ndarray:
        step = self._step(where)
        return self.values[where.index] + _column(where.local, step.ndim) * step

    def _rate(self, where: Segments) -> np.ndarray:
        step = self._step(where)
        return step / _column(where.duration, step.ndim)


# Rows: coefficients of p0, p1, m0, m1 in the cubic Hermite segment, for u³, u², u, 1.
_HERMITE = np.array(
    [[2.0, -2.0, 1.0, 1.0], [-3.0, 3.0, -2.0, -1.0], [0.0, 0.0, 1.0, 0.0], [1.0, 0.0, 0.0, 0.0]]
)


class HermiteSpline(Spline):
    r"""Cubic Hermite spline: through every key with given slopes there (the one cubic of
    this module and of :mod:`qanim.keyframes`; chapters 06 and 09).

    On segment i, with ``u = (t − t_i) / h_i``, the outgoing slope :math:`m^+_i` of key i
    and the incoming slope :math:`m^-_{i+1}` of key i + 1:

    .. math:: p(u) = (2u^3 - 3u^2 + 1) p_i + (-2u^3 + 3u^2) p_{i+1}
              + (u^3 - 2u^2 + u)\, h_i m^+_i + (u^3 - u^2)\, h_i m^-_{i+1}

    It is C¹ at a key exactly when the slopes in and out agree there. The rules that choose
    the slopes: :func:`catmull_rom_tangents` (:class:`CatmullRomSpline`),
    :func:`tcb_tangents` (Kochanek–Bartels) and Bézier handles (:meth:`handles`).

    Parameters
    ----------
    values
        Keys ``(N, ...)``.
    times
        Key times (default ``0, 1, …``).
    tangents
        Incoming slopes per unit time at the keys, the shape of ``values``; default 0 at
        every key (the curve eases in and out of each key).
    out_tangents
        Outgoing slopes, the shape of ``values``; default ``tangents`` (C¹).
    """

    def __init__(
        self,
        values: ArrayLike,
        times: ArrayLike | None = None,
        tangents: ArrayLike | None = None,
        out_tangents: ArrayLike | None = None,
    ) -> None:
        self.values = _keys(values, "values")
        self.knots = KeyTimes(times, len(self.values))
        self.tangents = self._slopes(tangents, "tangents")
        self.out_tangents = self.tangents
        if out_tangents is not None:
            self.out_tangents = self._slopes(out_tangents, "out_tangents")

    def _slopes(self, given: ArrayLike | None, name: str) -> np.ndarray:
        if given is None:
            return frozen_copy(np.zeros_like(self.values))
        slopes = as_float_array(given, name)
        if slopes.shape != self.values.shape:
            raise ValueError(
                f"{name} must have the shape of values {self.values.shape}, got {slopes.shape}"
            )
        return frozen_copy(slopes)

    def handles(self) -> tuple[np.ndarray, np.ndarray]:
        """Bézier control points after and before each key: ``p_i ± h m / 3``.

        The handle after key i lies a third of the next segment along its outgoing slope;
        the one before key i a third of the previous segment back along its incoming slope
        (the end keys use their only segment). ``p_i``, after ``i``, before ``i + 1`` and
        ``p_{i+1}`` are the cubic Bézier control points of segment i.
        """
        h = _column(np.diff(self.times), self.values.ndim)
        after_h, before_h = np.concatenate([h, h[-1:]]), np.concatenate([h[:1], h])
        return (
            self.values + after_h * self.out_tangents / 3,
            self.values - before_h * self.tangents / 3,
        )

    def _combine(self, where: Segments, powers: list[np.ndarray]) -> np.ndarray:
        """The segment's four terms weighted by ``powers @ _HERMITE``."""
        i = where.index
        h = _column(where.duration, self.values.ndim - 1 + where.index.ndim)
        basis = np.stack(powers, -1) @ _HERMITE  # (..., 4): weights of p0, p1, m0, m1
        terms = (
            self.values[i],
            self.values[i + 1],
            h * self.out_tangents[i],
            h * self.tangents[i + 1],
        )
        return sum(_column(basis[..., k], x.ndim) * x for k, x in enumerate(terms))

    def _value(self, where: Segments) -> np.ndarray:
        u = where.local
        return self._combine(where, [u**3, u**2, u, np.ones_like(u)])

    def _rate(self, where: Segments) -> np.ndarray:
        u = where.local
        du = self._combine(where, [3 * u**2, 2 * u, np.ones_like(u), np.zeros_like(u)])
        return du / _column(where.duration, du.ndim)


def catmull_rom_tangents(values: ArrayLike, times: ArrayLike | None = None) -> np.ndarray:
    r"""Catmull–Rom's slopes at the keys ``(N, ...)``: from the neighbouring keys,

    .. math:: m_i = \frac{p_{i+1} - p_{i-1}}{t_{i+1} - t_{i-1}}

    one-sided (``(p_1 − p_0)/(t_1 − t_0)``) at the ends; the same slope in and out.
    """
    p = _keys(values, "values")
    knots = KeyTimes(times, len(p))
    s = _column(knots.times, p.ndim)
    # central differences inside, one-sided at the two ends (index i±1 clipped to the keys)
    after, before = np.r_[1 : len(p), len(p) - 1], np.r_[0, 0 : len(p) - 1]
    return KeyTimes.finite((p[after] - p[before]) / (s[after] - s[before]), "tangent")


class CatmullRomSpline(HermiteSpline):
    """Catmull–Rom: the Hermite spline with :func:`catmull_rom_tangents`.

    It passes through every key, is C¹, and reproduces a straight line exactly, even on
    unevenly spaced times.
    """

    def __init__(self, values: ArrayLike, times: ArrayLike | None = None) -> None:
        super().__init__(values, times, catmull_rom_tangents(values, times))


def key_times(times: ArrayLike, what: str) -> np.ndarray:
    """Strictly increasing, finite key times ``(N,)``, ``N ≥ 1``, read-only; duplicates
    named. ``what`` names the owner in the messages (e.g. ``"the value track"``)."""
    t = np.atleast_1d(as_float_array(times, f"{what} key times"))
    if t.ndim != 1:
        raise ValueError(f"{what} key times must be a flat sequence, got shape {t.shape}")
    if len(t) == 0:
        raise ValueError(f"{what} is empty: a track needs at least one key")
    same = np.flatnonzero(np.diff(t) == 0)
    if len(same):
        i = int(same[0])
        raise ValueError(f"{what} has two keys at time {t[i]:g} (keys {i} and {i + 1})")
    if np.any(np.diff(t) < 0):
        raise ValueError(f"{what} key times must increase, got {t}")
    return frozen_copy(t)


def tcb_parameter(value: ArrayLike, n: int, name: str) -> np.ndarray:
    """A TCB parameter ``(n,)``: one number for every key, or one per key, each in [−1, 1]."""
    a = as_float_array(value, name)
    if a.ndim > 1 or (a.ndim == 1 and a.shape != (n,)):
        raise ValueError(f"{name} must be one number or one per key ({n}), got shape {a.shape}")
    if np.any(np.abs(a) > 1):
        raise ValueError(f"{name} must lie in [−1, 1], got {a}")
    return np.broadcast_to(a, (n,)).copy()


def _one_sided(p: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Kochanek–Bartels' chords before and after each key ``(N, ...)``, per unit time.

    The differences ``p_i − p_{i−1}`` and ``p_{i+1} − p_i``, each divided by the mean
    duration ``(h_{i−1} + h_i)/2`` of the two segments: their adjustment for uneven
    spacing, which makes the plain average the non-uniform Catmull–Rom slope
    ``(p_{i+1} − p_{i−1})/(t_{i+1} − t_{i−1})``; for even times these are the two segments'
    slopes. At the ends the missing segment copies the existing one.
    """
    shape = (-1,) + (1,) * (p.ndim - 1)
    h = np.diff(times)
    mean = (0.5 * np.r_[h[0], h] + 0.5 * np.r_[h, h[-1]]).reshape(shape)
    step = np.diff(p, axis=0)
    return np.concatenate([step[:1], step]) / mean, np.concatenate([step, step[-1:]]) / mean


def tcb_tangents(
    values: ArrayLike,
    times: ArrayLike,
    tension: ArrayLike = 0.0,
    continuity: ArrayLike = 0.0,
    bias: ArrayLike = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    r"""Kochanek–Bartels incoming and outgoing slopes at each key (per unit time), for
    :class:`HermiteSpline` ``(values, times, incoming, outgoing)``.

    With the chords before and after key i over the mean duration of its two segments,
    :math:`d_- = 2 (p_i - p_{i-1}) / (h_{i-1} + h_i)`, :math:`d_+ = 2 (p_{i+1} - p_i) /
    (h_{i-1} + h_i)` (Kochanek and Bartels' adjustment for unevenly spaced keys; for even
    times, the slopes of the two segments):

    .. math::
        m^{in}_i  &= \tfrac{(1-T)(1-C)(1+B)}{2} d_- + \tfrac{(1-T)(1+C)(1-B)}{2} d_+ \\
        m^{out}_i &= \tfrac{(1-T)(1+C)(1+B)}{2} d_- + \tfrac{(1-T)(1-C)(1-B)}{2} d_+

    Tension T → 1 shortens the tangents (tighter, 0 slope at 1); continuity C ≠ 0 makes
    in and out differ (a corner); bias B > 0 leans on the segment before ("overshoot"),
    B < 0 on the one after. T = C = B = 0 is Catmull–Rom, ``(p_{i+1} − p_{i−1}) /
    (t_{i+1} − t_{i−1})``, on even and uneven times alike (chapter 09).
    """
    values = as_float_array(values, "values")
    times = key_times(times, "the TCB")
    if values.ndim == 0 or len(values) != len(times) or len(times) < 2:
        raise ValueError(f"expected N ≥ 2 values for {len(times)} key times, got {values.shape}")
    before, after = _one_sided(values, times)
    shape = (-1,) + (1,) * (values.ndim - 1)
    t, c, b = (
        tcb_parameter(x, len(times), name).reshape(shape)
        for x, name in ((tension, "tension"), (continuity, "continuity"), (bias, "bias"))
    )
    incoming = (1 - t) * ((1 - c) * (1 + b) * before + (1 + c) * (1 - b) * after) / 2
    outgoing = (1 - t) * ((1 + c) * (1 + b) * before + (1 - c) * (1 - b) * after) / 2
    return incoming, outgoing


class BezierCurve(Spline):
    r"""One Bézier curve with the keys as control points (it passes through the first and
    last only), stretched over ``interval`` (default ``(0, N−1)``).

    .. math:: p(u) = \sum_k \binom{n}{k} (1-u)^{n-k} u^k\, p_k, \qquad
              u = \frac{t - t_0}{t_1 - t_0}

    evaluated by de Casteljau's construction (repeated linear interpolation).
    """

    def __init__(self, controls: ArrayLike, interval: ArrayLike | None = None) -> None:
        self.controls = _keys(controls, "controls")
        if interval is None:
            interval = (0.0, len(self.controls) - 1.0)
        self.knots = KeyTimes(interval, 2)

    def _casteljau(self, points: list[np.ndarray], where: Segments) -> np.ndarray:
        u = _column(where.local, where.local.ndim + self.controls.ndim - 1)
        while len(points) > 1:
            points = [(1 - u) * a + u * b for a, b in pairwise(points)]
        return np.broadcast_to(points[0], u.shape[: where.local.ndim] + self.controls.shape[1:])

    def _value(self, where: Segments) -> np.ndarray:
        return self._casteljau(list(self.controls), where)

    def _rate(self, where: Segments) -> np.ndarray:
        # the derivative of a degree-n Bézier is the degree-(n−1) one of n Δp, per unit u
        n = len(self.controls) - 1
        du = self._casteljau([n * (b - a) for a, b in pairwise(self.controls)], where)
        return du / _column(where.duration, du.ndim)
