"""Datasets from strangers: the manifest's case files stay inside the dataset folder, a broken
case file names itself, and a dataset folder takes only the sweep that made it."""
import os

import pytest

import hertz

OUTSIDE = "a case file must be a name inside the dataset folder"


def _dataset(tmp_path, file_value, status="ok"):
    d = tmp_path / "ds"
    d.mkdir(exist_ok=True)
    with open(d / "manifest.csv", "w", newline="") as f:
        f.write("case,file,status,fault\n")
        f.write('0,"%s",%s,healthy\n' % (file_value.replace('"', '""'), status))
    return d


@pytest.mark.parametrize("name, why", [
    ("../../../../etc/passwd", "has a '..' component"),
    ("sub/../../x.h5", "has a '..' component"),
    ("/etc/passwd", "is an absolute path"),
    ("./case_000000.h5", "has a '.' component"),
    ("a//b.h5", "has an empty component"),
    ("case\x00.h5", "holds a NUL or control character"),
    ("case\n.h5", "holds a NUL or control character"),
    ("x" * 256 + ".h5", "has a component longer than 255 bytes"),
    ("/".join(["d" * 200] * 21), "is longer than 4096 bytes"),
])
def test_a_case_file_outside_the_folder_is_refused(tmp_path, name, why):
    d = _dataset(tmp_path, name)
    with pytest.raises(hertz.HertzIOError) as e:
        hertz.open_dataset(d)
    msg = str(e.value)
    assert msg.startswith("%s:2: case 0: case file '" % (d / "manifest.csv")), msg
    assert msg.endswith("' %s; %s" % (why, OUTSIDE)), msg
    assert isinstance(e.value, OSError)


def test_a_symlink_that_leaves_the_folder_is_refused(tmp_path):
    d = _dataset(tmp_path, "case_000000.h5")
    os.symlink("/etc/passwd", d / "case_000000.h5")
    with pytest.raises(hertz.HertzIOError) as e:
        hertz.open_dataset(d)
    assert str(e.value) == (
        "%s:2: case 0: case file 'case_000000.h5' leads outside the dataset folder (through a "
        "symbolic link); %s" % (d / "manifest.csv", OUTSIDE))
    os.unlink(d / "case_000000.h5")  # and a folder that is itself a link out
    os.symlink("/etc", d / "sub")
    d = _dataset(tmp_path, "sub/passwd")
    with pytest.raises(hertz.HertzIOError, match="leads outside the dataset folder"):
        hertz.open_dataset(d)


def test_a_failed_case_without_a_file_is_fine(tmp_path):
    ds = hertz.open_dataset(_dataset(tmp_path, "", status="failed"))
    assert len(ds) == 0 and len(ds.failed) == 1 and ds.failed[0]["file"] == ""


def _two_cases(tmp_path):
    spec = {"model": "models/examples/two_mass.lua", "sim": {"duration": 0.01, "fs": 1000},
            "axes": {"k": [1e4, 2e4]}}
    return hertz.sweep(spec, out=tmp_path / "ds", jobs=1, progress=False), spec


def test_a_link_inside_the_folder_and_a_truncated_file(tmp_path):
    ds, _ = _two_cases(tmp_path)
    d = tmp_path / "ds"
    assert [c.attrs["k"] for c in ds] == [1e4, 2e4]
    # a case file moved into a subfolder, linked from its old name: still inside, still read
    os.mkdir(d / "keep")
    os.rename(d / "case_000001.h5", d / "keep" / "case_000001.h5")
    os.symlink("keep/case_000001.h5", d / "case_000001.h5")
    x = hertz.open_dataset(d)[1]["x2"]
    assert x.shape == (10,)
    # truncated: the error names the file and the case, and is an OSError
    p = d / "case_000000.h5"
    size = os.path.getsize(p)
    with open(p, "r+b") as f:
        f.truncate(size // 2)
    case = hertz.open_dataset(d)[0]
    with pytest.raises(hertz.HertzIOError) as e:
        case["x2"]
    msg = str(e.value)
    assert msg.startswith("%s (case 0): cannot read it as HDF5: " % p), msg
    assert "truncated file" in msg, msg
    # ... and a file swapped for a link out after the manifest was read is refused at its open
    ds1 = hertz.open_dataset(d)
    os.unlink(d / "keep" / "case_000001.h5")
    os.rmdir(d / "keep")
    os.symlink("/etc", d / "keep")
    with pytest.raises(hertz.HertzIOError, match="leads outside the dataset folder"):
        ds1[1]["x2"]


def test_the_sweep_refuses_to_resume_another_sweep(tmp_path):
    ds, spec = _two_cases(tmp_path)
    # the same sweep (its numbers written otherwise, its keys in another order): resumes
    same = {"axes": {"k": ["1e4", 20000]}, "sim": {"fs": 1000.0, "duration": 0.01}, "model": spec["model"]}
    again = hertz.sweep(same, out=tmp_path / "ds", jobs=1, progress=False)
    assert again.report["skipped"] == 2 and again.report["done"] == 0
    other = dict(spec, axes={"k": [1e4, 3e4]}, sim={"duration": 0.02, "fs": 1000})
    with pytest.raises(hertz.ModelError) as e:
        hertz.sweep(other, out=tmp_path / "ds", jobs=1, progress=False)
    assert str(e.value) == (
        "%s holds the dataset of another sweep, so this one cannot resume there: axes.k is "
        "[10000, 20000] there, [10000, 30000] in this sweep; sim.duration is 0.01 there, 0.02 in "
        "this sweep; write this sweep to another folder" % (tmp_path / "ds"))
    assert sorted(n for n in os.listdir(tmp_path / "ds") if n.endswith(".rec")) == [
        "case_000000.rec", "case_000001.rec"]
    assert [c.attrs["k"] for c in hertz.open_dataset(tmp_path / "ds")] == [1e4, 2e4]
