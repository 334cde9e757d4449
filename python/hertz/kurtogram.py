"""Band selection by spectral kurtosis: the fast kurtogram (Antoni 2007), on NumPy arrays.

    from hertz.kurtogram import fast_kurtogram, band_envelope
    k = fast_kurtogram(x, fs, levels=7)
    k.fc, k.bw, k.level, k.sk          # the band of largest spectral kurtosis
    env = band_envelope(x, fs, k.lo, k.hi)

The 1/3-binary tree of Antoni's fast kurtogram: level 0 is the whole band [0, fs/2]; level L
splits it into 2**L equal bands, and the intermediate level L + 0.6 (log2 3 - 1 = 0.585) into
3 * 2**(L-1).  In each band the complex envelope c(t) of the signal is taken and its spectral
kurtosis

    SK = <|c|^4> / <|c|^2>^2 - 2

is 0 for stationary Gaussian noise and grows with the impulsiveness of what rings in that band
(Antoni & Randall 2006).  The band pass is the ideal filter applied to the record's discrete
Fourier transform (the complex envelope of band [lo, hi] is the inverse transform of the analytic
spectrum's bins in it, shifted to base band), the frequency-domain form of the tree: the same
bands and the same statistic as the quasi-analytic filter bank of Antoni 2007, without its
filters' transition bands.  Each level costs one pass over the N/2 positive bins, so the whole
kurtogram is O(N log N) per level.  This module is the one implementation of the kurtogram in
hertz: the realism features (hertz.realism) choose their envelope band with it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Tuple

import numpy as np

__all__ = ["Kurtogram", "fast_kurtogram", "band_envelope", "tree_levels"]


@dataclass
class Kurtogram:
    """The result: the chosen band and the whole map."""

    fs: float
    level: float  # 0, 1, 1.6, 2, 2.6, ... (the tree's labels)
    lo: float  # Hz
    hi: float  # Hz
    sk: float  # spectral kurtosis of that band
    levels: List[float] = field(default_factory=list)
    maps: List[np.ndarray] = field(default_factory=list)  # SK per band, one array per level

    @property
    def fc(self) -> float:
        return 0.5 * (self.lo + self.hi)

    @property
    def bw(self) -> float:
        return self.hi - self.lo


def tree_levels(levels: int) -> List[Tuple[float, int]]:
    """The tree's levels up to `levels`: (label, number of bands), 0 -> 1, 1 -> 2, 1.6 -> 3, ..."""
    out = [(0.0, 1)]
    for L in range(1, levels + 1):
        out.append((float(L), 2 ** L))
        if L < levels:
            out.append((L + 0.6, 3 * 2 ** (L - 1)))
    return out


def _analytic_spectrum(x: np.ndarray) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 16:
        raise ValueError("the kurtogram needs a 1-D signal of at least 16 samples, got shape %s"
                         % (x.shape,))
    if not np.all(np.isfinite(x)):
        raise ValueError("the signal has non-finite samples")
    return np.fft.rfft(x - x.mean())


def _band_sk(X: np.ndarray, k0: int, k1: int) -> float:
    c = np.fft.ifft(X[k0:k1])  # complex envelope, decimated to the band's width
    p = np.abs(c) ** 2
    m2 = p.mean()
    if m2 <= 0:
        return 0.0
    return float((p * p).mean() / (m2 * m2) - 2.0)


def fast_kurtogram(x: np.ndarray, fs: float, levels: int = 7, fmin: float = 0.0,
                   fmin_edge: str = "hi", min_samples: int = 256) -> Kurtogram:
    """The fast kurtogram of `x` sampled at `fs` (Hz) down to level `levels` (2**levels bands of
    fs / 2**(levels+1) each); bands that end below `fmin` (fmin_edge "hi"), or that start below
    it ("lo"), are left out of the choice (the shaft and its harmonics are not what the envelope
    is for).  Bands whose complex envelope has fewer than `min_samples` samples (a band of
    width B over a record of T s has B T) are mapped but not chosen: their SK is too uncertain
    (its standard deviation for Gaussian noise is about 2 / sqrt(B T)).  Returns the band of
    largest SK."""
    if fmin_edge not in ("hi", "lo"):
        raise ValueError("fmin_edge is 'hi' or 'lo', got %r" % (fmin_edge,))
    if not (fs > 0 and np.isfinite(fs)):
        raise ValueError("fs must be a positive number, got %r" % (fs,))
    levels = int(levels)
    X = _analytic_spectrum(x)
    n = X.size
    if 2 ** levels * 4 > n:
        raise ValueError("level %d splits %d bins too finely (at most log2(%d / 4))"
                         % (levels, n, n))
    nyq = fs / 2.0
    best = None
    labels, maps = [], []
    for label, nb in tree_levels(levels):
        edges = np.linspace(0, n, nb + 1).round().astype(int)
        row = np.empty(nb)
        for i in range(nb):
            k0, k1 = edges[i], edges[i + 1]
            row[i] = _band_sk(X, k0, k1)
            lo, hi = i * nyq / nb, (i + 1) * nyq / nb
            if (hi if fmin_edge == "hi" else lo) < fmin or (fmin_edge == "hi" and hi == fmin):
                continue
            if k1 - k0 < min_samples and best is not None:
                continue
            if best is None or row[i] > best[0]:
                best = (row[i], label, lo, hi)
        labels.append(label)
        maps.append(row)
    assert best is not None
    return Kurtogram(fs=float(fs), level=best[1], lo=best[2], hi=best[3], sk=best[0], levels=labels,
                     maps=maps)


def band_envelope(x: np.ndarray, fs: float, lo: float, hi: float) -> np.ndarray:
    """The envelope |x_a(t)| of x band-passed to [lo, hi] Hz (ideal filter, full sample rate)."""
    x = np.asarray(x, dtype=float)
    n = x.size
    X = np.fft.fft(x - x.mean())
    f = np.fft.fftfreq(n, 1.0 / fs)
    keep = (f >= lo) & (f <= hi)
    return np.abs(np.fft.ifft(np.where(keep, 2.0 * X, 0.0)))
