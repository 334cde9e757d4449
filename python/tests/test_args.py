"""Every argument of every public function refuses what it does not take, with hertz.ModelError
(a ValueError) for a bad value and hertz.ModelTypeError (a ModelError and a TypeError) for a bad
type, each with its one-line message; nothing leaks AttributeError, OverflowError or
UnicodeEncodeError, and nothing is coerced ("no" is not False, 2.5 is not 2)."""
import math
import os

import numpy as np
import pytest

import hertz
from conftest import GEARBOX, TWO_MASS

V = "ModelError"  # a bad value
T = "ModelTypeError"  # a bad type

# (call, kind, message) — the call is made on the two-mass model `m` and the gearbox `g`
CASES = [
    # Model(path, **params)
    (lambda m, g: hertz.Model(3), T, "Model: path must be a path (str or os.PathLike), got 3 (int)"),
    (lambda m, g: hertz.Model(b"models/x.lua"), T,
     "Model: path must be a path (str or os.PathLike), got b'models/x.lua' (bytes)"),
    (lambda m, g: hertz.Model("models/x\0.lua"), V, "Model: path holds a NUL character: 'models/x\\x00.lua'"),
    (lambda m, g: hertz.Model(""), V, "Model: path is empty"),
    (lambda m, g: hertz.Model(GEARBOX, defect="outer\0inner"), V,
     "Model: parameter defect holds a NUL character: 'outer\\x00inner'"),
    (lambda m, g: hertz.Model(GEARBOX, defect="\udcff"), V,
     "Model: parameter defect is not valid text (it cannot be encoded as UTF-8): '\\udcff'"),
    (lambda m, g: hertz.Model(GEARBOX, defect=["outer"]), T,
     "Model: parameter defect expects a number, a string or a bool, got ['outer'] (list)"),
    (lambda m, g: hertz.Model(GEARBOX, speed_rpm=None), T,
     "Model: parameter speed_rpm expects a number, a string or a bool, got None (NoneType)"),
    (lambda m, g: g.with_params(defect=b"outer"), T,
     "Model: parameter defect expects a number, a string or a bool, got b'outer' (bytes)"),
    # Model.run
    (lambda m, g: m.run(t_end=0.01, fd_jacobian="no"), T, "Model.run: fd_jacobian must be True or False, got 'no' (str)"),
    (lambda m, g: m.run(t_end=0.01, fd_jacobian=1), T, "Model.run: fd_jacobian must be True or False, got 1 (int)"),
    (lambda m, g: m.run(t_end=0.01, atol=[1e-9]), T, "Model.run: atol must be a dict, got [1e-09] (list)"),
    (lambda m, g: m.run(t_end=0.01, atol={"displacement": "1e-9"}), T,
     "Model.run: atol['displacement'] must be a number, got '1e-9' (str)"),
    (lambda m, g: m.run(t_end=0.01, atol={"displacement": math.nan}), V,
     "Model.run: atol['displacement'] must be a finite number > 0, got nan"),
    (lambda m, g: m.run(t_end=0.01, atol={"displacement": -1}), V,
     "Model.run: atol['displacement'] must be a finite number > 0, got -1"),
    (lambda m, g: m.run(t_end=0.01, atol={1: 1e-9}), T, "Model.run: an atol kind must be a string, got 1 (int)"),
    (lambda m, g: m.run(t_end=0.01, max_steps=10 ** 30), V,
     "Model.run: max_steps must be a whole number <= 9007199254740992, got 1000000000000000000000000000000"),
    (lambda m, g: m.run(t_end=0.01, max_steps=2.5), V,
     "Model.run: max_steps must be a whole number <= 9007199254740992, got 2.5"),
    # the bound is the engine's (hz_options_check), with its message
    (lambda m, g: m.run(t_end=0.01, max_steps=0), V, "max_steps must be >= 1, got 0"),
    (lambda m, g: m.run(t_end=0.01, max_steps=-3.0), V, "max_steps must be >= 1, got -3"),
    (lambda m, g: m.run(t_end=0.01, max_steps=True), T, "Model.run: max_steps must be a whole number, got True (bool)"),
    (lambda m, g: m.run(t_end=0.01, max_steps="9"), T, "Model.run: max_steps must be a whole number, got '9' (str)"),
    (lambda m, g: m.run(t_end=0.01, linsol=3), T, "Model.run: linsol must be a string, got 3 (int)"),
    (lambda m, g: m.run(t_end=0.01, solver="cvode\0"), V, "Model.run: solver holds a NUL character: 'cvode\\x00'"),
    (lambda m, g: m.run(t_end=0.01, solver="rk4"), V, "solver must be cvode, ida or erk, got 'rk4'"),
    (lambda m, g: m.run(t_end=0.01, channels=["x1", "x1"]), V, "Model.run: channel 'x1' is given twice"),
    (lambda m, g: m.run(t_end=0.01, channels=[1]), T, "Model.run: a channel name must be a string, got 1 (int)"),
    (lambda m, g: m.run(t_end=0.01, channels={"x1"}), T, "Model.run: channels must be a list or tuple, got {'x1'} (set)"),
    (lambda m, g: m.run(fs=math.nan), V, "Model.run: fs must be a finite number, got nan"),
    (lambda m, g: m.run(fs=True), T, "Model.run: fs must be a number, got True (bool)"),
    (lambda m, g: m.run(t_end="1"), T, "Model.run: t_end must be a number, got '1' (str)"),
    (lambda m, g: m.run(t_end=10 ** 400), V, "Model.run: t_end must be a finite number, got " + str(10 ** 400)[:77] + "..."),
    (lambda m, g: m.run(settle=-math.inf), V, "Model.run: settle must be a finite number, got -inf"),
    (lambda m, g: m.run(t_end=0.01, fs=-5), V, "fs must be > 0 Hz, got -5"),
    (lambda m, g: m.run(t_end=0.01, rtol=0), V, "rtol must be in (0, 1), got 0"),
    # the sample limit: the engine's message, before anything is allocated
    (lambda m, g: m.run(t_end=1e5, fs=1e5), V,
     "t_end 100000 s at fs 100000 Hz asks for 1e+10 samples of 4 channels (3.815e+05 MiB), above the limit of "
     "4096 MiB (raise it with HERTZ_MAX_OUTPUT_MB)"),
    (lambda m, g: m.run(t_end=1e9, fs=1), V,
     "t_end 1e+09 s at fs 1 Hz asks for 1e+09 samples of 4 channels (3.815e+04 MiB), above the limit of "
     "4096 MiB (raise it with HERTZ_MAX_OUTPUT_MB)"),
    # Model.static, Model.modes
    (lambda m, g: g.static(samples=2.5), V, "Model.static: samples must be a whole number from 1 to 1000000, got 2.5"),
    (lambda m, g: g.static(samples=0), V, "Model.static: samples must be a whole number from 1 to 1000000, got 0"),
    (lambda m, g: g.static(samples="8"), T, "Model.static: samples must be a whole number, got '8' (str)"),
    (lambda m, g: g.static(mesh_angle_deg=math.nan), V,
     "Model.static: mesh_angle_deg must be a finite number from -3.6e+08 to 3.6e+08, got nan"),
    (lambda m, g: g.static(mesh_angle_deg=1e20), V,
     "Model.static: mesh_angle_deg must be a finite number from -3.6e+08 to 3.6e+08, got 1e+20"),
    (lambda m, g: g.modes(count=2 ** 40), V, "Model.modes: count must be a whole number from 0 to 1000000, got 1099511627776"),
    (lambda m, g: g.modes(count=2.9), V, "Model.modes: count must be a whole number from 0 to 1000000, got 2.9"),
    (lambda m, g: g.modes(count=-1), V, "Model.modes: count must be a whole number from 0 to 1000000, got -1"),
    (lambda m, g: g.modes(count=None), T, "Model.modes: count must be a whole number, got None (NoneType)"),
    (lambda m, g: g.modes(samples=False), T, "Model.modes: samples must be a whole number, got False (bool)"),
    (lambda m, g: g.modes(mesh_angle_deg="0"), T, "Model.modes: mesh_angle_deg must be a number, got '0' (str)"),
    # signals
    (lambda m, g: hertz.spectrum(np.ones(16), math.nan), V, "spectrum: fs must be a finite number > 0, got nan"),
    (lambda m, g: hertz.spectrum(np.ones(16), 0), V, "spectrum: fs must be a finite number > 0, got 0"),
    (lambda m, g: hertz.spectrum(np.ones(16), "1000"), T, "spectrum: fs must be a number, got '1000' (str)"),
    (lambda m, g: hertz.spectrum(np.ones(4), 1000), V, "spectrum: a spectrum needs at least 8 samples, got 4"),
    (lambda m, g: hertz.spectrum(np.ones((4, 4)), 1000), V, "spectrum: x must be 1-D, got shape (4, 4)"),
    (lambda m, g: hertz.spectrum([1.0] * 8 + [math.nan], 1000), V,
     "spectrum: x holds NaN or infinite values (the first at index 8)"),
    (lambda m, g: hertz.envelope_spectrum(np.ones(1024), 1000, band=(300, 100)), V,
     "envelope_spectrum: band (300, 100) Hz must have lo < hi (hi 0: fs/2 = 500 Hz)"),
    (lambda m, g: hertz.envelope_spectrum(np.ones(1024), 1000, band=(math.nan, 100)), V,
     "envelope_spectrum: band[0] must be a finite number from 0 to 500, got nan"),
    (lambda m, g: hertz.envelope_spectrum(np.ones(1024), 1000, band=(100, 900)), V,
     "envelope_spectrum: band[1] must be a finite number from 0 to 500, got 900"),
    (lambda m, g: hertz.envelope_spectrum(np.ones(1024), 1000, band=(100,)), V,
     "envelope_spectrum: band must have 2 entries, got 1"),
    (lambda m, g: hertz.envelope_spectrum(np.ones(1024), 1000, band="1:2"), T,
     "envelope_spectrum: band must be a list or tuple, got '1:2' (str)"),
    # sweeps and datasets
    (lambda m, g: hertz.sweep({"model": "models/bearing_rig.lua"}, out="/tmp/x", jobs=-3), V,
     "sweep: jobs must be a whole number from 0 to 4096, got -3"),
    (lambda m, g: hertz.sweep({"model": "models/bearing_rig.lua"}, out="/tmp/x", jobs=2.5), V,
     "sweep: jobs must be a whole number from 0 to 4096, got 2.5"),
    (lambda m, g: hertz.sweep({"model": "models/bearing_rig.lua"}, out="/tmp/x\0"), V,
     "sweep: out holds a NUL character: '/tmp/x\\x00'"),
    (lambda m, g: hertz.sweep(5, out="/tmp/x"), T, "sweep: spec must be a path (str or os.PathLike), got 5 (int)"),
    (lambda m, g: hertz.sweep({"model": "m.lua"}, out="/tmp/x", dry_run="yes"), T,
     "sweep: dry_run must be True or False, got 'yes' (str)"),
    (lambda m, g: hertz.sweep({"model": "m.lua"}, out="/tmp/x", progress=3), T, "sweep: progress must be callable, got 3 (int)"),
    (lambda m, g: hertz.sweep({"model": "m.lua"}, out="/tmp/x", shard=(2, 2)), V,
     "sweep: shard[0] (the index) must be a whole number from 0 to 1, got 2"),
    (lambda m, g: hertz.sweep({"model": "m.lua"}, out="/tmp/x", shard=(0, 1.5)), V,
     "sweep: shard[1] (the count) must be a whole number from 1 to 1073741824, got 1.5"),
    (lambda m, g: hertz.merge(None), T, "merge: out must be a path (str or os.PathLike), got None (NoneType)"),
    (lambda m, g: hertz.open_dataset("a\0b"), V, "open_dataset: path holds a NUL character: 'a\\x00b'"),
]


@pytest.fixture(scope="module")
def models():
    os.chdir(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    return hertz.Model(TWO_MASS), hertz.Model(GEARBOX)


@pytest.mark.parametrize("i", range(len(CASES)))
def test_bad_argument(models, i):
    call, kind, msg = CASES[i]
    with pytest.raises(hertz.ModelError) as e:
        call(*models)
    assert type(e.value).__name__ == kind
    assert str(e.value) == msg
    assert isinstance(e.value, TypeError if kind == T else ValueError)


def test_results_refuse_bad_names(models):
    m, _ = models
    r = m.run(t_end=0.01)
    with pytest.raises(hertz.ModelTypeError, match=r"^Result\[\]: the channel name must be a string, got 0 \(int\)$"):
        r[0]
    with pytest.raises(hertz.ModelError, match=r"^Result.to_csv: path holds a NUL character"):
        r.to_csv("a\0.csv")
    with pytest.raises(hertz.ModelTypeError, match=r"^Result.to_npy: path must be a path"):
        r.to_npy(1)


def test_what_is_taken_is_still_taken(models):
    m, g = models
    # whole floats are counts, numpy scalars are numbers and bools
    r = m.run(t_end=np.float64(0.01), fs=1000, max_steps=500.0, fd_jacobian=np.bool_(False), atol={"displacement": 1e-9})
    assert len(r.t) == 10 and r.options["max_steps"] == 500
    assert len(g.modes(count=np.int64(3)).frequency_hz) == 3
    f, a = hertz.envelope_spectrum(np.random.default_rng(1).random(1024), 1000, band=(100, 0))
    assert len(f) == len(a) > 0


def test_dense_modes_budget():
    """The dense eigen-solve is refused above HERTZ_MAX_LINEAR_GFLOP before it starts; raising the
    budget lets it run."""
    big = hertz.Model("bench/models/spring_chain.lua", bodies=1500)
    with pytest.raises(hertz.ModelError) as e:
        big.modes()
    assert str(e.value) == ("modes: the damped state-space eigenproblem of 1500 DOFs costs about 675 GFLOP, "
                            "above the limit of 300 GFLOP (raise it with HERTZ_MAX_LINEAR_GFLOP)")
    small = hertz.Model("bench/models/spring_chain.lua", bodies=100)  # 0.2 GFLOP
    old = os.environ.get("HERTZ_MAX_LINEAR_GFLOP")
    try:
        os.environ["HERTZ_MAX_LINEAR_GFLOP"] = "1"
        assert len(small.modes().frequency_hz) == 100
        small4 = hertz.Model("bench/models/spring_chain.lua", bodies=200)  # 1.6 GFLOP
        with pytest.raises(hertz.ModelError, match="above the limit of 1 GFLOP"):
            small4.modes()
        os.environ["HERTZ_MAX_LINEAR_GFLOP"] = "2"
        assert len(small4.modes().frequency_hz) == 200
    finally:
        if old is None:
            os.environ.pop("HERTZ_MAX_LINEAR_GFLOP", None)
        else:
            os.environ["HERTZ_MAX_LINEAR_GFLOP"] = old
