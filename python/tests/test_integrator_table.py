"""Every integrator of the engine's table, from every front end.

The table (engine/solve/integrators.c) is the only list of integrators: the CLI's `hertz run
--solver`, a sweep file's `sim.solver` and `Model.run(solver=)` all take its names, and the sidecar
names the one that ran with the table's name and label.  So a new integrator is its own file plus
its line in the table, and this test runs it from all three without being edited.
"""
import os
import re

import numpy as np
import pytest

import hertz
from conftest import ROOT, TWO_MASS

SOLVERS = hertz.solvers()
T_END = 0.05


def _sidecar_solver(path):
    """integrator and method of a sidecar's solver block"""
    text = open(path).read()
    block = text[text.index("\nsolver:\n"):]
    return (re.search(r"\n  integrator: (.*)\n", block).group(1),
            re.search(r"\n  method: (.*)\n", block).group(1))


def test_the_table_is_listed():
    names = [s["name"] for s in SOLVERS]
    # the three built-ins, in the order of hz_solver (HZ_CVODE, HZ_IDA, HZ_ERK), then any later one
    assert names[:3] == ["cvode", "ida", "erk"]
    assert [s["label"] for s in SOLVERS[:3]] == ["CVODE", "IDA", "ARKODE (ERK)"]
    assert [(s["constraints"], s["implicit"], s["linsol"]) for s in SOLVERS[:3]] == [
        (False, True, True), (True, True, True), (False, False, False)]
    assert len(set(names)) == len(names)


def test_the_cli_lists_the_table(cli):
    names = [s["name"] for s in SOLVERS]
    listed = ", ".join(names[:-1]) + " or " + names[-1]
    assert cli("run", "--help").stdout.splitlines()[-1] == "integrators: " + listed
    p = cli("run", TWO_MASS, "--solver", "rk4", check=False)
    assert p.returncode == 1
    assert p.stderr == "hertz run: --solver must be %s, got 'rk4' (see 'hertz run --help')\n" % listed


def test_python_names_the_table_in_its_message():
    names = [s["name"] for s in SOLVERS]
    listed = ", ".join(names[:-1]) + " or " + names[-1]
    with pytest.raises(hertz.ModelError) as e:
        hertz.Model(TWO_MASS).run(solver="rk4")
    assert str(e.value) == "solver must be %s, got 'rk4'" % listed
    with pytest.raises(hertz.ModelError) as e:
        hertz.Model(TWO_MASS).run(linsol="lu")
    assert str(e.value) == "linsol must be klu, dense, klu-full or lapack, got 'lu'"


@pytest.mark.parametrize("s", SOLVERS, ids=[s["name"] for s in SOLVERS])
def test_every_integrator_from_every_front_end(cli, tmp_path, s):
    name, label = s["name"], s["label"]
    # the CLI
    csv = tmp_path / "cli.csv"
    cli("run", TWO_MASS, "--solver", name, "--t-end", T_END, "--out", csv, "--quiet")
    assert _sidecar_solver(str(csv) + ".yaml") == (name, label)
    # Python: the same samples, the same sidecar words
    r = hertz.Model(TWO_MASS).run(solver=name, t_end=T_END)
    assert (r.meta["solver"]["integrator"], r.meta["solver"]["method"]) == (name, label)
    assert r.options["solver"] == name
    r.to_csv(tmp_path / "py.csv")
    assert csv.read_bytes() == (tmp_path / "py.csv").read_bytes()
    assert _sidecar_solver(str(tmp_path / "py.csv") + ".yaml") == (name, label)
    # a one-case sweep with the solver option: the same samples and steps
    sweep = tmp_path / "one.yaml"
    sweep.write_text("model: %s\nsim: {t_end: %g, solver: %s}\n" % (os.path.join(ROOT, TWO_MASS), T_END, name))
    out = tmp_path / "sweep"
    cli("sweep", sweep, "--out", out, "--jobs", "1")
    assert '"sim.solver": "%s"' % name in (out / "dataset.yaml").read_text()
    ds = hertz.open_dataset(out)
    assert len(ds) == 1 and ds.manifest[0]["status"] == "ok"
    assert int(ds.manifest[0]["steps"]) == r.stats["steps"]
    assert sorted(ds[0].channels) == sorted(r.channels)
    for k, c in enumerate(r.channels):
        assert np.array_equal(ds[0][c], r.data[k]), c


def test_sweep_t_end_and_duration_are_one_setting(cli, tmp_path):
    model = os.path.join(ROOT, TWO_MASS)
    a, b, both = tmp_path / "a.yaml", tmp_path / "b.yaml", tmp_path / "both.yaml"
    a.write_text("model: %s\nsim: {duration: 0.05}\n" % model)
    b.write_text("model: %s\nsim: {t_end: 0.05}\n" % model)
    both.write_text("model: %s\nsim: {t_end: 0.05, duration: 0.05}\n" % model)
    out = tmp_path / "d"
    cli("sweep", a, "--out", out, "--jobs", "1")
    ident = (out / "dataset.yaml").read_text()
    # the other spelling is the same sweep: the folder takes it, and its one case is done already
    p = cli("sweep", b, "--out", out, "--jobs", "1")
    assert p.stderr.splitlines()[-1] == "hertz sweep: resuming, 1 cases already done", p.stderr
    assert (out / "dataset.yaml").read_text() == ident
    assert hertz.open_dataset(out).manifest[0]["samples"] == 100
    p = cli("sweep", both, "--out", tmp_path / "e", check=False)
    assert p.returncode == 1
    assert p.stderr == ("hertz: error: %s:2:30: sim: t_end and duration are the same setting; give one"
                        " of them\n" % both)
    p = cli("sweep", b, "--out", tmp_path / "f", "--dry-run", check=False)
    assert p.returncode == 0, p.stderr
    bad = tmp_path / "bad.yaml"
    bad.write_text("model: %s\nsim: {t_end: 0}\n" % model)
    p = cli("sweep", bad, "--out", tmp_path / "g", check=False)
    assert "bad.yaml:2:14: sim.t_end must be > 0" in p.stderr, p.stderr
