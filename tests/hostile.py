"""Hostile input for the public functions, and what they may give back.

``anything()`` draws arrays of random shapes (empty ones included) and dtypes (float64,
float32, float16, int, bool, complex with and without an imaginary part, str), with NaN,
±inf, ±1e±300 and ±0 among ordinary values; numbers (also Python ints beyond float64 and
complex); and junk: text, bytes, None, booleans, ragged lists, dicts, plain objects.
``attempt`` runs a call: it may raise only the documented ``ValueError``/``TypeError``
(then ``None``), else its result must be finite real numbers; any other exception or any
warning (numpy's ``ComplexWarning`` for a dropped imaginary part, an overflow's
``RuntimeWarning``) fails the test. Each test then checks that the result is right.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from hypothesis.extra.numpy import arrays

from qanim import Quaternion, euler

SPECIAL = [np.nan, np.inf, -np.inf, 1e300, -1e300, 1e-300, -1e-300, 0.0, -0.0, 1.0, -2.5, 7.0]
FLOATS = st.one_of(st.sampled_from(SPECIAL), st.floats(-10, 10), st.floats())
NUMBERS = st.one_of(
    FLOATS,
    st.integers(-9, 9),
    st.integers(-(10**400), 10**400),
    st.complex_numbers(allow_nan=True),
)
ODD = st.one_of(
    st.sampled_from([None, True, False, "", "1", "1.0", "x", "abc", b"1", 1j, {}, object()]),
    st.sampled_from([[1, [2, 3]], [1.0, [2.0]], [None, 0, 0, 0], [1, "2", 3]]),  # ragged, mixed
    st.text(max_size=3),
)
ANY_SHAPE = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4)


def shapes(last: int | None = None) -> st.SearchStrategy[tuple[int, ...]]:
    """Any shape, or ``(..., last)`` with up to two leading axes of 0 to 4 (e.g. 4: quaternions)."""
    if last is None:
        return ANY_SHAPE
    return st.lists(st.integers(0, 4), max_size=2).map(lambda lead: (*lead, last))


def _cast(dtype: type) -> Callable[[np.ndarray], np.ndarray]:
    def cast(array: np.ndarray) -> np.ndarray:
        with np.errstate(over="ignore"):  # 1e300 → inf in float32: wanted
            return array.astype(dtype)

    return cast


def arrays_of(shape: st.SearchStrategy[tuple[int, ...]]) -> st.SearchStrategy[np.ndarray]:
    """Arrays of the given shapes: finite floats at any scale, ordinary floats, floats with
    the special values (also as float32, float16 and complex with zero imaginary part),
    ints, complex, booleans and strings (not huge ints: a shape argument would allocate them)."""
    special = hnp.arrays(np.float64, shape, elements=FLOATS)
    scaled = st.tuples(
        hnp.arrays(np.float64, shape, elements=st.floats(-1, 1)),
        st.sampled_from([1e-300, 1e-150, 1.0, 1e150, 1e300]),
    )
    return st.one_of(
        scaled.map(lambda pair: pair[0] * pair[1]),
        hnp.arrays(np.float64, shape, elements=st.floats(-10, 10)),
        special,
        special.map(_cast(np.float32)),
        special.map(_cast(np.float16)),
        special.map(_cast(np.complex128)),
        hnp.arrays(np.int64, shape, elements=st.integers(-9, 9)),
        hnp.arrays(np.complex128, shape, elements=st.complex_numbers(max_magnitude=10)),
        hnp.arrays(np.bool_, shape),
        hnp.arrays("<U3", shape, elements=st.sampled_from(["1", "x", "", "nan"])),
    )


def anything(last: int | None = None) -> st.SearchStrategy[Any]:
    """Arrays (of shape ``(..., last)`` or any shape), numbers, junk, and lists of these."""
    return st.one_of(
        arrays_of(shapes(last)),
        arrays_of(ANY_SHAPE),
        NUMBERS,
        ODD,
        st.lists(st.one_of(NUMBERS, ODD), max_size=5),
    )


def has_imaginary(value: Any) -> bool:
    """Whether ``value`` holds a complex number with a non-zero imaginary part."""
    if isinstance(value, np.ndarray):
        return np.iscomplexobj(value) and bool(np.any(np.nan_to_num(value.imag) != 0))
    items = value if isinstance(value, list) else [value]
    return any(isinstance(v, complex) and v.imag != 0 for v in items)


def assert_finite(result: Any) -> None:
    """Every number in ``result`` — an array, a number, a ``Quaternion`` (its ``.array``) or a
    tuple or list of these — is a finite real number; other objects (text, a ``Skeleton``)
    are left to the test."""
    if isinstance(result, tuple | list):
        for item in result:
            assert_finite(item)
        return
    array = getattr(result, "array", result)
    if isinstance(array, np.ndarray | np.generic | int | float | complex):
        array = np.asarray(array)
        assert array.dtype.kind in "biuf", f"a result of dtype {array.dtype}: {array!r}"
        assert np.all(np.isfinite(array)), f"a non-finite result {array!r}"


def attempt(call: Callable[..., Any], *args: Any) -> Any:
    """``call(*args)``, or ``None`` if it raised ``ValueError`` or ``TypeError``.

    Any other exception, and any warning but the documented ``euler.GimbalLockWarning``
    (e.g. numpy's ``ComplexWarning``: an imaginary part silently dropped), fails the test,
    and so does a result that is ``None`` or not finite (see ``assert_finite``).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.simplefilter("ignore", euler.GimbalLockWarning)
        try:
            result = call(*args)
        except (ValueError, TypeError):
            return None
    assert result is not None, "returned None instead of a result or a ValueError/TypeError"
    assert_finite(result)
    return result


# ---- what a caller passes in, and bad numbers ---------------------------------------------------


@st.composite
def caller_arrays(draw: st.DrawFn, width: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """A caller's own float64 arrays: increasing key times ``(n,)`` and values ``(n, width)``,
    ``n`` from 2 to 6 (for quaternion keys, width 4)."""
    steps = draw(st.lists(st.floats(0.01, 10.0), min_size=1, max_size=5))
    times = np.cumsum(np.r_[draw(st.floats(-10.0, 10.0)), steps])
    values = draw(hnp.arrays(np.float64, (len(times), width), elements=st.floats(0.1, 10.0)))
    return times, values


def assert_keeps_copies(
    build: Callable[..., Any], probe: Callable[[Any], Any], *arrays: np.ndarray
) -> None:
    """``build(*arrays)`` leaves the caller's arrays theirs: they stay writable, and editing
    them in place afterwards (reversed and shifted: times no longer increase) changes nothing
    that ``probe`` reads from what was built."""
    made = build(*arrays)
    seen = probe(made)
    for array in arrays:
        assert array.flags.writeable, "building froze the caller's array"
        array[...] = 1.0 - array[::-1]
    after = probe(made)
    for old, new in zip(seen, after, strict=True):
        np.testing.assert_array_equal(
            np.asarray(getattr(new, "array", new)), np.asarray(getattr(old, "array", old))
        )


BAD_NUMBERS = st.sampled_from(
    [np.nan, np.inf, -np.inf, True, False, "1", None, 1j, [1.0, 2.0], np.float64("nan")]
)
"""Numbers no numeric argument accepts: NaN, ±inf, booleans, text, None, complex, a list."""


def assert_names(call: Callable[[], Any], name: str) -> None:
    """``call()`` raises a ``ValueError`` or ``TypeError`` whose message names ``name``."""
    try:
        call()
    except (ValueError, TypeError) as error:
        assert name in str(error), f"{name!r} is not named in: {error}"
    else:
        raise AssertionError(f"a bad {name} was accepted")


# ---- quaternion and Euler input: near-valid shapes with extreme values, and junk ----------------

_ANY_SHAPES = st.one_of(
    st.sampled_from([(), (4,), (3,), (3, 3), (0,), (0, 4), (2, 4), (2, 3), (2, 3, 3), (5,)]),
    st.lists(st.integers(0, 4), max_size=3).map(tuple),
)

EXTREME = [1e300, -1e300, 1e-300, 0.0, -0.0, 1e155, 1e-160, 709.0, 1e16]
finite_floats = st.one_of(st.sampled_from(EXTREME), st.floats(-10, 10), st.floats(-1e308, 1e308))
right_shapes = st.sampled_from([(), (4,), (3,), (3, 3), (2, 4), (2, 3), (2, 3, 3), (0, 4), (0, 3)])
hostile = st.one_of(
    right_shapes.flatmap(lambda shape: arrays(np.float64, shape, elements=finite_floats)),
    right_shapes.flatmap(lambda shape: arrays(np.float64, shape, elements=st.floats(-4, 4))),
    st.integers(1, 3).map(lambda n: Quaternion.random(n, rng=n).to_matrix()),
    arrays_of(_ANY_SHAPES),
    arrays_of(_ANY_SHAPES).map(lambda a: a.tolist()),
    _ANY_SHAPES.flatmap(lambda shape: arrays(np.int64, shape)),  # up to ±9.2e18
    st.sampled_from(
        [None, "abc", "1.0", b"1", True, 1j, 10**400, [10**400, 0, 0, 0], [[1, 2], [3]],
         [1, "2", 3], object(), [None, 0, 0, 0], 7, -2.5, [0.1, 0.2, 0.3], [1, 0, 0, 0]]
    ),
)
quaternion_shapes = st.sampled_from([(4,), (2, 4), (0, 4), (3, 1, 4)])
quaternion_like = st.one_of(
    quaternion_shapes.flatmap(lambda shape: arrays(np.float64, shape, elements=finite_floats)),
    quaternion_shapes.flatmap(lambda shape: arrays(np.float64, shape, elements=st.floats(-2, 2))),
    hostile,
)
orders = st.one_of(st.sampled_from(euler.ORDERS), st.sampled_from(["xyz", "XXY", "XY", "", 3]))


def finite(value: object) -> None:
    """Every array in ``value`` (a Quaternion, an array or a tuple of them) is finite."""
    if isinstance(value, tuple):
        for v in value:
            finite(v)
        return
    array = value.array if isinstance(value, Quaternion) else np.asarray(value)
    assert array.dtype.kind in "fb", array.dtype
    assert np.isfinite(array).all(), array


def is_rotation(q: Quaternion) -> None:
    """Unit quaternions whose matrices are rotations."""
    finite(q)
    np.testing.assert_allclose(q.norm(), 1.0, atol=1e-12)
    r = q.to_matrix()
    identity = np.broadcast_to(np.eye(3), r.shape)
    np.testing.assert_allclose(np.swapaxes(r, -1, -2) @ r, identity, atol=1e-12)


def survive(call, check=finite) -> None:
    """``call()`` raises ValueError/TypeError (no other exception, no warning but the
    documented GimbalLockWarning: see ``attempt``), or returns something ``check`` accepts."""
    result = attempt(call)
    if result is not None:
        check(result)
