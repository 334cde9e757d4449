"""hertz from Python: run vibration models and sweeps, get NumPy arrays.

    import hertz
    m = hertz.Model("models/gearbox_24dof.lua", defect="outer", speed_rpm=1500)
    r = m.run(t_end=1.0, settle=0.2, fs=20000)
    r.t, r["sensor"]                 # float64 arrays, bit-identical to `hertz run`
    ds = hertz.sweep("models/sweeps/paper_faults.yaml", out="data/pf", jobs=4)
    X, y = ds.arrays("sensor", label="fault")

The package wraps the C engine (hertz._core over include/hertz.h); see docs/python.md.
"""
import functools
import inspect
from typing import Tuple

import numpy as np

from . import _core
from . import dataset as _dataset
from ._args import ModelTypeError, _error, check_bool, check_callable, check_int, check_path, check_real, \
    check_seq
from ._core import HertzError, HertzIOError, ModelError, SolverError
from .dataset import Case, Dataset
from .model import Channel, Dof, Element, Model, Modes, Param, Result, StaticPoint

#: worker threads of a sweep at most (as ``hertz sweep --jobs``)
MAX_JOBS = 4096

__version__: str = _core.VERSION
#: Always True: every build has the dataset API (hertz.sweep).  Kept for scripts that test it.
HAS_DATASET: bool = True
#: Always True: every build has the linear analysis (Model.static, Model.modes).  Kept for
#: scripts that test it.
HAS_LINEAR: bool = True


def _signal(fn: str, x) -> np.ndarray:
    """x as a contiguous 1-D float64 array of at least 8 finite samples."""
    try:
        a = np.ascontiguousarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise _error(ModelTypeError, "%s: x must be a 1-D sequence of numbers (%s)" % (fn, e)) from None
    if a.ndim != 1:
        raise _error(ModelError, "%s: x must be 1-D, got shape %s" % (fn, a.shape))
    if len(a) < 8:
        raise _error(ModelError, "%s: a spectrum needs at least 8 samples, got %d" % (fn, len(a)))
    if not np.all(np.isfinite(a)):
        raise _error(ModelError, "%s: x holds NaN or infinite values (the first at index %d)"
                     % (fn, int(np.argmin(np.isfinite(a)))))
    return a


def spectrum(x, fs: float) -> Tuple[np.ndarray, np.ndarray]:
    """Single-sided amplitude spectrum (Hann window, a sinusoid of amplitude A peaks at A):
    returns ``(f, amplitude)``.  The engine's hz_amplitude_spectrum."""
    fs = check_real("spectrum", "fs", fs, 0.0, None, open_lo=True)
    df, amp = _core.spectrum(_signal("spectrum", x), fs)
    return np.arange(len(amp)) * df, amp


def envelope_spectrum(x, fs: float, band: Tuple[float, float] = (0.0, 0.0)) -> Tuple[np.ndarray, np.ndarray]:
    """Envelope spectrum: band-pass ``band`` (Hz, 0 <= lo < hi <= fs/2; hi = 0 means fs/2),
    magnitude of the analytic signal, amplitude spectrum of that envelope with its mean removed —
    ``(f, amplitude)``.  The engine's hz_envelope_spectrum."""
    fn = "envelope_spectrum"
    fs = check_real(fn, "fs", fs, 0.0, None, open_lo=True)
    lo, hi = check_seq(fn, "band", band, 2)
    lo = check_real(fn, "band[0]", lo, 0.0, fs / 2)
    hi = check_real(fn, "band[1]", hi, 0.0, fs / 2)
    if not lo < (hi if hi > 0 else fs / 2):
        raise _error(ModelError, "%s: band (%g, %g) Hz must have lo < hi (hi 0: fs/2 = %g Hz)"
                     % (fn, lo, hi, fs / 2))
    df, amp = _core.envelope_spectrum(_signal(fn, x), fs, lo, hi)
    return np.arange(len(amp)) * df, amp


@functools.wraps(_dataset.sweep)
def sweep(*args, **kwargs):
    fn = "sweep"
    b = inspect.signature(_dataset.sweep).bind(*args, **kwargs)
    a = b.arguments
    if "spec" in a and not isinstance(a["spec"], dict):
        from collections.abc import Mapping

        if not isinstance(a["spec"], Mapping):
            check_path(fn, "spec", a["spec"])
    if "out" in a:
        check_path(fn, "out", a["out"])
    if a.get("jobs") is not None:
        check_int(fn, "jobs", a["jobs"], 0, MAX_JOBS)  # 0: every core
    if "progress" in a and not isinstance(a["progress"], (bool, np.bool_)):
        check_callable(fn, "progress", a["progress"])
    if "dry_run" in a:
        check_bool(fn, "dry_run", a["dry_run"])
    if a.get("shard") is not None:
        i, n = check_seq(fn, "shard", a["shard"], 2)
        n = check_int(fn, "shard[1] (the count)", n, 1, 1 << 30)
        check_int(fn, "shard[0] (the index)", i, 0, n - 1)
    return _dataset.sweep(*args, **kwargs)


@functools.wraps(_dataset.merge)
def merge(out):
    return _dataset.merge(check_path("merge", "out", out))


@functools.wraps(_dataset.open_dataset)
def open_dataset(path):
    return _dataset.open_dataset(check_path("open_dataset", "path", path))


def solvers():
    """The engine's integrators, in the order of its table: a list of dicts with ``name`` (what
    ``Model.run(solver=...)``, ``hertz run --solver`` and a sweep's ``solver`` take), ``label``
    (the method, as the sidecar's ``solver.method`` names it) and the flags ``constraints``
    (integrates models with algebraic constraints), ``implicit`` and ``linsol`` (takes a
    ``linsol`` choice)."""
    return _core.solvers()


def element_types():
    """[(name, doc)] of the element types the engine knows."""
    return _core.element_types()


__all__ = ["Model", "Result", "Param", "Dof", "Channel", "Element", "HertzError", "ModelError",
           "ModelTypeError", "SolverError", "HertzIOError", "sweep", "merge", "open_dataset", "Dataset", "Case", "spectrum",
           "envelope_spectrum", "element_types", "solvers", "Modes", "StaticPoint", "HAS_DATASET", "HAS_LINEAR",
           "__version__"]
