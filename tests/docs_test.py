#!/usr/bin/env python3
"""What the user reads against what the program does.

1. Every command's --help: exit 0, starts with its usage line, and holds no printf residue (a
   literal "%%", or a conversion such as "%s" or "%ld" that was meant for printf).
2. `hertz elements`: every parameter an element's check refuses to miss ("is required" in
   elements/*.c) and every HZE_REQUIRED one is marked [required...].
3. Defaults the docs state: in README.md's table of shipped models and docs/models.md, every
   "`name` (V by default)", "`name` (default V)" and "`a`, `b` ..., all off by default" against
   `hertz params MODEL`; in docs/elements/TYPE.md, every "`name` (default V)" against
   `hertz elements TYPE`.
4. Every listed choice of every shipped model (`hertz params`' "(a|b|c)") compiles with no warning
   (`hertz freqs --set NAME=VALUE`).

usage: docs_test.py HERTZ SRC
"""
import os
import re
import subprocess
import sys

HERTZ, SRC = sys.argv[1], sys.argv[2]
failures = 0


def ok(msg):
    print(f"ok    {msg}")


def bad(msg):
    global failures
    failures += 1
    print(f"FAIL  {msg}")


def hertz(*args):
    p = subprocess.run([HERTZ, *args], cwd=SRC, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


# ---- 1. help texts -------------------------------------------------------------------------
PRINTF = re.compile(r"%%|%[-+ #0-9.*]*(hh|h|ll|l|z|j|t)?[diouxXeEfgGaAcspn]")
rc, top, _ = hertz("--help")
commands = [ln.split()[0] for ln in top.splitlines()[1:] if ln.startswith("  ") and ln.split()
            and not ln.split()[0].startswith("-")]
if rc != 0 or len(commands) < 10:
    bad(f"hertz --help lists {len(commands)} commands (status {rc})")
for text, name in [(top, "hertz --help")] + [(None, c) for c in commands]:
    if text is None:
        rc, text, err = hertz(name, "--help")
        if rc != 0 or not text.startswith(f"usage: hertz {name}"):
            bad(f"hertz {name} --help: status {rc}, begins {text[:40]!r} {err[:80]!r}")
            continue
    residue = [m.group(0) for m in PRINTF.finditer(text)]
    if residue:
        bad(f"{name} help holds printf residue {residue}")
ok(f"{len(commands)} commands' help: usage line, no '%%' and no printf conversion")

# ---- 2. required parameters ----------------------------------------------------------------
marked = 0
for fn in sorted(os.listdir(os.path.join(SRC, "elements"))):
    if not fn.endswith(".c"):
        continue
    src = open(os.path.join(SRC, "elements", fn)).read()
    tm = re.search(r'\.name\s*=\s*"([a-z_0-9]+)"', src)
    if not tm:
        continue
    etype = tm.group(1)
    names = dict(re.findall(r'\[(P_[A-Z0-9_]+)\]\s*=\s*\{"([a-z_0-9A-Z]+)"', src))
    want = set()
    for call in re.finditer(r'hze_fail\(b,([^"]*)"is required', src):
        want |= {names[t] for t in re.findall(r"P_[A-Z0-9_]+", call.group(1)) if t in names}
    for pname, body in re.findall(r'\[P_[A-Z0-9_]+\]\s*=\s*\{"([a-zA-Z_0-9]+)"([^}]*)\}', src):
        if re.search(r"\bHZE_REQUIRED\b", body):
            want.add(pname)
    if not want:
        continue
    rc, out, err = hertz("elements", etype)
    for pname in sorted(want):
        line = next((ln for ln in out.splitlines() if ln.startswith("  ") and ln.split()[:1] == [pname]),
                    None)
        if line is None or "[required" not in line:
            bad(f"hertz elements {etype}: '{pname}' is required by the element, shown as {line!r}")
        else:
            marked += 1
ok(f"hertz elements marks the {marked} parameters the elements require")
rc, out, _ = hertz("elements", "gear_mesh")
for pname in ("bore_pinion", "bore_gear", "width"):
    line = next((ln for ln in out.splitlines() if ln.split()[:1] == [pname]), "")
    if "[required without a constant `stiffness`" not in line:
        bad(f"gear_mesh {pname}: {line!r}")
ok("gear_mesh: bore_pinion, bore_gear and width say when they are required")

# ---- 3. defaults the docs state --------------------------------------------------------------
UNITS = {"µm": 1e-6, "um": 1e-6, "mm": 1e-3, "%": 1e-2, "°": 1.0, "Hz": 1.0, "rpm": 1.0, "N": 1.0}
OFF = {"0", "false", "none"}


def same(doc_value, actual):
    doc_value = doc_value.strip().strip("`").replace("−", "-")
    if doc_value == actual:
        return True
    m = re.fullmatch(r"([-+0-9.eE]+)\s*(µm|um|mm|%|°|Hz|rpm|N)?", doc_value)
    try:
        a = float(actual)
    except ValueError:
        return False
    if not m:
        return False
    v = float(m.group(1))
    scale = UNITS.get(m.group(2) or "", 1.0)
    return abs(v * scale - a) <= 1e-9 * max(1.0, abs(a)) or abs(v - a) <= 1e-9 * max(1.0, abs(a))


PARAMS_CACHE = {}


def model_defaults(model):
    if model not in PARAMS_CACHE:
        rc, out, err = hertz("params", model)
        if rc != 0:
            bad(f"hertz params {model}: {err.strip()}")
        rows = {}
        for ln in out.splitlines()[1:]:
            f = ln.split()
            if len(f) >= 3:
                rows[f[0]] = f[2]
        PARAMS_CACHE[model] = rows
    return PARAMS_CACHE[model]


STATED = [re.compile(r"`([a-zA-Z_0-9]+)`\s*\(([^()`]+?) by default\)"),
          re.compile(r"`([a-zA-Z_0-9]+)`\s*\((?:[^(),]*,\s*)?default:?\s*([^,;()]+?)[,;)]"),
          re.compile(r"`([a-zA-Z_0-9]+)`[^.;:()`]{0,30}, default ([^\s,;:)]+)"),
          re.compile(r"`([a-zA-Z_0-9]+)`\s*=\s*([^\s,;]+) by default"),
          re.compile(r"`([a-zA-Z_0-9]+) = \"?[^\"`]+\"?` \(default ([^()]+?)\)"),
          re.compile(r"`([a-zA-Z_0-9]+) = \"?([^\"`]+)\"?`,? \(?(?:the )?default\b(?! [0-9])")]


def check_text(text, defaults, where):
    """The defaults a passage states about the parameters in `defaults`; returns how many."""
    n = 0
    text = re.sub(r"\s+", " ", text)
    for rx in STATED:
        for m in rx.finditer(text):
            name, val = m.group(1), m.group(2)
            if name not in defaults:
                continue
            n += 1
            if os.environ.get("DOCS_TEST_VERBOSE"):
                print(f"      {where}: `{name}` = {val!r} ({defaults[name]!r})")
            if not same(val, defaults[name]):
                bad(f"{where}: `{name}` is said to default to {val!r}, the program says {defaults[name]!r}")
    # "`a` (...), `b` and `c` (...), all off by default": each of them 0, false or none
    clauses = [c.group(1) for c in re.finditer(r"([^:;.]*?),? all off by default", text)]
    clauses += [c.group(1) for c in re.finditer(r"all off by default(?: \([^)]*\))?: ([^.;]*)", text)]
    for clause in clauses:
        for name in re.findall(r"`([a-zA-Z_0-9]+)`", clause):
            if name in defaults:
                n += 1
                if defaults[name] not in OFF:
                    bad(f"{where}: `{name}` is said to be off by default, the program says "
                        f"{defaults[name]!r}")
    return n


stated = 0
readme = open(os.path.join(SRC, "README.md")).read()
for row in re.findall(r"^\| `(models/(?!lib/)[a-z_0-9/]+\.lua)` \|(.*)$", readme, re.M):
    stated += check_text(row[1], model_defaults(row[0]), f"README.md ({row[0]})")
models_md = open(os.path.join(SRC, "docs", "models.md")).read()
for sec in re.split(r"^## ", models_md, flags=re.M)[1:]:
    m = re.match(r"`(models/[a-z_0-9/]+\.lua)`", sec)
    if m:
        stated += check_text(sec, model_defaults(m.group(1)), f"docs/models.md ({m.group(1)})")
edir = os.path.join(SRC, "docs", "elements")
for fn in sorted(os.listdir(edir)):
    etype = fn[:-3]
    rc, out, _ = hertz("elements", etype)
    if rc != 0 or not fn.endswith(".md"):
        continue
    defaults = {}
    for ln in out.splitlines()[2:]:
        f = ln.split()
        if len(f) >= 3:
            defaults[f[0]] = f[2]
    text = open(os.path.join(edir, fn)).read()
    text = re.sub(r"```.*?```", "", text, flags=re.S)  # code examples are not statements
    stated += check_text(text, defaults, f"docs/elements/{fn}")
if stated < 8:
    bad(f"only {stated} stated defaults found: the patterns no longer match the docs")
ok(f"{stated} defaults stated in README.md, docs/models.md and docs/elements/ match the program")

# ---- 4. every listed choice of every shipped model compiles and means something -------------------
# `hertz freqs` compiles the model (every element checked) and prints what it runs; a listed choice
# that stops with an error, or warns, is a choice that does not mean what the list says.
models = sorted(f"models/{f}" for f in os.listdir(os.path.join(SRC, "models")) if f.endswith(".lua"))
models += sorted(f"models/examples/{f}" for f in os.listdir(os.path.join(SRC, "models", "examples"))
                 if f.endswith(".lua"))
tried = 0
for model in models:
    rc, out, err = hertz("params", model)
    if rc != 0:
        bad(f"hertz params {model}: {err.strip()}")
        continue
    for ln in out.splitlines()[1:]:
        m = re.search(r"\(([^()|\s]+(?:\|[^()|\s]+)+)\)$", ln)
        if not m:
            continue
        name = ln.split()[0]
        # each choice alone, and where the model has them, beside a defect on a roller bearing
        # (a choice the roller element does not take is a choice that does not mean what it says)
        contexts = [[]]
        if re.search(r"^defect\s.*\|outer\|", out, re.M) and re.search(r"^bearing_type\s.*roller", out, re.M) \
                and name not in ("defect", "bearing_type", "bearing", "preset"):
            contexts.append(["--set", "defect=outer", "--set", "bearing_type=roller"])
        for value in m.group(1).split("|"):
            for ctx in contexts:
                rc, fout, ferr = hertz("freqs", model, "--set", f"{name}={value}", *ctx)
                tried += 1
                noise = [x for x in ferr.splitlines() if "warning" in x or "error" in x]
                if rc != 0 or noise:
                    bad(f"{model} --set {name}={value} {' '.join(ctx)}: status {rc}: "
                        f"{' / '.join(noise)[:300]}")
if tried < 60:
    bad(f"only {tried} listed choices found in the shipped models")
ok(f"{tried} listed choices of the shipped models compile with no warning")

print(f"docs_test: {failures} failure(s)")
sys.exit(1 if failures else 0)
