"""Models and runs: hertz.Model, hertz.Result and the records they hand out."""
from __future__ import annotations

import math
import numbers
import os
import tempfile
from typing import Any, Dict, Iterable, Iterator, List, Mapping, NamedTuple, Optional, Sequence, Union

import numpy as np

from . import _core
from ._args import check_bool, check_int, check_mapping, check_path, check_real, check_seq, check_str
from ._core import ModelError

PathLike = Union[str, "os.PathLike[str]"]

ATOL_KINDS = ("displacement", "angle", "velocity", "angular_velocity", "multiplier")
#: |mesh_angle_deg| at most this (as ``--mesh-angle``): a million turns
MAX_ANGLE_DEG = 3.6e8
#: the engine's bounds of the linear analyses' counts (as ``--samples``, ``--count``)
MAX_SAMPLES = 1000000
MAX_STEPS = 2 ** 53


class Param(NamedTuple):
    """A declared model parameter (``param{}`` in the model file)."""

    name: str
    value: Any          #: the value used: float, str or bool
    default: Any        #: the declared default, same type
    unit: str           #: "" when dimensionless
    doc: str
    type: str           #: "number", "string" or "bool"
    choices: Optional[List[str]]  #: allowed strings, or None
    min: float          #: allowed range of a number (-inf/inf when not declared)
    max: float
    overridden: bool    #: True when set by a keyword argument


class Dof(NamedTuple):
    """A mechanical degree of freedom."""

    name: str           #: "pinion.theta"
    kind: str           #: "displacement" (m) or "angle" (rad)
    mass: float         #: kg, or kg m^2 for angles
    q0: float           #: initial displacement
    v0: float           #: initial velocity
    element: Optional[str]  #: the element (body) that created it


class Channel(NamedTuple):
    """An output channel of the model."""

    name: str
    unit: str
    kind: str           #: displacement, velocity, acceleration, element or energy


class Element(NamedTuple):
    """An element instance of the compiled model."""

    name: str
    type: str           #: the element type (Lua constructor name)
    source: str         #: "file.lua:12" where it was declared
    dofs: List[str]     #: the DOFs it couples
    outputs: List[tuple]  #: [(output, unit)]


def _param_value(kind: str, text: str) -> Any:
    if kind == "number":
        return float(text)
    if kind == "bool":
        return text == "true"
    return text


def _as_set_text(name: str, value: Any) -> str:
    """A keyword argument as the text `--set name=text` would carry (the engine checks the value
    against the declaration: its type, range and choices)."""
    check_str("Model", "a parameter name", name)
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))  # shortest text that reads back to the same double
    if isinstance(value, str):
        return check_str("Model", "parameter %s" % name, value)
    from ._args import ModelTypeError, _error

    raise _error(ModelTypeError, "Model: parameter %s expects a number, a string or a bool, got %r (%s)"
                 % (name, value, type(value).__name__))


def _metadata_dict(rows) -> Dict[str, Dict[str, Any]]:
    out: Dict[str, Dict[str, Any]] = {}
    for elem, key, text, value, unit in rows:
        out.setdefault(elem, {})[key] = text if text is not None else (
            {"value": value, "unit": unit} if unit else value)
    return out


def _freqs(rows) -> Dict[str, Dict[str, float]]:
    """Characteristic frequencies (Hz) per element: what `hertz freqs` prints."""
    out: Dict[str, Dict[str, float]] = {}
    for elem, key, text, value, unit in rows:
        if text is None and unit == "Hz":
            out.setdefault(elem, {})[key] = value
    return out


class StaticPoint(NamedTuple):
    """The operating point (:meth:`Model.static`): displacements and velocities by DOF name, the
    mean element outputs by "element.output" (mesh force, bearing loads), and how it converged."""
    q: Dict[str, float]
    v: Dict[str, float]
    outputs: Dict[str, float]
    iterations: int
    residual: float
    reference_dof: Optional[str]
    net_load: float


class Modes(NamedTuple):
    """The modes at the operating point (:meth:`Model.modes`), lowest first."""
    frequency_hz: np.ndarray  # (nmode,)
    damping_ratio: np.ndarray  # (nmode,)
    multiplicity: np.ndarray  # (nmode,) size of each mode's degenerate set
    shape: np.ndarray  # (nmode, ndof), largest entry +1
    strain: np.ndarray  # (nmode, nelem) share of each element in the modal strain energy
    kinetic: np.ndarray  # (nmode, nelem) share of each body in the modal kinetic energy
    dofs: List[str]
    elements: List[str]
    rigid: int  # rigid-body roots excluded


class Model:
    """A compiled hertz model.

    ``Model(path, **params)`` runs the Lua model file with the keyword arguments as parameter
    overrides, exactly as ``hertz run PATH --set NAME=VALUE`` does: an unknown name, a value of the
    wrong type, outside its range or not among its choices raises :class:`hertz.ModelError` with
    the engine's message (the same text the CLI prints) and its ``file`` and ``line``.

    >>> m = hertz.Model("models/gearbox_24dof.lua", defect="outer", speed_rpm=1500)
    >>> r = m.run(t_end=0.1, settle=0.05, fs=20000)
    >>> r["sensor"].shape
    (2000,)

    A Model is immutable and may be run from several threads at once; each run has its own data.
    """

    def __init__(self, path: PathLike, **params: Any) -> None:
        self._path = check_path("Model", "path", path)
        self._overrides = {k: _as_set_text(k, v) for k, v in params.items()}
        self._core = _core.Model(self._path, list(self._overrides.items()))
        info = self._core.info()
        self._info = info
        self._channels = [Channel(*c) for c in self._core.channels()]
        self._chan_index = {c.name: i for i, c in enumerate(self._channels)}

    # ---- what the model is ---------------------------------------------------------------------
    @property
    def path(self) -> str:
        """The model file, as given."""
        return self._path

    @property
    def name(self) -> str:
        """The model's name (``model "..."`` in the file)."""
        return self._info["name"]

    @property
    def params(self) -> Dict[str, Param]:
        """The declared parameters in declaration order: name -> :class:`Param`."""
        out = {}
        for (name, kind, value, default, unit, doc, choices, mn, mx, over) in self._core.params():
            out[name] = Param(name, _param_value(kind, value), _param_value(kind, default), unit, doc,
                              kind, choices.split("|") if choices else None, mn, mx, over)
        return out

    @property
    def dofs(self) -> List[Dof]:
        """The mechanical DOFs, in state order."""
        return [Dof(*d) for d in self._core.dofs()]

    @property
    def channels(self) -> List[Channel]:
        """The channels a run records, in column order of the CLI's data file."""
        return list(self._channels)

    @property
    def elements(self) -> List[Element]:
        """The element instances."""
        return [Element(*e) for e in self._core.elements()]

    @property
    def nstate(self) -> int:
        """Number of states: 2 * DOFs + constraint multipliers."""
        return self._info["nstate"]

    @property
    def defaults(self) -> Dict[str, float]:
        """The model's simulation{} defaults: t_end, settle, fs (0 when not given)."""
        return {k: self._info[k] for k in ("t_end", "settle", "fs")}

    def freqs(self) -> Dict[str, Dict[str, float]]:
        """Characteristic frequencies (Hz) of every bearing and mesh at the model's initial speeds
        — the table `hertz freqs` prints: ``{"bearing1": {"BPFO": 87.5, ...}, "mesh": {...}}``."""
        return _freqs(self._core.metadata())

    def metadata(self) -> Dict[str, Dict[str, Any]]:
        """Every element's metadata at the model's initial speeds."""
        return _metadata_dict(self._core.metadata())

    def with_params(self, **params: Any) -> Model:
        """A new Model from the same file with these parameters changed (others kept)."""
        merged: Dict[str, Any] = dict(self._overrides)
        merged.update(params)
        return Model(self._path, **merged)

    # ---- running -------------------------------------------------------------------------------
    def run(self, t_end: Optional[float] = None, settle: Optional[float] = None,
            fs: Optional[float] = None, channels: Optional[Union[str, Sequence[str]]] = None,
            rtol: Optional[float] = None, solver: Optional[str] = None, linsol: Optional[str] = None,
            atol: Optional[Mapping[str, float]] = None, max_steps: Optional[int] = None,
            fd_jacobian: bool = False) -> Result:
        """Integrate the model; returns a :class:`Result`.

        The arguments are those of ``hertz run`` (None: the model's simulation{} defaults, else
        1 s, 0 s, 10 kHz; cvode + klu; rtol 1e-6):

        t_end:    recorded duration, s          settle:  simulated before recording, s
        fs:       sample rate, Hz               channels: names to keep (default: all)
        rtol:     relative tolerance            solver:  an integrator, as hertz.solvers() lists
        linsol:   "klu", "dense", "klu-full"    atol:    {kind: value}, kinds as --atol
                  or "lapack"
        max_steps: per output interval          fd_jacobian: finite-difference Jacobian (dense)

        With the same settings the samples are bit-identical to ``hertz run``.  The GIL is released
        while integrating; Ctrl-C raises KeyboardInterrupt at the next output sample.
        """
        fn = "Model.run"
        sel = None
        if channels is not None:
            names = [channels] if isinstance(channels, str) else check_seq(fn, "channels", channels)
            sel = []
            for c in names:
                check_str(fn, "a channel name", c)
                if c not in self._chan_index:
                    raise _model_error("the model has no channel '%s' (it has: %s)"
                                       % (c, ", ".join(self._chan_index)), self._path)
                if self._chan_index[c] in sel:
                    raise _model_error("%s: channel '%s' is given twice" % (fn, c), None)
                sel.append(self._chan_index[c])
        at = None
        if atol is not None:
            at = [0.0] * len(ATOL_KINDS)
            for k, v in check_mapping(fn, "atol", atol).items():
                check_str(fn, "an atol kind", k)
                if k not in ATOL_KINDS:
                    raise _model_error("atol: unknown kind '%s' (use %s)" % (k, ", ".join(ATOL_KINDS[:4])),
                                       None)
                at[ATOL_KINDS.index(k)] = check_real(fn, "atol[%r]" % k, v, 0.0, None, open_lo=True)
        for k, v in (("solver", solver), ("linsol", linsol)):
            if v is not None:
                check_str(fn, k, v)  # the engine checks the name
        kw: Dict[str, Any] = dict(solver=solver, linsol=linsol, atol=at, channels=sel,
                                  # a whole number that fits the engine's count; its bound (>= 1)
                                  # is the engine's (hz_options_check)
                                  max_steps=None if max_steps is None else check_int(fn, "max_steps", max_steps,
                                                                                     None, MAX_STEPS),
                                  fd_jacobian=check_bool(fn, "fd_jacobian", fd_jacobian))
        for k, v in (("t_end", t_end), ("settle", settle), ("fs", fs), ("rtol", rtol)):
            # finite here; the ranges and the sample limit are the engine's (hz_options_check)
            kw[k] = math.nan if v is None else check_real(fn, k, v)
        return Result(self, self._core.run(**kw))

    # ---- the operating point and its modes (include/hertz_linear.h, physics.md 14) ----------------
    def static(self, samples: Optional[int] = None, mesh_angle_deg: Optional[float] = None) -> "StaticPoint":
        """The operating point under the model's loads, as ``hertz static`` finds it.

        The static equilibrium about the nominal speeds (KINSOL on the analytic Jacobian), with
        forces averaged over one revolution of the slowest shaft (``samples`` configurations,
        default 1024), or frozen with the drive turned by ``mesh_angle_deg``.  Raises
        :class:`SolverError` where no equilibrium exists (a free body under a net load).
        """
        samples, angle = _point_args("Model.static", samples, mesh_angle_deg)
        r = self._core.static(samples=samples, mesh_angle=angle)
        names = [d.name for d in self.dofs]
        outs = [(e.name, o) for e in self.elements for (o, _u) in e.outputs]
        return StaticPoint(dict(zip(names, r["q"])), dict(zip(names, r["v"])),
                           {"%s.%s" % eo: float(x) for eo, x in zip(outs, r["outputs"])},
                           r["iterations"], r["residual"], r["reference_dof"] or None, r["net_load"])

    def modes(self, count: int = 0, samples: Optional[int] = None,
              mesh_angle_deg: Optional[float] = None) -> "Modes":
        """Natural frequencies, damping ratios, mode shapes and energy shares, as ``hertz modes``.

        Linearised at the static operating point (mean mesh stiffness, or frozen at
        ``mesh_angle_deg``); ``count`` lowest modes (0: all).  Arrays are NumPy: ``frequency_hz``
        (nmode,), ``shape`` (nmode x ndof, columns in ``dofs`` order), ``strain`` and ``kinetic``
        (nmode x nelem, the share of each element, columns in ``elements`` order).
        """
        samples, angle = _point_args("Model.modes", samples, mesh_angle_deg)
        count = check_int("Model.modes", "count", count, 0, MAX_SAMPLES)
        r = self._core.modes(count=count, samples=samples, mesh_angle=angle)
        return Modes(r["frequency_hz"], r["damping_ratio"], r["multiplicity"].astype(int), r["shape"],
                     r["strain"], r["kinetic"], [d.name for d in self.dofs], [e.name for e in self.elements],
                     r["rigid"])

    def __reduce__(self):
        # pickled as its file and overrides (for multiprocessing): recompiled on the other side
        return (_rebuild, (self._path, dict(self._overrides)))

    def __repr__(self) -> str:
        over = ", ".join("%s=%s" % kv for kv in self._overrides.items())
        return "<hertz.Model %s (%s): %d DOFs, %d elements, %d channels%s>" % (
            self.name, self._path, self._info["ndof"], self._info["nelem"], len(self._channels),
            "; " + over if over else "")


def _point_args(fn: str, samples: Any, mesh_angle_deg: Any):
    """samples (None or 1..1e6) and the mesh angle in radians (None, or from degrees)."""
    if samples is not None:
        samples = check_int(fn, "samples", samples, 1, MAX_SAMPLES)
    angle = None
    if mesh_angle_deg is not None:
        angle = math.radians(check_real(fn, "mesh_angle_deg", mesh_angle_deg, -MAX_ANGLE_DEG, MAX_ANGLE_DEG))
    return samples, angle


def _rebuild(path: str, overrides: Dict[str, str]) -> Model:
    return Model(path, **overrides)


def _model_error(msg: str, file: Optional[str]) -> ModelError:
    e = ModelError(msg)
    e.code, e.file, e.line = 1, file, None
    return e


def _default_out(model_path: str, ext: str) -> str:
    base = os.path.basename(model_path)
    stem = base.rsplit(".", 1)[0] if "." in base else base
    return stem + ext


class Result:
    """One run: ``r.t`` (s) and ``r["sensor"]`` are float64 NumPy arrays of the same length.

    ``r.data`` is the (channels, samples) array whose rows ``r[name]`` are views; the arrays are
    read-only (copy them to modify), so that :meth:`to_csv` and :meth:`to_npy` always write what the
    engine computed.  ``r.meta`` is the sidecar's content as a dict, ``r.stats`` the solver
    statistics.
    """

    def __init__(self, model: Model, run: Any) -> None:
        self.model = model
        self._run = run
        self.t: np.ndarray = run.t
        self.data: np.ndarray = run.data
        self.t.flags.writeable = False
        self.data.flags.writeable = False
        self._names = [c[0] for c in run.channels]
        self._units = {c[0]: c[1] for c in run.channels}
        self._meta: Optional[Dict[str, Any]] = None

    @property
    def channels(self) -> List[str]:
        """The recorded channel names, in column order."""
        return list(self._names)

    @property
    def units(self) -> Dict[str, str]:
        """Channel name -> unit."""
        return dict(self._units)

    @property
    def options(self) -> Dict[str, Any]:
        """The solver settings used (solver, linsol, rtol, atol, t_end, settle, fs, max_steps)."""
        return self._run.options

    @property
    def stats(self) -> Dict[str, Any]:
        """Solver statistics: steps, rhs_evals, jac_evals, ..., wall_s, samples."""
        return self._run.stats

    @property
    def fs(self) -> float:
        return self._run.options["fs"]

    def __getitem__(self, name: str) -> np.ndarray:
        check_str("Result[]", "the channel name", name)
        try:
            return self.data[self._names.index(name)]
        except ValueError:
            raise KeyError("no channel '%s' in this result (it has: %s)"
                           % (name, ", ".join(self._names))) from None

    def __contains__(self, name: object) -> bool:
        return name in self._names

    def keys(self) -> List[str]:
        return list(self._names)

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self.t)

    def freqs(self) -> Dict[str, Dict[str, float]]:
        """Characteristic frequencies (Hz) at the run's mean speeds (the sidecar's elements)."""
        return _freqs(self._run.metadata())

    @property
    def meta(self) -> Dict[str, Any]:
        """What the sidecar holds (model, data, channels, parameters, parameter_info, solver,
        stats, elements), as a dict; data.file is None since nothing was written."""
        if self._meta is None:
            from ._yaml import load_yaml

            with tempfile.TemporaryDirectory(prefix="hertz-") as d:
                p = os.path.join(d, "run.yaml")
                self._run.write_sidecar(p, "", "csv")
                with open(p, encoding="utf-8") as f:
                    meta = load_yaml(f.read())
            meta["data"]["file"] = None
            meta["data"].pop("format", None)
            self._meta = meta
        return self._meta

    def to_csv(self, path: Optional[PathLike] = None) -> str:
        """Write the CSV data file and its sidecar (``path + ".yaml"``) with the engine's writers —
        the same bytes as ``hertz run --out path``.  Default path: ``<model>.csv``.  Returns it."""
        return self._write(path, ".csv")

    def to_npy(self, path: Optional[PathLike] = None) -> str:
        """Write the NPY data file ((samples, 1 + channels), column 0 = t) and its sidecar."""
        return self._write(path, ".npy")

    def _write(self, path: Optional[PathLike], ext: str) -> str:
        p = _default_out(self.model.path, ext) if path is None else check_path(
            "Result.to_" + ext[1:], "path", path)
        if not p.endswith(ext):
            raise _model_error("%s: expected a %s file name" % (p, ext), None)
        self._run.write(p)
        return p

    def to_dict(self) -> Dict[str, np.ndarray]:
        """{"t": t, channel: values, ...}"""
        d = {"t": self.t}
        d.update({n: self[n] for n in self._names})
        return d

    def __repr__(self) -> str:
        return "<hertz.Result %s: %d samples at %g Hz from t = %g s, channels %s>" % (
            self.model.name, len(self.t), self.fs, self._run.options["settle"], ", ".join(self._names))
