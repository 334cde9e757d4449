"""Builds the hertz Python package from the repository's C sources.

The engine is compiled by the repository's own CMake project (the static, position-independent
library `hertz_core`, with the project's flags, so that runs are bit-identical to the `hertz`
command) in a scratch folder, then linked into the extension hertz._core together with the Debian
libraries it needs (read from the hertz.pc that CMake writes, and pkg-config).  No prior `make`.

    pip install ./python --no-build-isolation --no-index    # a virtualenv, offline
    make python                                             # the build tree, for `make test`

HERTZ_BUILD_DIR=<dir> reuses an existing CMake build folder of the repository instead.
"""
import os
import re
import shlex
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def _version():
    with open(os.path.join(ROOT, "include", "hertz.h")) as f:
        return re.search(r'#define HZ_VERSION "([^"]+)"', f.read()).group(1)


def _run(cmd, **kw):
    print("hertz setup:", " ".join(shlex.quote(c) for c in cmd), flush=True)
    subprocess.check_call(cmd, **kw)


def _pc_field(pc, field):
    with open(pc) as f:
        for line in f:
            if line.startswith(field + ":"):
                return line.split(":", 1)[1].strip()
    return ""


class BuildHertz(build_ext):
    """build_ext that first builds the engine library with CMake."""

    def build_extensions(self):
        bdir = os.environ.get("HERTZ_BUILD_DIR")
        if bdir:
            bdir = os.path.abspath(bdir)
        else:
            bdir = os.path.abspath(os.path.join(self.build_temp, "hertz-cmake"))
        if not os.path.exists(os.path.join(bdir, "CMakeCache.txt")):
            _run(["cmake", "-S", ROOT, "-B", bdir, "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
                  "-DBUILD_TESTING=OFF"])
        jobs = str(os.cpu_count() or 1)
        _run(["cmake", "--build", bdir, "--target", "hertz_core", "-j", jobs])
        lib = os.path.join(bdir, "libhertz.a")
        pc = os.path.join(bdir, "hertz.pc")
        if not os.path.exists(lib) or not os.path.exists(pc):
            sys.exit("hertz setup: %s or %s is missing after the CMake build" % (lib, pc))
        # Libs: -L${libdir} -lhertz <sundials> <klu> -lpthread -ldl -lm ; Requires: lua5.4 ...
        libs = [a for a in shlex.split(_pc_field(pc, "Libs")) if not a.startswith("-L$")
                and a != "-lhertz"]
        requires = _pc_field(pc, "Requires").split()
        flags = subprocess.check_output(["pkg-config", "--cflags", "--libs"] + requires, text=True)
        import numpy

        for ext in self.extensions:
            ext.include_dirs += [os.path.join(ROOT, "include"), numpy.get_include()]
            ext.extra_objects = [lib]
            ext.extra_link_args = libs + shlex.split(flags)
            ext.depends = [lib] + [os.path.join(ROOT, "include", h)
                                   for h in os.listdir(os.path.join(ROOT, "include"))]
        super().build_extensions()


setup(
    name="hertz",
    version=_version(),
    description="Run hertz vibration models and sweeps from Python; results as NumPy arrays",
    long_description=__doc__,
    packages=["hertz"],
    package_data={"hertz": ["py.typed", "*.pyi"]},
    python_requires=">=3.9",
    install_requires=[],  # numpy, h5py, PyYAML: from Debian (python3-numpy, python3-h5py, python3-yaml)
    ext_modules=[Extension("hertz._core", [os.path.join("src", "hertz_core.c")],
                           extra_compile_args=["-std=gnu11", "-Wall", "-Wextra",
                                               "-Wno-unused-parameter", "-Wno-missing-field-initializers"])],
    cmdclass={"build_ext": BuildHertz},
    zip_safe=False,
)
