"""Simulated against measured: one feature set, computed the same way for both (docs/realism.md).

    from hertz import realism
    sig = realism.load("../shared/data/mfpt/train_data/OuterRaceFault_vload_1.mat")
    sim = realism.load("twin.csv")                      # hertz run output (+ its .yaml sidecar)
    geo = realism.BEARINGS["MFPT"]
    a, b = realism.features(sig, geo), realism.features(sim, geo)
    print(realism.table([("real", a), ("sim", b)]))

Readers: MATLAB .mat files (scipy.io; the MFPT `bearing` struct with gs, sr, rate, load, or any
file with one long vector given `fs`), hertz CSV and NPY outputs with their YAML sidecar, and
the cases of a sweep dataset folder (`load_dataset`).  Every signal is brought to g
(9.80665 m/s^2) so measured and simulated amplitudes compare directly.

The features (all of one record):
- time domain: RMS, peak, crest factor (peak / RMS), kurtosis (4th standardised moment, 3 for a
  Gaussian);
- the envelope band: the fast kurtogram's band of largest spectral kurtosis (hertz.kurtogram),
  among bands at least `min_band_orders` shaft orders wide and above `fmin_orders`;
- the envelope spectrum in that band, averaged over `seg_s`-long segments (Hann window,
  amplitude-scaled) so that records of different lengths give the same line-to-median ratios,
  and at fr, 2fr, 3fr, FTF, BPFO, BPFI, BSF, 2BSF: the line's amplitude (the largest bin within
  +-max(2 bins, `tol` of the frequency)), its ratio to the spectrum's median over
  [0.5, 20] shaft orders, and the same ratio for its two sidebands at +-fr;
- the raw spectrum's RMS in the octave bands of nominal centre 63 Hz ... 16 kHz (base-2 edges
  fc / sqrt 2, fc sqrt 2), NaN above the Nyquist frequency.
"""
from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from .kurtogram import band_envelope, fast_kurtogram

G = 9.80665  # m/s^2 per g

__all__ = ["Signal", "Geometry", "BEARINGS", "load", "load_dataset", "features", "line_names",
           "table", "envelope_spectrum", "OCTAVES"]


@dataclass
class Geometry:
    """A ball bearing's kinematics (physics.md 3.5): the characteristic orders of the shaft."""

    n: int
    d: float  # ball diameter, m
    dm: float  # pitch diameter, m
    alpha: float = 0.0  # contact angle, rad

    def orders(self) -> Dict[str, float]:
        g = self.d * math.cos(self.alpha) / self.dm
        bsf = self.dm / (2 * self.d) * (1 - g * g)
        return {"fr": 1.0, "2fr": 2.0, "3fr": 3.0, "FTF": 0.5 * (1 - g),
                "BPFO": 0.5 * self.n * (1 - g), "BPFI": 0.5 * self.n * (1 + g), "BSF": bsf,
                "2BSF": 2 * bsf}


BEARINGS = {
    "MFPT": Geometry(8, 0.235 * 25.4e-3, 1.245 * 25.4e-3),
    "6205": Geometry(9, 7.94e-3, 39.04e-3),
    "6304": Geometry(9, 8.0e-3, 36e-3),
    "6207": Geometry(9, 9.2e-3, 53.5e-3),
}

OCTAVES = [63, 125, 250, 500, 1000, 2000, 4000, 8000, 16000]


def line_names() -> List[str]:
    return list(BEARINGS["MFPT"].orders())


@dataclass
class Signal:
    """One acceleration record in g, its sample rate, shaft frequency and what is known of it."""

    x: np.ndarray
    fs: float
    fr: float
    name: str = ""
    info: Dict[str, object] = field(default_factory=dict)


def _check(x: np.ndarray, fs: float, fr: float, name: str) -> None:
    if x.ndim != 1 or x.size < 1024:
        raise ValueError("%s: need a 1-D record of at least 1024 samples, got shape %s" % (name, x.shape))
    if not np.all(np.isfinite(x)):
        raise ValueError("%s: the record has non-finite samples" % name)
    if not (fs > 0 and math.isfinite(fs)):
        raise ValueError("%s: bad sample rate %r" % (name, fs))
    if not (fr > 0 and math.isfinite(fr) and fr < fs / 20):
        raise ValueError("%s: bad shaft frequency %r Hz (give fr=)" % (name, fr))


def _size_checked(path: str) -> str:
    """The path, once its file is known to fit the data limit the engine's readers use
    (HERTZ_MAX_DATA_MB, default 4096): a record from a stranger is read whole into memory."""
    try:
        limit_mb = int(os.environ.get("HERTZ_MAX_DATA_MB", "4096"))
    except ValueError:
        limit_mb = 4096
    if limit_mb <= 0:
        limit_mb = 4096
    size = os.path.getsize(path)
    if size > limit_mb * 1024 * 1024:
        raise ValueError("%s: %d bytes, above the data limit of %d MiB (raise it with "
                         "HERTZ_MAX_DATA_MB)" % (path, size, limit_mb))
    return path


def _sidecar(path: str) -> Dict:
    from ._yaml import load_yaml

    side = path + ".yaml"
    if not os.path.exists(side):
        side = os.path.splitext(path)[0] + ".yaml"
    if not os.path.exists(side):
        raise FileNotFoundError("%s: no YAML sidecar (%s.yaml) next to it" % (path, path))
    with open(_size_checked(side), encoding="utf-8") as f:
        return load_yaml(f.read())


def _sidecar_fr(meta: Dict) -> Optional[float]:
    for el in (meta.get("elements") or {}).values():
        md = (el or {}).get("metadata") or {}
        if "fr" in md and "BPFO" in md:
            return float(md["fr"]["value"])
    sp = (meta.get("parameters") or {}).get("speed_rpm")
    return float(sp) / 60.0 if sp is not None else None


def load(path: str, channel: str = "sensor", fs: Optional[float] = None, fr: Optional[float] = None,
         scale: Optional[float] = None) -> Signal:
    """Reads one record.  .mat: the MFPT `bearing` struct (gs in g, sr, rate, load) or, with `fs`
    and `fr`, the longest vector in the file (`scale` to g, default 1).  .csv / .npy: a hertz
    output and its sidecar; `channel` in m/s^2 (`scale` default 1/g)."""
    p = _size_checked(os.fspath(path))
    ext = os.path.splitext(p)[1].lower()
    name = os.path.basename(p)
    info: Dict[str, object] = {}
    if ext == ".mat":
        import scipy.io  # Debian: python3-scipy

        m = scipy.io.loadmat(p, squeeze_me=True, struct_as_record=False)
        if "bearing" in m and hasattr(m["bearing"], "gs"):
            b = m["bearing"]
            x = np.asarray(b.gs, dtype=float).ravel()
            fs = float(b.sr) if fs is None else fs
            fr = float(b.rate) if fr is None else fr
            try:
                info["load_lbf"] = float(str(b.load).strip())
            except ValueError:
                pass
        else:
            vecs = [(k, np.asarray(v)) for k, v in m.items() if not k.startswith("__")
                    and isinstance(v, np.ndarray) and v.dtype.kind == "f" and v.squeeze().ndim == 1]
            if not vecs:
                raise ValueError("%s: no numeric vector in the file" % name)
            k, v = max(vecs, key=lambda kv: kv[1].size)
            x = v.astype(float).ravel()
            info["variable"] = k
            if fs is None or fr is None:
                raise ValueError("%s: not an MFPT struct; give fs= and fr=" % name)
        x = x * (1.0 if scale is None else scale)
        low = name.lower()
        info["label"] = "inner" if "inner" in low else "outer" if "outer" in low else "ball" if "ball" in low \
            else "none" if ("baseline" in low or "normal" in low) else ""
    elif ext in (".csv", ".npy"):
        meta = _sidecar(p)
        cols = list((meta.get("data") or {}).get("columns") or [])
        if ext == ".csv":
            with open(p, newline="", encoding="utf-8") as f:
                header = next(csv.reader(f))
            cols = header
            data = np.loadtxt(p, delimiter=",", skiprows=1, ndmin=2)
        else:
            data = np.load(p, allow_pickle=False)
            if data.ndim != 2:
                raise ValueError("%s: expected a 2-D array (samples, 1 + channels)" % name)
        if channel not in cols:
            raise KeyError("%s has no channel '%s' (it has: %s)" % (name, channel, ", ".join(cols[1:])))
        x = data[:, cols.index(channel)] * ((1.0 / G) if scale is None else scale)
        if fs is None:
            fs = float((meta.get("data") or {}).get("fs") or 0) or 1.0 / float(np.median(np.diff(data[:, 0])))
        if fr is None:
            fr = _sidecar_fr(meta)
        par = meta.get("parameters") or {}
        info.update({k: par[k] for k in ("defect", "radial_load_lbf", "defect_width_mm") if k in par})
        info["label"] = str(par.get("defect", ""))
    else:
        raise ValueError("%s: unknown format '%s' (.mat, .csv, .npy, or a dataset folder)" % (name, ext))
    fs = float(fs)
    fr = float(fr) if fr is not None else float("nan")
    _check(x, fs, fr, name)
    return Signal(x=x, fs=fs, fr=fr, name=name, info=info)


def load_dataset(folder: str, channel: str = "sensor", scale: Optional[float] = None) -> List[Signal]:
    """Every finished case of a sweep dataset folder, as Signals (fr from `speed_rpm`)."""
    from .dataset import Dataset

    out = []
    for case in Dataset(folder):
        a = case.attrs
        fs = float(a["fs"])
        rpm = a.get("speed_rpm")
        if rpm is None:
            raise KeyError("%s: case %d has no speed_rpm attribute" % (folder, case.id))
        x = np.asarray(case[channel], dtype=float) * ((1.0 / G) if scale is None else scale)
        info = {k: a[k] for k in ("defect", "radial_load_lbf", "defect_width_mm") if k in a}
        info["label"] = case.label or str(a.get("defect", ""))
        info["case"] = case.id
        s = Signal(x=x, fs=fs, fr=float(rpm) / 60.0, name="case %d" % case.id, info=info)
        _check(s.x, s.fs, s.fr, s.name)
        out.append(s)
    return out


def envelope_spectrum(env: np.ndarray, fs: float, seg_s: float) -> Tuple[np.ndarray, np.ndarray]:
    """Mean amplitude spectrum of `env` over non-overlapping seg_s-long segments (Hann window,
    a sinusoid of amplitude A peaks at A), the segment's mean removed."""
    n = int(round(seg_s * fs))
    if n > env.size:
        n = env.size
    nseg = env.size // n
    w = np.hanning(n)
    acc = np.zeros(n // 2 + 1)
    for k in range(nseg):
        s = env[k * n:(k + 1) * n]
        acc += np.abs(np.fft.rfft((s - s.mean()) * w)) * 2.0 / w.sum()
    return np.fft.rfftfreq(n, 1.0 / fs), acc / nseg


def _line(f: np.ndarray, E: np.ndarray, f0: float, tol: float) -> float:
    sel = np.abs(f - f0) <= tol
    return float(E[sel].max()) if sel.any() else float("nan")


def features(sig: Signal, geo: Geometry, band: Optional[Tuple[float, float]] = None, seg_s: float = 1.0,
             tol: float = 0.015, min_band_orders: float = 40.0, fmin_orders: float = 20.0) -> Dict[str, float]:
    """The feature set of one record (see the module's docstring); an ordered dict of floats."""
    x = sig.x - sig.x.mean()
    fs, fr = sig.fs, sig.fr
    out: Dict[str, float] = {}
    rms = float(np.sqrt(np.mean(x * x)))
    peak = float(np.max(np.abs(x)))
    out["rms_g"] = rms
    out["peak_g"] = peak
    out["crest"] = peak / rms if rms > 0 else float("nan")
    out["kurtosis"] = float(np.mean(x ** 4) / np.mean(x * x) ** 2) if rms > 0 else float("nan")
    if band is None:
        levels = int(math.floor(math.log2(fs / (2.0 * min_band_orders * fr))))
        levels = max(1, min(levels, 8))
        k = fast_kurtogram(x, fs, levels=levels, fmin=fmin_orders * fr, fmin_edge="lo")
        lo, hi, sk, lev = k.lo, k.hi, k.sk, k.level
    else:
        lo, hi = band
        sk, lev = float("nan"), float("nan")
    out["band_lo_hz"], out["band_hi_hz"], out["band_sk"], out["band_level"] = lo, hi, sk, lev
    env = band_envelope(x, fs, lo, hi)
    f, E = envelope_spectrum(env, fs, seg_s)
    df = f[1] - f[0]
    sel = (f >= 0.5 * fr) & (f <= 20 * fr)
    med = float(np.median(E[sel]))
    out["env_median_g"] = med
    for name, order in geo.orders().items():
        f0 = order * fr
        amp = _line(f, E, f0, max(2 * df, tol * f0))
        out[name + "_amp_g"] = amp
        out[name + "_ratio"] = amp / med
        for sgn, tag in ((-1, "-fr"), (1, "+fr")):
            fs0 = f0 + sgn * fr
            out[name + tag + "_ratio"] = (_line(f, E, fs0, max(2 * df, tol * fs0)) / med
                                         if fs0 > 0.4 * fr else float("nan"))
    X = np.fft.rfft(x)
    fx = np.fft.rfftfreq(x.size, 1.0 / fs)
    p = np.abs(X) ** 2 * 2.0 / x.size ** 2  # mean square per bin (Parseval)
    for fc in OCTAVES:
        a, b = fc / math.sqrt(2), fc * math.sqrt(2)
        out["oct%d_g" % fc] = float(np.sqrt(p[(fx >= a) & (fx < b)].sum())) if b <= fs / 2 else float("nan")
    return out


def envelope(sig: Signal, lo: float, hi: float, seg_s: float = 1.0) -> Tuple[np.ndarray, np.ndarray]:
    """The averaged envelope spectrum of `sig` in [lo, hi] (for figures)."""
    x = sig.x - sig.x.mean()
    return envelope_spectrum(band_envelope(x, sig.fs, lo, hi), sig.fs, seg_s)


TABLE_KEYS = ["rms_g", "peak_g", "crest", "kurtosis", "band_lo_hz", "band_hi_hz", "band_sk", "fr_ratio",
              "2fr_ratio", "3fr_ratio", "FTF_ratio", "BPFO_ratio", "BPFO-fr_ratio", "BPFO+fr_ratio",
              "BPFI_ratio", "BPFI-fr_ratio", "BPFI+fr_ratio", "BSF_ratio", "2BSF_ratio"] + \
             ["oct%d_g" % f for f in OCTAVES]


def table(columns: Sequence[Tuple[str, Dict[str, float]]], keys: Optional[Iterable[str]] = None) -> str:
    """A text table: one row per feature, one column per (title, features)."""
    keys = list(keys or TABLE_KEYS)
    w = max(10, max(len(t) for t, _ in columns) + 1)
    lines = ["%-16s" % "feature" + "".join("%*s" % (w, t) for t, _ in columns)]
    for k in keys:
        lines.append("%-16s" % k + "".join("%*s" % (w, _fmt(c.get(k, float("nan")))) for _, c in columns))
    return "\n".join(lines)


def _fmt(v: float) -> str:
    if v != v:
        return "-"
    a = abs(v)
    if a >= 1000:
        return "%.0f" % v
    if a >= 10:
        return "%.1f" % v
    return "%.3g" % v
