"""Runs from Python: arrays, options and their errors, the sidecar's content, solver failures."""
import math

import numpy as np
import pytest

import hertz
from conftest import GEARBOX, TWO_MASS


def test_arrays_and_sampling():
    r = hertz.Model(TWO_MASS, x0_mm=2).run(t_end=0.5, settle=0.1, fs=1000)
    assert r.channels == ["x1", "x2", "a2", "f2"]
    assert r.t.dtype == np.float64 and r.t.shape == (500,) and r["x1"].shape == (500,)
    assert r.data.shape == (4, 500)
    # t = settle + k / fs, exactly as the engine samples
    assert np.array_equal(r.t, 0.1 + np.arange(500) / 1000.0)
    # physics: m2 is driven only by spring k2, so its acceleration is k2's force over 1 kg
    assert np.max(np.abs(r["a2"] - r["f2"] / 1.0)) == 0.0
    assert np.max(np.abs(r["a2"])) > 1.0
    with pytest.raises(ValueError):
        r["x1"][0] = 1.0  # read-only: the writers always write what the engine computed
    with pytest.raises(KeyError, match="no channel 'zz' in this result"):
        r["zz"]


def test_two_mass_oscillates_at_its_lower_mode():
    # m = 1 kg, k = 1e4 N/m: omega^2 = (k/m)(3 -+ sqrt 5)/2, f1 = 9.836 Hz, f2 = 25.75 Hz
    r = hertz.Model(TWO_MASS, c=0.0).run(t_end=4.0, fs=2000)
    f, a = hertz.spectrum(r["x2"], r.fs)
    f1 = math.sqrt(1e4 * (3 - math.sqrt(5)) / 2) / (2 * math.pi)
    f2 = math.sqrt(1e4 * (3 + math.sqrt(5)) / 2) / (2 * math.pi)
    peaks = sorted(f[np.argsort(a)[-40:]])
    assert any(abs(p - f1) < 0.5 for p in peaks) and any(abs(p - f2) < 0.5 for p in peaks)


def test_channel_subset():
    m = hertz.Model(TWO_MASS)
    full = m.run(t_end=0.05)
    sub = m.run(t_end=0.05, channels=["f2", "x1"])
    assert sub.channels == ["f2", "x1"]
    assert np.array_equal(sub["x1"], full["x1"]) and np.array_equal(sub["f2"], full["f2"])
    assert [c["name"] for c in sub.meta["channels"]] == ["f2", "x1"]
    with pytest.raises(hertz.ModelError, match=r"the model has no channel 'zz' \(it has: x1, x2, a2, f2\)"):
        m.run(channels=["zz"])


@pytest.mark.parametrize("kw,exc,msg", [
    ({"solver": "rk4"}, hertz.ModelError, "solver must be cvode, ida or erk, got 'rk4'"),
    ({"linsol": "lu"}, hertz.ModelError, "linsol must be klu, dense, klu-full or lapack, got 'lu'"),
    ({"rtol": 0}, hertz.ModelError, "rtol must be in (0, 1), got 0"),
    ({"rtol": 2}, hertz.ModelError, "rtol must be in (0, 1), got 2"),
    ({"t_end": -1}, hertz.ModelError,
     "t_end must be > 0 s, got -1"),
    ({"settle": -0.5}, hertz.ModelError,
     "settle must be >= 0 s, got -0.5"),
    ({"atol": {"speed": 1}}, hertz.ModelError,
     "atol: unknown kind 'speed' (use displacement, angle, velocity, angular_velocity)"),
    ({"max_steps": 1}, hertz.SolverError, "CVODE failed at t = "),
])
def test_option_errors(kw, exc, msg):
    with pytest.raises(exc) as ei:
        hertz.Model(TWO_MASS).run(**kw)
    assert str(ei.value).startswith(msg)
    assert ei.value.code == (2 if exc is hertz.SolverError else 1)


def test_solver_failure_names_time_and_dof():
    with pytest.raises(hertz.SolverError) as ei:
        hertz.Model(TWO_MASS).run(max_steps=1)
    assert "too much work" in str(ei.value) and "q[m2.x] (body 'm2')" in str(ei.value)
    assert isinstance(ei.value, RuntimeError)


def test_meta_holds_the_sidecar():
    r = hertz.Model(GEARBOX, defect="outer").run(t_end=0.02, settle=0.01, fs=20000)
    meta = r.meta
    assert meta["model"]["name"] == "gearbox_24dof" and meta["model"]["dofs"] == 24
    assert meta["parameters"]["defect"] == "outer" and meta["parameters"]["speed_rpm"] == 1500
    assert meta["parameter_info"]["defect"]["overridden"] is True
    assert meta["solver"]["integrator"] == "cvode" and meta["solver"]["rtol"] == 1e-6
    assert meta["solver"]["atol"]["displacement"] == 1e-12
    assert meta["data"]["samples"] == 400 and meta["data"]["fs"] == 20000
    assert meta["data"]["t_start"] == 0.01 and meta["data"]["columns"][0] == "t"
    assert "sensor" in meta["data"]["columns"] and len(meta["data"]["columns"]) == 1 + len(r.channels)
    assert meta["stats"]["steps"] == r.stats["steps"] > 0
    # characteristic frequencies at the run's mean speed, as the sidecar lists them
    bpfo = meta["elements"]["bearing1"]["metadata"]["BPFO"]
    assert bpfo["unit"] == "Hz" and bpfo["value"] == pytest.approx(87.5, rel=0.02)
    assert r.freqs()["bearing1"]["BPFO"] == bpfo["value"]


def test_ida_and_options():
    r = hertz.Model(TWO_MASS).run(t_end=0.05, solver="ida", linsol="dense", rtol=1e-8,
                                  atol={"displacement": 1e-14})
    o = r.options
    assert o["solver"] == "ida" and o["linsol"] == "dense" and o["rtol"] == 1e-8
    assert o["atol"]["displacement"] == 1e-14 and o["atol"]["velocity"] == 1e-8 * 1e-3
    assert r.meta["solver"]["linear_solver"] == "dense"


def test_envelope_spectrum_of_the_outer_race_defect():
    m = hertz.Model(GEARBOX, defect="outer")
    r = m.run(t_end=0.5, settle=0.1, fs=20000, channels=["sensor"])
    f, a = hertz.envelope_spectrum(r["sensor"], r.fs, band=(2000, 8000))
    bpfo = r.freqs()["bearing1"]["BPFO"]
    near = (f > bpfo - 3) & (f < bpfo + 3)
    # the defect's envelope line stands far above the median of the envelope spectrum
    assert a[near].max() > 5 * np.median(a[(f > 0) & (f < 1000)])
