"""The package and the CLI: the same settings give the same bytes."""
import os

import numpy as np
import pytest

import hertz
from conftest import GEARBOX, TWO_MASS


def _sidecar_lines(path):
    # the sidecars differ only in the data file's name and the wall-clock times
    data_file = "file: " + os.path.basename(path)[: -len(".yaml")]
    with open(path) as f:
        return [l for l in f if not l.strip().startswith(("wall_s:", "start_s:")) and l.strip() != data_file]


@pytest.mark.parametrize("ext", [".csv", ".npy"])
def test_reference_gearbox_bit_identical(cli, tmp_path, ext):
    args = dict(t_end=0.05, settle=0.02, fs=20000)
    ref = tmp_path / ("cli" + ext)
    cli("run", GEARBOX, "--set", "defect=outer", "--set", "speed_rpm=1500", "--t-end", "0.05",
        "--settle", "0.02", "--fs", "20000", "--out", ref, "--quiet")
    r = hertz.Model(GEARBOX, defect="outer", speed_rpm=1500).run(**args)
    mine = tmp_path / ("py" + ext)
    assert r.to_csv(mine) if ext == ".csv" else r.to_npy(mine)
    assert ref.read_bytes() == mine.read_bytes()
    assert _sidecar_lines(str(ref) + ".yaml") == _sidecar_lines(str(mine) + ".yaml")
    if ext == ".npy":  # and the arrays in memory are those of the file
        a = np.load(ref)
        assert np.array_equal(a[:, 0], r.t) and np.array_equal(a[:, 1:].T, r.data)


def test_ida_run_bit_identical(cli, tmp_path):
    ref = tmp_path / "cli.csv"
    cli("run", TWO_MASS, "--set", "x0_mm=3", "--solver", "ida", "--rtol", "1e-8", "--t-end", "0.2",
        "--out", ref, "--quiet")
    r = hertz.Model(TWO_MASS, x0_mm=3).run(solver="ida", rtol=1e-8, t_end=0.2)
    r.to_csv(tmp_path / "py.csv")
    assert ref.read_bytes() == (tmp_path / "py.csv").read_bytes()


def test_default_file_name(tmp_path, monkeypatch):
    r = hertz.Model(os.path.abspath(TWO_MASS)).run(t_end=0.01)
    monkeypatch.chdir(tmp_path)
    assert r.to_csv() == "two_mass.csv" and (tmp_path / "two_mass.csv.yaml").exists()
    with pytest.raises(ValueError):
        r.to_csv("x.npy")
