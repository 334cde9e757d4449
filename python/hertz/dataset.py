"""Sweeps and datasets: hertz.sweep, hertz.open_dataset, hertz.Dataset."""
from __future__ import annotations

import csv
import json
import os
import sys
import time
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core

PathLike = Union[str, "os.PathLike[str]"]
ProgressFn = Callable[[int, int, int], None]


class _Bar:
    """The progress line of `hertz sweep`, on sys.stderr."""

    def __init__(self) -> None:
        self.t0 = time.monotonic()

    def __call__(self, done: int, total: int, failed: int) -> None:
        el = time.monotonic() - self.t0
        rate = done / el if el > 0 else 0.0
        fill = int(30 * done / (total or 1))
        eta = (total - done) / rate if rate > 0 else 0.0
        sys.stderr.write("\r  [%s%s] %d/%d cases, %.2f cases/s, ETA %.0f s%s   " % (
            "#" * fill, "." * (30 - fill), done, total, rate, eta, " (some failed)" if failed else ""))
        if done >= total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def sweep(spec: Union[PathLike, Mapping[str, Any]], out: PathLike, jobs: Optional[int] = None,
          progress: Union[bool, ProgressFn] = True, dry_run: bool = False,
          shard: Optional[Tuple[int, int]] = None) -> Dataset:
    """Run a sweep into the dataset folder ``out`` with the engine behind ``hertz sweep``.

    spec:     a sweep file (YAML, see docs/datasets.md) or the same content as a dict (its model
              path is resolved against the current directory).
    jobs:     worker threads (default: every core).
    progress: True for a progress line on stderr, a callable ``f(done, total, failed)``
              (called once with done = 0 at the start, then after every finished case), or False.
    shard:    (index, count): run only the cases with id % count == index.

    Every case is validated before anything is written; an interrupted sweep (Ctrl-C raises
    KeyboardInterrupt) resumes where it stopped when called again with the same arguments.  The
    folder is byte for byte what ``hertz sweep`` writes.  Returns the opened :class:`Dataset`
    (``.report`` holds the counts of this call); with dry_run, nothing is written and the report is
    returned.
    """
    cb: Optional[ProgressFn] = _Bar() if progress is True else (progress or None)
    si, sn = shard if shard is not None else (0, 1)
    kw: Dict[str, Any] = dict(jobs=int(jobs or 0), progress=cb, dry_run=bool(dry_run),
                              shard_index=int(si), shard_count=int(sn))
    if isinstance(spec, Mapping):
        kw.update(text=json.dumps(spec), name="<dict>", base_dir=os.getcwd())
    else:
        kw.update(path=os.fspath(spec))
    report = _core.sweep(os.fspath(out), **kw)
    if dry_run:
        return report
    if sn <= 1:
        ds = open_dataset(out)
    else:  # this shard's cases; merge() writes manifest.csv once every shard has run
        ds = Dataset(out, manifest="manifest.shard-%d-of-%d.csv" % (si, sn))
    ds.report = report
    return ds


def merge(out: PathLike) -> Dataset:
    """Write manifest.csv (and timings.csv) of a dataset folder whose cases ran in shards
    (``sweep(..., shard=(i, n))`` or ``hertz sweep --shard i/n``), as ``hertz sweep --merge``
    does; raises :class:`hertz.ModelError` naming the first case that has not run yet."""
    _core.merge(os.fspath(out))
    return open_dataset(out)


def _value(s: str) -> Any:
    try:
        return int(s)
    except ValueError:
        pass
    try:
        return float(s)
    except ValueError:
        return s


# A case file's name, as a manifest may give it (docs/security.md: datasets from strangers).
_MAX_NAME = 255    # bytes in one path component
_MAX_PATH = 4096   # bytes in the whole name


def _io_error(msg: str) -> Exception:
    return _core.HertzIOError(msg)


def _case_path(folder: str, name: Any, where: str) -> str:
    """The path of a case file named by a manifest, or HertzIOError when the name leaves the
    dataset folder.  A case file is a relative name of plain components (no absolute path, no
    empty, '.' or '..' component, no NUL or control character, at most 255 bytes a component and
    4096 in all) that resolves, symbolic links followed, inside the folder: a link within the
    folder is fine, one that leads out of it is refused."""
    if not isinstance(name, str) or not name:
        raise _io_error("%s: the case has no file name" % where)
    shown = name if len(name) <= 80 else name[:80] + "..."
    shown = shown.encode("unicode_escape").decode("ascii")
    bad = None
    if any(ord(c) < 0x20 or ord(c) == 0x7f for c in name):
        bad = "holds a NUL or control character"
    elif len(os.fsencode(name)) > _MAX_PATH:
        bad = "is longer than %d bytes" % _MAX_PATH
    elif os.path.isabs(name) or name.startswith(("/", "\\")):
        bad = "is an absolute path"
    else:
        parts = name.split("/")
        odd = [p for p in parts if p in ("", ".", "..")]
        if odd:
            bad = "has a '%s' component" % odd[0] if odd[0] else "has an empty component"
        elif any(len(os.fsencode(p)) > _MAX_NAME for p in parts):
            bad = "has a component longer than %d bytes" % _MAX_NAME
    if bad is None:
        root = os.path.realpath(folder)
        full = os.path.realpath(os.path.join(root, name))
        if os.path.commonpath([root, full]) != root or full == root:
            bad = "leads outside the dataset folder (through a symbolic link)"
        else:
            return os.path.join(folder, name)
    raise _io_error("%s: case file '%s' %s; a case file must be a name inside the dataset folder"
                    % (where, shown, bad))


class Case:
    """One case of a dataset; its HDF5 file is read only when asked (``case["sensor"]``)."""

    def __init__(self, folder: str, row: Dict[str, Any]) -> None:
        self.row = row
        self.id: int = int(row["case"])
        self.folder = os.fspath(folder)
        self.path = _case_path(self.folder, row.get("file"), "case %d" % self.id)
        self._attrs: Optional[Dict[str, Any]] = None

    def _open(self):
        import h5py  # Debian: python3-h5py

        # checked again at every open: the folder may have changed since the manifest was read
        _case_path(self.folder, self.row.get("file"), "case %d" % self.id)
        try:
            return h5py.File(self.path, "r")
        except OSError as e:  # truncated, not HDF5, missing: say which file
            raise _io_error("%s (case %d): cannot read it as HDF5: %s" % (self.path, self.id, e)) from e

    def __getitem__(self, channel: str) -> np.ndarray:
        with self._open() as f:
            if channel not in f:
                raise KeyError("case %d has no channel '%s' (it has: %s)"
                               % (self.id, channel, ", ".join(k for k in f.keys() if k != "t")))
            return f[channel][()]

    @property
    def t(self) -> np.ndarray:
        return self["t"]

    @property
    def channels(self) -> List[str]:
        with self._open() as f:
            return [k for k in f.keys() if k != "t"]

    @property
    def attrs(self) -> Dict[str, Any]:
        """The file's attributes: case, fault, model, fs, t_start, rtol and every parameter."""
        if self._attrs is None:
            with self._open() as f:
                self._attrs = {k: (v.decode() if isinstance(v, bytes) else
                                   v.item() if hasattr(v, "item") else v) for k, v in f.attrs.items()}
        return self._attrs

    @property
    def label(self) -> str:
        return str(self.row.get("fault", ""))

    def __repr__(self) -> str:
        return "<hertz.Case %d %s: %s>" % (self.id, self.label, self.path)


class Dataset:
    """A dataset folder written by :func:`sweep` or ``hertz sweep``.

    ``ds.manifest`` is the manifest (a pandas DataFrame when pandas is installed, else the list of
    row dicts, as ``ds.records`` always is).  ``ds[i]`` is the i-th finished case (a lazy
    :class:`Case`), ``len(ds)`` their number; failed cases are in ``ds.failed``.
    """

    report: Optional[Dict[str, Any]] = None

    def __init__(self, path: PathLike, manifest: str = "manifest.csv") -> None:
        self.path = os.fspath(path)
        mp = os.path.join(self.path, manifest)
        self.records: List[Dict[str, Any]] = []
        with open(mp, newline="", encoding="utf-8", errors="replace") as f:
            rd = csv.DictReader(f)
            try:
                start = 2  # the line a row starts on (a quoted field may span lines)
                for row in rd:
                    where, start = "%s:%d" % (mp, start), rd.line_num + 1
                    if None in row or any(v is None for v in row.values()):
                        raise _io_error("%s: the row has %s fields than the header"
                                        % (where, "more" if None in row else "fewer"))
                    rec = {k: (v if k in ("file", "status", "fault", "message") else _value(v))
                           for k, v in row.items()}
                    if not isinstance(rec.get("case"), int):
                        raise _io_error("%s: 'case' must be a whole number, got %r"
                                        % (where, row.get("case")))
                    if rec.get("status") == "ok":  # the files a Case opens: inside the folder
                        _case_path(self.path, rec.get("file"), "%s: case %d" % (where, rec["case"]))
                    self.records.append(rec)
            except csv.Error as e:
                raise _io_error("%s:%d: not a manifest: %s" % (mp, rd.line_num, e)) from e
        self._ok = [r for r in self.records if r.get("status") == "ok"]
        self.failed: List[Dict[str, Any]] = [r for r in self.records if r.get("status") != "ok"]

    @property
    def manifest(self):
        try:
            import pandas  # optional
        except ImportError:
            return list(self.records)
        return pandas.DataFrame(self.records)

    def __len__(self) -> int:
        return len(self._ok)

    def __getitem__(self, i: int) -> Case:
        return Case(self.path, self._ok[i])

    def __iter__(self):
        return (Case(self.path, r) for r in self._ok)

    def labels(self, label: str = "fault") -> np.ndarray:
        """The column ``label`` of the manifest for the finished cases, in case order."""
        if self._ok and label not in self._ok[0]:
            raise KeyError("the manifest has no column '%s' (it has: %s)"
                           % (label, ", ".join(self._ok[0])))
        return np.array([r[label] for r in self._ok])

    def arrays(self, channel: str, label: str = "fault") -> Tuple[np.ndarray, np.ndarray]:
        """``X, y``: X (cases, samples) float64 stacks the channel of every finished case, y their
        labels (the manifest column ``label``)."""
        y = self.labels(label)
        rows = [Case(self.path, r)[channel] for r in self._ok]
        if rows and any(len(x) != len(rows[0]) for x in rows):
            raise ValueError("the cases have different lengths; use ds[i][%r] one by one" % channel)
        X = np.stack(rows) if rows else np.zeros((0, 0))
        return X, y

    def __repr__(self) -> str:
        return "<hertz.Dataset %s: %d cases (%d failed)>" % (self.path, len(self._ok), len(self.failed))


def open_dataset(path: PathLike) -> Dataset:
    """Open a dataset folder (``manifest.csv`` and one HDF5 file per case)."""
    return Dataset(path)
