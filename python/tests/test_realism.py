"""hertz.kurtogram and hertz.realism against signals whose answers are known, and against the
MFPT recordings when they are present (../shared/data/mfpt, relative to the repository)."""
import glob
import math
import os

import numpy as np
import pytest

from hertz import realism
from hertz.kurtogram import fast_kurtogram, tree_levels

from conftest import ROOT

MFPT = os.path.join(ROOT, "..", "shared", "data", "mfpt")


def impulse_train(fs=20000.0, T=1.0, f0=3000.0, zeta=0.02, rate=97.0, snr_std=1.0, seed=1):
    """Impulses at `rate` Hz ringing a resonance f0 (damping zeta), in white noise of `snr_std`
    times the ringing's standard deviation."""
    n = int(fs * T)
    t = np.arange(n) / fs
    imp = np.zeros(n)
    imp[(np.arange(0, T, 1 / rate) * fs).astype(int)] = 1.0
    w = 2 * np.pi * f0
    h = np.exp(-zeta * w * t[:600]) * np.sin(w * math.sqrt(1 - zeta * zeta) * t[:600])
    x = np.convolve(imp, h)[:n]
    x /= x.std()
    return x + snr_std * np.random.default_rng(seed).standard_normal(n)


@pytest.mark.parametrize("f0,seed", [(3000.0, 1), (6300.0, 2), (4500.0, 3)])
def test_kurtogram_finds_the_resonance(f0, seed):
    fs = 20000.0
    x = impulse_train(fs=fs, f0=f0, seed=seed)
    k = fast_kurtogram(x, fs, levels=7)
    # the band holds the resonance ...
    assert k.lo <= f0 <= k.hi, (k.lo, k.hi)
    # ... and lies within one level of the tree's best band centred on it: the oracle is the
    # level whose band, centred on f0, has the largest spectral kurtosis
    X = np.fft.rfft(x - x.mean())
    df = fs / 2 / (X.size - 1)
    best = None
    for label, nb in tree_levels(7):
        bw = fs / 2 / nb
        k0, k1 = int(round((f0 - bw / 2) / df)), int(round((f0 + bw / 2) / df))
        c = np.fft.ifft(X[max(k0, 0):k1])
        p = np.abs(c) ** 2
        sk = (p * p).mean() / p.mean() ** 2 - 2
        if best is None or sk > best[0]:
            best = (sk, label)
    assert abs(k.level - best[1]) <= 1.0, (k.level, best)
    assert k.sk > 0.5  # impulsive, where a band of noise alone gives ~0 +- 0.1


def test_kurtogram_of_noise_is_near_zero():
    x = np.random.default_rng(5).standard_normal(40000)
    k = fast_kurtogram(x, 20000.0, levels=5)
    assert abs(k.maps[0][0]) < 0.05  # the whole band: Gaussian
    assert k.sk < 0.5


def test_kurtogram_rejects_bad_input():
    with pytest.raises(ValueError, match="at least 16 samples"):
        fast_kurtogram(np.zeros(8), 1000.0)
    with pytest.raises(ValueError, match="non-finite"):
        fast_kurtogram(np.array([0.0] * 100 + [np.nan]), 1000.0)
    with pytest.raises(ValueError, match="splits 501 bins too finely"):
        fast_kurtogram(np.zeros(1000), 1000.0, levels=8)


def am_signal(fs=48000.0, T=2.0, fc=9000.0, fr=25.0, m_fr=0.3, f_line=81.0, m_line=0.1, A=2.0):
    t = np.arange(int(fs * T)) / fs
    env = A * (1 + m_fr * np.cos(2 * np.pi * fr * t) + m_line * np.cos(2 * np.pi * f_line * t))
    return env * np.cos(2 * np.pi * fc * t)


def test_features_of_an_am_signal():
    fs, fr = 48000.0, 25.0
    geo = realism.Geometry(8, 0.235 * 25.4e-3, 1.245 * 25.4e-3)
    bpfo = geo.orders()["BPFO"] * fr
    x = am_signal(fs=fs, fr=fr, f_line=bpfo)
    sig = realism.Signal(x=x, fs=fs, fr=fr)
    ft = realism.features(sig, geo, band=(6000.0, 12000.0))
    # the envelope is A (1 + m cos ...): its lines are A m, the sidebands of BPFO at +-fr are empty
    assert ft["fr_amp_g"] == pytest.approx(2.0 * 0.3, rel=0.01)
    assert ft["BPFO_amp_g"] == pytest.approx(2.0 * 0.1, rel=0.02)  # 81.12 Hz: off the 1 Hz bins
    assert ft["fr_amp_g"] / ft["BPFO_amp_g"] == pytest.approx(3.0, rel=0.03)
    assert ft["BPFO+fr_ratio"] < 0.01 * ft["BPFO_ratio"]
    assert ft["fr_ratio"] > 100
    # the carrier's tone in its octave: 9 kHz lies in the 8 kHz band, RMS of the whole signal
    rms = math.sqrt(np.mean(x ** 2))
    assert ft["oct8000_g"] == pytest.approx(rms, rel=1e-3)
    assert ft["oct1000_g"] < 1e-3 * rms  # leakage of the unwindowed spectrum only
    assert ft["oct16000_g"] < 1e-3 * rms


def test_time_features_of_a_sine():
    fs = 10000.0
    t = np.arange(20000) / fs
    sig = realism.Signal(x=3.0 * np.sin(2 * np.pi * 50 * t), fs=fs, fr=10.0)
    ft = realism.features(sig, realism.BEARINGS["6205"])
    assert ft["rms_g"] == pytest.approx(3 / math.sqrt(2), rel=1e-6)
    assert ft["peak_g"] == pytest.approx(3.0, rel=1e-6)
    assert ft["crest"] == pytest.approx(math.sqrt(2), rel=1e-6)
    assert ft["kurtosis"] == pytest.approx(1.5, rel=1e-6)
    assert math.isnan(ft["oct8000_g"])  # above the Nyquist frequency


def test_characteristic_orders_match_the_readme():
    o = realism.BEARINGS["MFPT"].orders()
    # MFPT's README at 25 Hz: FTF 10.14, BPFO 81.12, BPFI 118.88, BSF 63.86 Hz
    assert 25 * o["FTF"] == pytest.approx(10.14, abs=0.01)
    assert 25 * o["BPFO"] == pytest.approx(81.12, abs=0.01)
    assert 25 * o["BPFI"] == pytest.approx(118.88, abs=0.01)
    assert 25 * o["BSF"] == pytest.approx(63.86, abs=0.01)


def test_reads_a_hertz_run(cli, tmp_path):
    out = tmp_path / "o.csv"
    cli("run", "models/bearing_rig.lua", "--set", "preset=mfpt", "--set", "defect=outer",
        "--set", "radial_load_lbf=100", "--t-end", "0.4", "--out", out, "--quiet")
    sig = realism.load(str(out))
    assert sig.fs == 48828 and sig.fr == pytest.approx(25.0, rel=1e-6)
    assert sig.info["label"] == "outer"
    ft = realism.features(sig, realism.BEARINGS["MFPT"], seg_s=0.3)
    assert ft["BPFO_ratio"] > 5 * ft["BPFI_ratio"]
    with pytest.raises(KeyError, match="has no channel 'nope'"):
        realism.load(str(out), channel="nope")
    npy = tmp_path / "o.npy"
    cli("run", "models/bearing_rig.lua", "--set", "preset=mfpt", "--set", "defect=outer",
        "--set", "radial_load_lbf=100", "--t-end", "0.4", "--out", npy, "--quiet")
    same = realism.load(str(npy))
    assert np.array_equal(same.x, sig.x) and same.fs == sig.fs  # CSV and NPY: the same record


def test_rejects_unknown_formats(tmp_path):
    p = tmp_path / "x.wav"
    p.write_bytes(b"RIFF")
    with pytest.raises(ValueError, match="unknown format '.wav'"):
        realism.load(str(p))


def mfpt_files():
    return sorted(glob.glob(os.path.join(MFPT, "*", "*RaceFault_vload_*.mat")))


@pytest.mark.skipif(not mfpt_files(), reason="the MFPT recordings are not at ../shared/data/mfpt "
                                               "(docs/realism.md says where they come from)")
def test_mfpt_recordings_and_twins(cli, tmp_path):
    """What holds robustly (docs/realism.md): the envelope tells the measured faults apart by
    their own lines, and the twins of two recordings (1 s) land within a factor 2 of the
    measured RMS and the defect's line ratio."""
    geo = realism.BEARINGS["MFPT"]
    sigs = [realism.load(f) for f in mfpt_files()]
    assert len(sigs) == 14
    for s in sigs:
        ft = realism.features(s, geo)
        if s.info["label"] == "outer":
            assert ft["BPFO_ratio"] > 3 * ft["BPFI_ratio"], s.name
        else:
            assert ft["BPFI_ratio"] > 3 * ft["BPFO_ratio"], s.name
    for label, load, real in (("outer", 100, "OuterRaceFault_vload_3.mat"),
                              ("inner", 200, "InnerRaceFault_vload_5.mat")):
        out = tmp_path / ("%s.csv" % label)
        cli("run", "models/bearing_rig.lua", "--set", "preset=mfpt", "--set", "defect=" + label,
            "--set", "radial_load_lbf=%d" % load, "--t-end", "1.1", "--out", out, "--quiet")
        sim = realism.features(realism.load(str(out)), geo)
        meas = realism.features(next(s for s in sigs if s.name == real), geo)
        line = "BPFO_ratio" if label == "outer" else "BPFI_ratio"
        for k in ("rms_g", line):
            assert 0.5 <= sim[k] / meas[k] <= 2.0, (label, k, sim[k], meas[k])


def test_load_refuses_a_file_above_the_data_limit(tmp_path, monkeypatch):
    # a record from a stranger is read whole: its size is checked first, against the engine's limit
    p = tmp_path / "big.npy"
    np.save(p, np.zeros((200000, 2)))  # 3.2 MB
    monkeypatch.setenv("HERTZ_MAX_DATA_MB", "1")
    with pytest.raises(ValueError, match=r"above the data limit of 1 MiB \(raise it with HERTZ_MAX_DATA_MB\)"):
        realism.load(str(p))
