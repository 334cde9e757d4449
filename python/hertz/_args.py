"""The checks of every argument of the public API, in one place.

Each checker takes the function's name (for the message), the argument's name and its value, and
returns the value converted (a bool, an int, a float, a str) or raises: a wrong type raises
:class:`ModelTypeError` (a :class:`hertz.ModelError` and a :class:`TypeError`), a value of the right
type but out of range, non-finite, with a NUL or not encodable raises :class:`hertz.ModelError`
(a :class:`ValueError`).  The messages read like the engine's: "Model.run: fs must be a finite
number > 0, got nan".  Nothing is coerced: ``"no"`` is not a bool, ``2.5`` is not a count, and
``True`` is neither a count nor a number.
"""
from __future__ import annotations

import math
import numbers
import os
from typing import Any, Optional, Sequence

import numpy as np

from ._core import ModelError


class ModelTypeError(ModelError, TypeError):
    """An argument of the wrong type (a :class:`hertz.ModelError` and a :class:`TypeError`)."""

    __module__ = "hertz"


def _error(cls, msg: str):
    e = cls(msg)
    e.code, e.file, e.line = 1, None, None
    return e


def _kind(v: Any) -> str:
    return type(v).__name__


def _show(v: Any) -> str:
    r = repr(v)
    return r if len(r) <= 80 else r[:77] + "..."


def check_bool(fn: str, name: str, v: Any) -> bool:
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    raise _error(ModelTypeError, "%s: %s must be True or False, got %s (%s)" % (fn, name, _show(v), _kind(v)))


def _num(x) -> str:
    return str(x) if isinstance(x, int) else "%g" % x


def _range_text(lo, hi, open_lo=False) -> str:
    lo = None if lo is None else _num(lo)
    hi = None if hi is None else _num(hi)
    if lo is None and hi is None:
        return ""
    if hi is None:
        return " %s %s" % (">" if open_lo else ">=", lo)
    if lo is None:
        return " <= %s" % (hi,)
    return " from %s to %s" % (lo, hi) if not open_lo else " > %s and <= %s" % (lo, hi)


def check_int(fn: str, name: str, v: Any, lo: Optional[int] = None, hi: Optional[int] = None) -> int:
    """A whole number lo..hi: an int (not a bool), or a float without a fraction."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Integral, numbers.Real)):
        raise _error(ModelTypeError, "%s: %s must be a whole number, got %s (%s)" % (fn, name, _show(v), _kind(v)))
    if not isinstance(v, numbers.Integral):
        f = float(v)
        if not (math.isfinite(f) and f == math.floor(f)):
            raise _error(ModelError, "%s: %s must be a whole number%s, got %s"
                         % (fn, name, _range_text(lo, hi), _show(v)))
        v = int(f)
    v = int(v)
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        raise _error(ModelError, "%s: %s must be a whole number%s, got %s" % (fn, name, _range_text(lo, hi), v))
    return v


def check_real(fn: str, name: str, v: Any, lo: Optional[float] = None, hi: Optional[float] = None,
               open_lo: bool = False) -> float:
    """A finite number (int or float, not a bool) with lo <= v <= hi (lo < v with open_lo)."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, numbers.Real):
        raise _error(ModelTypeError, "%s: %s must be a number, got %s (%s)" % (fn, name, _show(v), _kind(v)))
    try:
        f = float(v)
    except OverflowError:  # an int beyond the doubles
        f = math.inf
    ok = math.isfinite(f) and (lo is None or (f > lo if open_lo else f >= lo)) and (hi is None or f <= hi)
    if not ok:
        raise _error(ModelError, "%s: %s must be a finite number%s, got %s"
                     % (fn, name, _range_text(lo, hi, open_lo), _show(v)))
    return f


def check_str(fn: str, name: str, v: Any) -> str:
    """A str the engine can take: no NUL (C would cut it there), encodable as UTF-8."""
    if not isinstance(v, str):
        raise _error(ModelTypeError, "%s: %s must be a string, got %s (%s)" % (fn, name, _show(v), _kind(v)))
    if "\0" in v:
        raise _error(ModelError, "%s: %s holds a NUL character: %s" % (fn, name, _show(v)))
    try:
        v.encode("utf-8")
    except UnicodeEncodeError:
        raise _error(ModelError, "%s: %s is not valid text (it cannot be encoded as UTF-8): %s"
                     % (fn, name, _show(v))) from None
    return v


def check_path(fn: str, name: str, v: Any) -> str:
    """A file or folder name: str or os.PathLike of str, no NUL, encodable for the file system."""
    if not isinstance(v, (str, os.PathLike)):
        raise _error(ModelTypeError, "%s: %s must be a path (str or os.PathLike), got %s (%s)"
                     % (fn, name, _show(v), _kind(v)))
    p = os.fspath(v)
    if not isinstance(p, str):
        raise _error(ModelTypeError, "%s: %s must be a str path, got %s" % (fn, name, _kind(p)))
    if "\0" in p:
        raise _error(ModelError, "%s: %s holds a NUL character: %s" % (fn, name, _show(p)))
    if p == "":
        raise _error(ModelError, "%s: %s is empty" % (fn, name))
    try:
        os.fsencode(p)
    except UnicodeEncodeError:
        raise _error(ModelError, "%s: %s cannot be encoded for the file system: %s" % (fn, name, _show(p))) from None
    return p


def check_seq(fn: str, name: str, v: Any, n: Optional[int] = None) -> Sequence[Any]:
    """A list or tuple (not a str, a dict or a set); of exactly n entries when n is given."""
    if isinstance(v, np.ndarray) and v.ndim == 1:
        v = list(v)
    if not isinstance(v, (list, tuple)):
        raise _error(ModelTypeError, "%s: %s must be a list or tuple, got %s (%s)" % (fn, name, _show(v), _kind(v)))
    if n is not None and len(v) != n:
        raise _error(ModelError, "%s: %s must have %d entries, got %d" % (fn, name, n, len(v)))
    return v


def check_mapping(fn: str, name: str, v: Any):
    from collections.abc import Mapping

    if not isinstance(v, Mapping):
        raise _error(ModelTypeError, "%s: %s must be a dict, got %s (%s)" % (fn, name, _show(v), _kind(v)))
    return v


def check_callable(fn: str, name: str, v: Any):
    if not callable(v):
        raise _error(ModelTypeError, "%s: %s must be callable, got %s (%s)" % (fn, name, _show(v), _kind(v)))
    return v
