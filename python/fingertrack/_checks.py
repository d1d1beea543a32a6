"""Argument checks shared by the Python layer (private): typed errors naming the bad value.

The checks are written for the common case first (a plain ``int`` or ``float`` costs one
``type(x) is ...`` test); the slower work (formatting, numpy types) only runs for other
values.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np

from fingertrack.errors import InvalidInputError, InvalidInputTypeError

__all__ = ["check_index", "check_int_range", "first_too_large", "short_repr"]


def short_repr(x: Any, limit: int = 40) -> str:
    """``repr(x)``, shortened to about `limit` characters for huge values (an integer with
    hundreds of digits keeps its first and last digits and says how many there are).

    Examples
    --------
    >>> short_repr(12)
    '12'
    >>> short_repr(10**400)
    '1000000000000000...0000000000 (401 digits)'
    >>> short_repr(Fraction(10**400, 3))
    'Fraction(1000000000000000...0000000000 (401 digits), 3)'
    """
    try:
        text = repr(x)
    except Exception:  # a broken __repr__ must not hide the real error
        return f"<{type(x).__name__} object>"
    if len(text) <= limit:
        return text
    if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
        digits = len(text.lstrip("-"))
        return f"{text[:16]}...{text[-10:]} ({digits} digits)"
    if isinstance(x, Fraction):
        return f"Fraction({short_repr(x.numerator)}, {short_repr(x.denominator)})"
    return f"{text[:24]}...{text[-10:]} ({len(text)} characters)"


def check_index(i: Any, what: str) -> int:
    """`i` as an ``int``: plain ints and numpy integers; anything else (bools, floats, even
    ``1.0``, strings, None) is an :class:`InvalidInputTypeError` naming the value. The range
    is the caller's to check.

    Examples
    --------
    >>> check_index(np.int32(2), "edge index")
    2
    >>> check_index(1.5, "edge index")
    Traceback (most recent call last):
    ...
    fingertrack.errors.InvalidInputTypeError: edge index must be an integer, got 1.5 (float)
    """
    if type(i) is int:
        return i
    if isinstance(i, (int, np.integer)) and not isinstance(i, (bool, np.bool_)):
        return int(i)
    raise InvalidInputTypeError(
        f"{what} must be an integer, got {short_repr(i)} ({type(i).__name__})"
    )


def check_int_range(x: Any, what: str, lo: int, hi: int) -> int:
    """`x` as an ``int`` in ``[lo, hi]`` (:func:`check_index`'s types), else an
    :class:`InvalidInputError` naming the value and the range.

    Examples
    --------
    >>> check_int_range(2**64, "budget", 0, 2**64 - 1)
    Traceback (most recent call last):
    ...
    fingertrack.errors.InvalidInputError: budget must lie in [0, 18446744073709551615], got ...
    """
    k = check_index(x, what)
    if not lo <= k <= hi:
        raise InvalidInputError(f"{what} must lie in [{lo}, {hi}], got {short_repr(k)}")
    return k


def first_too_large(x: Any) -> Any:
    """The first number in `x` (a number or nested sequences of numbers) that ``float()``
    cannot convert for its size (an ``int`` or a ``Fraction`` beyond the float64 range), or
    `x` itself if there is none (for the error message of an ``OverflowError``).

    Examples
    --------
    >>> first_too_large([1, [2, 10**400]]) == 10**400
    True
    """
    stack = [x]
    while stack:
        v = stack.pop()
        if isinstance(v, (list, tuple)):
            stack.extend(reversed(v))
            continue
        try:
            float(v)
        except OverflowError:
            return v
        except (TypeError, ValueError):
            continue
    return x
