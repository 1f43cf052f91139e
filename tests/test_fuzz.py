"""Fuzzing the input contract: scheme files, expressions, claims files and command-line options made by
hypothesis from the grammar and from the known dangerous pieces (huge literals, towers of powers, non-ASCII
digits and names, deep nesting, special files, empty and negative option values).

The contract, for every input: exit 0, or exit 2 with exactly one line on stderr starting
``subcert: error: ``; never a traceback, never ``internal error``; and, checked in a subprocess with a
timeout, never a signal (GMP aborts) or a hang. The timeout is generous: a hang detector, not a benchmark.

Deterministic (``derandomize=True``): the same examples on every run. A few seconds by default; the long
profile runs many more examples: ``SUBCERT_FUZZ=long python -m pytest tests/test_fuzz.py``.
"""

import contextlib
import os
import subprocess
import sys

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subcert.cli import main

from .conftest import LITERATURE, ROOT

LONG = os.environ.get("SUBCERT_FUZZ") == "long"
FUZZ = settings(max_examples=2000 if LONG else 40, derandomize=True, deadline=None, database=None,
                suppress_health_check=list(HealthCheck))
SUBPROCESS = settings(max_examples=200 if LONG else 4, derandomize=True, deadline=None, database=None,
                      suppress_health_check=list(HealthCheck))
HANG_SECONDS = 120  # generous: the slowest legal example takes a few seconds on a loaded machine

DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
CHAIKIN = os.path.join(LITERATURE, "chaikin.toml")

# ---- expressions ------------------------------------------------------------------------------------

ATOMS = st.sampled_from(["z", "w", "1", "2", "1/2", "0.25", "3e-2", "0", "16", "(1+z)", "(z-1)", "w^2",
                         "2^1000", "1" * 1200, "1e1001", "１", "ǅ", "sqrt(2)", "z^-1", "(1+z)^1000", "x", "",
                         "1e99999999", "((2^1000)^1000)", "z^((2^1000)^1000)"])
OPS = st.sampled_from(["+", "-", "*", "/", "^", "**", "^-", " ", "(", ")", "^1000", "^2", "^(1/2)"])


@st.composite
def expressions(draw, depth=3):
    """Mostly grammatical expressions with dangerous pieces, and some token soup."""
    if depth == 0 or draw(st.integers(0, 3)) == 0:
        return draw(ATOMS)
    kind = draw(st.integers(0, 5))
    a, b = draw(expressions(depth - 1)), draw(expressions(depth - 1))
    if kind == 0:
        return f"({a})^{draw(st.sampled_from(['2', '3', '-1', '1000', '0', '(2^10)']))}"
    if kind == 1:
        return f"{a} {draw(st.sampled_from(['+', '-', '*', '/']))} {b}"
    if kind == 2:
        return "*".join([f"({a})"] * draw(st.integers(1, 40)))
    if kind == 3:
        return "(" * draw(st.integers(0, 150)) + a + ")" * draw(st.integers(0, 150))
    if kind == 4:
        return a + draw(OPS) + b
    return draw(st.text(alphabet="z w0123456789+-*/^().e", max_size=30))


def toml_string(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


@st.composite
def scheme_files(draw):
    """Scheme files: well-formed TOML with fuzzed values, or fuzzed text."""
    if draw(st.integers(0, 9)) == 0:
        return draw(st.text(max_size=200))
    arity = draw(st.sampled_from(["2", "3", "1", "0", "-2", "65", "1000000", "2.5", '"2"', "true", "1" * 5000]))
    params = draw(st.sampled_from(['["w"]', "[]", '["z"]', '["ǅ"]', '["w", "w"]', '["sqrt"]', '"w"', "[1]",
                                  "[" + ", ".join(f'"p{i}"' for i in range(20)) + "]"]))
    lines = [f"name = {toml_string(draw(st.text(max_size=10)))}", f"arity = {arity}", f"parameters = {params}"]
    if draw(st.booleans()):
        lines.append(f"symbol = {toml_string(draw(expressions()))}")
    else:
        coeffs = draw(st.lists(expressions(depth=1), max_size=6))
        first = draw(st.sampled_from(["0", "-2", "10000000000000000000000", "3"]))
        lines += ["[mask]", f"first = {first}", "coefficients = [" + ", ".join(map(toml_string, coeffs)) + "]"]
    if draw(st.integers(0, 4)) == 0:
        lines.insert(draw(st.integers(0, len(lines))), draw(st.sampled_from(
            ["colour = 1", "[[fact]]", "symbol = 1", 'description = 3', "a = " + "[" * 3000 + "]" * 3000])))
    return "\n".join(lines) + "\n"


def check_contract(code: int, out: str, err: str) -> None:
    assert code in (0, 2), (code, err)
    assert "Traceback" not in err and "internal error" not in err, err
    if code == 2:
        assert err.startswith("subcert: error: ") and err.count("\n") == 1, err


@contextlib.contextmanager
def elsewhere(tmp_path_factory):
    """In a fresh folder: a generated value may be a relative output path (`--cert w=0`)."""
    old = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("cwd"))
    try:
        yield
    finally:
        os.chdir(old)


def run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    check_contract(code, out, err)
    return code, out, err


# ---- in-process: fast, many examples -------------------------------------------------------------------

@FUZZ
@given(text=scheme_files())
def test_scheme_files_keep_the_contract(text, tmp_path_factory, capsys):
    p = tmp_path_factory.mktemp("s") / "s.toml"
    p.write_text(text, encoding="utf-8")
    # --max-n and --max-L keep legal examples quick; the default path is the same code with larger bounds
    run(capsys, ["analyze", str(p), "--max-L", "1", "--max-n", "2", "--json"])


VALUES = st.sampled_from(["-1", "0", "1", "2", "-1:1", "1:-1", ":", "", "nan", "inf", "-inf", "1e400",
                          "1" * 5000, "１", "w=0", "w=-1/8:1/4", "w=1:0", "v=0:1", "w", "=", "0,1,2", "1,1",
                          "1/0", "sqrt(-1)", "/dev/null", "/proc/x/y", "/dev/full", "\x00", "-"])
OPTIONS = {"analyze": ["--at", "--max-L", "--max-n", "--cert"],
           "region": ["--smoothness", "--L", "--param", "--at", "--window", "--box", "--method", "--workers",
                      "--max-seconds", "--cert"],
           "regularity": ["--at", "--max-length", "--max-seconds", "--curve", "--points", "--refine"],
           "report": ["--at", "--max-L", "--steps"]}


@FUZZ
@given(command=st.sampled_from(sorted(OPTIONS)), data=st.data())
def test_command_line_options_keep_the_contract(command, data, capsys, tmp_path_factory):
    argv = [command, DLG]
    for _ in range(data.draw(st.integers(0, 4))):
        opt = data.draw(st.sampled_from(OPTIONS[command]))
        argv += [opt, data.draw(VALUES)] if data.draw(st.integers(0, 5)) else [opt]
    if command == "region" and "--smoothness" not in argv:
        argv += ["--smoothness", data.draw(st.sampled_from(["0", "1", "0,1", "-1", "x"]))]
    if command == "regularity" and "--max-length" not in argv:
        argv += ["--max-length", "4", "--max-seconds", "2"]
    if command == "report":
        argv += ["--tables", data.draw(st.sampled_from(["", "/proc/x", CHAIKIN, "t"]))]
    with elsewhere(tmp_path_factory):
        run(capsys, argv)


CLAIMS = ('[paper]\ntitle = "t"\nsource = "s"\n[[scheme]]\nid = "s"\nfile = "s.toml"\n[[claim]]\nid = "c1"\n'
          'location = "x"\nstatement = "x"\nkind = "divides"\nscheme = "s"\nfactor = "1+z"\n')


@FUZZ
@given(cut=st.integers(0, len(CLAIMS)), junk=st.sampled_from(["", "]", "\x00", "=", '"', "[[claim]]", "\n",
                                                            'file = "../../x.toml"', 'file = "\\u0000.toml"',
                                                            'file = "/dev/zero"', "kind = 3"]),
       scheme=st.sampled_from([None, 'name = "c"\narity = 2\nsymbol = "(1+z)^3/4"\n', "arity = [", ""]))
def test_claims_files_keep_the_contract(cut, junk, scheme, tmp_path_factory, capsys):
    """The generic parts of a claims file: bad TOML, missing and special scheme files, wrong types."""
    d = tmp_path_factory.mktemp("c") / "paper"
    d.mkdir()
    if scheme is not None:
        (d / "s.toml").write_text(scheme, encoding="utf-8")
    (d / "c.toml").write_text(CLAIMS[:cut] + junk + CLAIMS[cut:], encoding="utf-8")
    run(capsys, ["audit", str(d / "c.toml"), "--quiet"])


# ---- subprocesses: signals and hangs are visible only from outside ---------------------------------------

@SUBPROCESS
@given(text=scheme_files())
def test_no_signal_and_no_hang(text, tmp_path_factory):
    p = tmp_path_factory.mktemp("h") / "s.toml"
    p.write_text(text, encoding="utf-8")
    r = subprocess.run([sys.executable, "-m", "subcert", "analyze", str(p), "--max-L", "1", "--max-n", "2"],
                       capture_output=True, text=True, timeout=HANG_SECONDS,
                       env={**os.environ, "PYTHONPATH": os.path.join(ROOT, "src")})
    assert r.returncode >= 0, f"killed by signal {-r.returncode}"
    check_contract(r.returncode, r.stdout, r.stderr)


def test_the_known_signal_cases_under_a_timeout(tmp_path):
    """The two inputs that killed the interpreter (SIGABRT in GMP, then SIGFPE), each under the timeout."""
    for symbol in ("((2^1000)^1000)^1000*z", "(((2^1000)^1000)^1000)^1000*z", "(1+z)^1000"):
        p = tmp_path / "s.toml"
        p.write_text(f'name = "x"\narity = 2\nsymbol = "{symbol}"\n', encoding="utf-8")
        r = subprocess.run([sys.executable, "-m", "subcert", "analyze", str(p)], capture_output=True, text=True,
                           timeout=HANG_SECONDS, env={**os.environ, "PYTHONPATH": os.path.join(ROOT, "src")})
        assert r.returncode == 2, (symbol, r.returncode, r.stderr)
        check_contract(r.returncode, r.stdout, r.stderr)
