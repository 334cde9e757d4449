"""Models from Python: parameters, their errors (the CLI's messages, file:line), introspection."""
import math

import numpy as np
import pytest

import hertz
from conftest import GEARBOX, TWO_MASS


def test_params_values_defaults_units_docs():
    m = hertz.Model(TWO_MASS, x0_mm=2.5, k=2e4)
    p = m.params
    assert list(p) == ["mass", "k", "c", "x0_mm"]
    assert p["x0_mm"] == hertz.Param("x0_mm", 2.5, 1.0, "mm", "initial displacement of m1", "number",
                                     None, -math.inf, math.inf, True)
    assert p["k"].value == 2e4 and p["k"].default == 1e4 and p["k"].unit == "N/m"
    assert p["mass"].min == 0 and not p["mass"].overridden and p["mass"].doc == "each mass"


def test_params_string_bool_choices():
    m = hertz.Model(GEARBOX, defect="outer", spall=True, speed_rpm=1200)
    p = m.params
    assert p["defect"].value == "outer" and p["defect"].default == "none"
    assert p["defect"].choices == ["none", "outer", "inner", "ball"]
    assert p["spall"].value is True and p["spall"].default is False and p["spall"].type == "bool"
    assert p["speed_rpm"].value == 1200.0 and p["speed_rpm"].unit == "rpm"
    assert p["defect_bearing"].min == 1 and p["defect_bearing"].max == 4


def declared_at(path, name):
    """the line of a model file that declares parameter `name` (the line the engine names)"""
    with open(path) as f:
        for i, line in enumerate(f, 1):
            if 'name = "%s"' % name in line:
                return i
    raise AssertionError("%s declares no parameter %s" % (path, name))


GEARBOX_DEFECT_LINE = declared_at(GEARBOX, "defect")

# (keyword arguments, the same --set, expected message)
BAD = [
    (TWO_MASS, {"k": "abc"}, ["k=abc"],
     "models/examples/two_mass.lua:10: param 'k' expects a number in N/m, got 'abc'", 10),
    (TWO_MASS, {"mass": -1}, ["mass=-1"],
     "models/examples/two_mass.lua:9: param 'mass' = -1 is out of range [0, inf] kg", 9),
    (TWO_MASS, {"foo": 1}, ["foo=1"],
     "set foo: the model declares no parameter 'foo' (it has: mass, k, c, x0_mm)", None),
    (GEARBOX, {"defect": "bad"}, ["defect=bad"],
     "models/gearbox_24dof.lua:%d: param 'defect' must be one of none|outer|inner|ball, got 'bad'"
     % GEARBOX_DEFECT_LINE, GEARBOX_DEFECT_LINE),
    (GEARBOX, {"spall": "maybe"}, ["spall=maybe"], None, None),
    (GEARBOX, {"defect_bearing": 5}, ["defect_bearing=5"], None, None),
]


@pytest.mark.parametrize("path,kw,sets,msg,line", BAD)
def test_parameter_errors_are_the_clis(cli, path, kw, sets, msg, line):
    with pytest.raises(hertz.ModelError) as ei:
        hertz.Model(path, **kw)
    e = ei.value
    args = ["params", path]
    for s in sets:
        args += ["--set", s]
    p = cli(*args, check=False)
    assert p.returncode == 1 and e.code == 1
    assert p.stderr.splitlines()[-1] == "hertz: error: " + str(e)  # the very same message
    if msg is not None:
        assert str(e) == msg
    assert e.file == path  # the model file, with the declaration's line when the engine names one
    if line is not None:
        assert e.line == line
    assert isinstance(e, ValueError) and isinstance(e, hertz.HertzError)


def test_bool_and_float_arguments_read_as_the_cli_text(cli):
    # True -> "true"; floats keep every digit (repr reads back to the same double)
    m = hertz.Model(GEARBOX, spall=True, load_Nm=0.1 + 0.2)
    assert m.params["spall"].value is True
    assert m.params["load_Nm"].value == 0.1 + 0.2
    with pytest.raises(TypeError, match="parameter x0_mm expects a number, a string or a bool"):
        hertz.Model(TWO_MASS, x0_mm=[1])


def test_missing_model_file():
    with pytest.raises(hertz.HertzIOError) as ei:
        hertz.Model("models/no_such_model.lua")
    assert str(ei.value) == "models/no_such_model.lua: cannot open model file: No such file or directory"
    assert ei.value.code == 3 and isinstance(ei.value, OSError)


def test_model_error_with_line_in_a_broken_model():
    with pytest.raises(hertz.ModelError) as ei:
        hertz.Model("tests/models/bad/negative_mass.lua")
    assert ei.value.file == "tests/models/bad/negative_mass.lua" and isinstance(ei.value.line, int)
    assert str(ei.value).startswith("tests/models/bad/negative_mass.lua:%d: " % ei.value.line)


def test_dofs_channels_elements():
    m = hertz.Model(TWO_MASS, x0_mm=2)
    assert m.name == "two_mass" and m.nstate == 4
    assert m.dofs == [hertz.Dof("m1.x", "displacement", 1.0, 0.002, 0.0, "m1"),
                      hertz.Dof("m2.x", "displacement", 1.0, 0.0, 0.0, "m2")]
    assert [tuple(c) for c in m.channels] == [("x1", "m", "displacement"), ("x2", "m", "displacement"),
                                             ("a2", "m/s^2", "acceleration"), ("f2", "N", "element")]
    el = {e.name: e for e in m.elements}
    assert el["k2"].type == "spring" and el["k2"].dofs == ["m1.x", "m2.x"]
    assert el["k2"].source == "models/examples/two_mass.lua:18"
    assert ("force", "N") in el["k2"].outputs
    assert m.defaults == {"t_end": 1.0, "settle": 0.0, "fs": 2000.0}


def test_freqs_match_the_cli(cli):
    m = hertz.Model(GEARBOX)
    f = m.freqs()
    assert f["bearing1"]["BPFO"] == pytest.approx(87.5, abs=1e-9)
    assert f["bearing1"]["BPFI"] == pytest.approx(137.5, abs=1e-9)
    assert f["mesh"]["GMF"] == pytest.approx(575.0, abs=1e-9)  # 23 teeth x 25 Hz
    table = cli("freqs", GEARBOX).stdout.splitlines()
    cols = table[0].split()[2:]
    for row in table[1:]:
        name, *vals = row.split()
        for c, v in zip(cols, vals):
            if v != "-":
                assert "%.3f" % f[name][c] == v


def test_element_types_listed():
    names = [n for n, _ in hertz.element_types()]
    assert {"body", "spring", "ball_bearing", "gear_mesh"} <= set(names)


def test_modes_and_static_are_not_in_this_build():
    m = hertz.Model(TWO_MASS)
    if not hertz.HAS_LINEAR:
        with pytest.raises(NotImplementedError):
            m.modes()
        with pytest.raises(NotImplementedError):
            m.static()


def test_help_and_docstrings():
    assert "keyword arguments" in hertz.Model.__doc__
    assert "bit-identical" in hertz.Model.run.__doc__
    assert hertz.ModelError.__doc__.startswith("The model, a parameter or an option is wrong")
    import typing

    assert typing.get_type_hints(hertz.Model.run)["return"] is hertz.Result
    assert typing.get_type_hints(hertz.sweep)["return"] is hertz.Dataset


def test_pickle_recompiles_the_same_model():
    import pickle

    m = hertz.Model(TWO_MASS, x0_mm=2.5, k=2e4)
    m2 = pickle.loads(pickle.dumps(m))
    assert m2.params == m.params
    assert np.array_equal(m2.run(t_end=0.05).data, m.run(t_end=0.05).data)
