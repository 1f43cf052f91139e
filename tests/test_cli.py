"""`subcert analyze`: the JSON contract and every bad-input case (exit code 2, one clear message)."""

import json
import os
import subprocess
import sys

import pytest

from subcert.cli import main

from .conftest import LITERATURE, PROOFS

DD4 = os.path.join(LITERATURE, "dubuc-deslauriers-4point.toml")
DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
HE = os.path.join(PROOFS, "he2025", "scheme-normalised.toml")

CONTRACT = {"name", "arity", "support", "sum_rules", "sigma_multiplicity", "tau", "generation_degree",
            "reproduction_degree", "interpolatory", "continuity_proved", "norms"}


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_contract_at_a_point(capsys):
    code, out, err = run(capsys, "analyze", DD4, "--json")
    assert code == 0 and err == ""
    d = json.loads(out)
    assert CONTRACT <= set(d)
    assert d["support"] == [-3, 3] and d["tau"] == "0" and d["sigma_multiplicity"] == 4
    assert d["reproduction_degree"] == 3 and d["interpolatory"] == "primal" and d["continuity_proved"] == 1
    assert {(x["n"], x["L"]) for x in d["norms"]} == {(n, L) for n in range(1, 5) for L in range(1, 4)}
    n22 = next(x for x in d["norms"] if (x["n"], x["L"]) == (2, 2))
    assert n22["exact"] == "3/4" and n22["float"] == 0.75


def test_json_generic_family_lists_exceptional_sets(capsys):
    code, out, _ = run(capsys, "analyze", DLG, "--json", "--max-L", "2")
    d = json.loads(out)
    assert code == 0 and d["generic"] and d["continuity_proved"] is None
    assert d["sigma_multiplicity"] == 2
    ex = [e for e in d["exceptional"] if e["quantity"] == "multiplicity of Phi_2"]
    assert ex and ex[0]["where_all_vanish"] == ["16*w - 1"]  # w = 1/16: Dubuc–Deslauriers


def test_at_decimal_is_exact(capsys):
    code, out, _ = run(capsys, "analyze", HE, "--at", "omega=0.003", "--at", "mu3=0.3734", "--json",
                       "--max-L", "1")
    d = json.loads(out)
    assert code == 0 and d["at"] == {"omega": "3/1000", "mu3": "1867/5000"}
    assert d["tau"] == "1/2" and d["interpolatory"] == "dual"


def test_text_output_is_a_table(capsys):
    code, out, _ = run(capsys, "analyze", DD4)
    assert code == 0
    assert "reproduction degree" in out and "3/4" in out


def write(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return str(p)


BAD = {
    "malformed": ('name = "x"\narity = 2\nsymbol = "1+z"\n[mask\n', "not valid TOML"),
    "unknown key": ('name = "x"\narity = 2\nsymbol = "(1+z)^2/2"\ncolour = "red"\n', "key 'colour'"),
    "wrong type": ('name = "x"\narity = "2"\nsymbol = "(1+z)^2/2"\n', "key 'arity': expected an integer"),
    "bool arity": ('name = "x"\narity = true\nsymbol = "(1+z)^2/2"\n', "key 'arity'"),
    "unparsable": ('name = "x"\narity = 2\nsymbol = "(1+z)^^2"\n', "key 'symbol'"),
    "unsafe": ('name = "x"\narity = 2\nsymbol = "__import__(\'os\').system(\'touch pwned\')"\n', "key 'symbol'"),
    "unknown parameter": ('name = "x"\narity = 2\nsymbol = "(1+z)^2/2 + w"\n', "unknown name 'w'"),
    "arity 1": ('name = "x"\narity = 1\nsymbol = "1"\n', "arity must be at least 2"),
    "empty mask": ('name = "x"\narity = 2\n[mask]\nfirst = 0\ncoefficients = []\n', "empty mask"),
    "zero mask": ('name = "x"\narity = 2\n[mask]\nfirst = 0\ncoefficients = ["0", 0]\n', "empty mask"),
    "z in a coefficient": ('name = "x"\narity = 2\n[mask]\nfirst = 0\ncoefficients = ["z"]\n',
                           "key 'mask.coefficients[0]'"),
    "both forms": ('name = "x"\narity = 2\nsymbol = "1"\n[mask]\nfirst = 0\ncoefficients = ["1"]\n',
                   "exactly one of"),
    "not laurent": ('name = "x"\narity = 2\nsymbol = "1/(1+z)"\n', "not a Laurent polynomial"),
    "bad parameter name": ('name = "x"\narity = 2\nparameters = ["z"]\nsymbol = "1"\n', "parameters[0]"),
    "unknown fact quantity": ('name = "x"\narity = 2\nsymbol = "(1+z)^2/2"\n[[fact]]\nquantity = "beauty"\n'
                              'value = 1\nsource = "me"\n', "fact[0].quantity"),
    "sqrt in mask": ('name = "x"\narity = 2\nsymbol = "sqrt(2)*(1+z)^2/2"\n', "sqrt is not allowed"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_exits_2_with_a_clear_message(case, tmp_path, capsys, monkeypatch):
    text, needle = BAD[case]
    path = write(tmp_path, text)
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "analyze", path, "--json")
    assert code == 2
    assert out == ""
    assert err.startswith("subcert: error: ") and path in err and needle in err, err
    assert "Traceback" not in err and err.count("\n") == 1
    assert sorted(os.listdir(tmp_path)) == ["s.toml"]  # nothing written


def test_missing_file(tmp_path, capsys):
    code, _, err = run(capsys, "analyze", str(tmp_path / "nope.toml"))
    assert code == 2 and "nope.toml" in err and "cannot read file" in err


def test_pole_names_the_vanishing_factor(capsys):
    # 48 + 99 omega + 128 mu3 = 0 at omega = 0, mu3 = -3/8
    code, _, err = run(capsys, "analyze", HE, "--at", "omega=0", "--at", "mu3=-3/8")
    assert code == 2
    assert "pole" in err and "99*omega + 128*mu3 + 48" in err and HE in err


@pytest.mark.parametrize("argv,needle", [
    (["--at", "q=1"], "unknown parameter 'q'"),
    (["--at", "w"], "expected NAME=VALUE"),
    (["--at", "w=1/0"], "division by zero"),
    (["--at", "w=__import__('os')"], "key '--at w'"),
    (["--at", "w=1", "--at", "w=2"], "given twice"),
    (["--max-L", "0"], "--max-L must be at least 1"),
    (["--max-L", "40"], "too large"),
])
def test_bad_options(argv, needle, capsys):
    code, out, err = run(capsys, "analyze", DLG, *argv)
    assert code == 2 and out == "" and needle in err, err


def test_sum_rule_violation_is_analysed_not_an_error(tmp_path, capsys):
    path = write(tmp_path, 'name = "x"\narity = 2\n[mask]\nfirst = 0\ncoefficients = ["1/2", "1", "1/4"]\n')
    code, out, _ = run(capsys, "analyze", path, "--json")
    d = json.loads(out)
    assert code == 0 and d["sum_rules"] is False and d["continuity_proved"] == -1
    assert d["interpolatory"] == "no" and d["reproduction_degree"] == -1


def test_console_script_runs_without_traceback(tmp_path):
    path = write(tmp_path, 'name = "x"\narity = 2\nsymbol = "(1+z)^^2"\n')
    exe = os.path.join(os.path.dirname(sys.executable), "subcert")
    r = subprocess.run([exe, "analyze", path], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 2 and "Traceback" not in r.stderr and "key 'symbol'" in r.stderr
    r = subprocess.run([exe, "analyze", DD4, "--json"], capture_output=True, text=True)
    assert r.returncode == 0 and json.loads(r.stdout)["tau"] == "0"


def _entry(*argv, prelude=""):
    code = f"import sys\n{prelude}\nfrom subcert.cli import main\nsys.exit(main())"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}  # stdout block-buffered, as in a pipe
    return subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, env=env)


def test_console_entry_ends_the_process_with_every_output_and_the_exit_code():
    # main() without argv ends the process itself: the whole (buffered) output arrives, the exit code is kept
    r = _entry("region", HE, "--smoothness", "0,1,2", "--L", "1", "--at", "omega=3/1000", "--json")
    assert r.returncode == 0 and r.stderr == ""
    assert [d["smoothness"] for d in json.loads(r.stdout)] == [0, 1, 2]
    r = _entry("region", "no-such-file.toml", "--smoothness", "0")
    assert r.returncode == 2 and r.stdout == "" and r.stderr.count("\n") == 1 and "no-such-file.toml" in r.stderr
    r = _entry("--version")
    assert r.returncode == 0 and r.stdout.startswith("subcert ")


def test_console_entry_leaves_exit_handlers_to_the_interpreter():
    # something registered to run at exit: the interpreter's own exit runs it, with the same exit code
    prelude = "import atexit\natexit.register(lambda: print('handler ran'))"
    r = _entry("region", "no-such-file.toml", "--smoothness", "0", prelude=prelude)
    assert r.returncode == 2 and r.stdout == "handler ran\n"
    r = _entry("analyze", DD4, "--json", prelude=prelude)
    assert r.returncode == 0 and r.stdout.endswith("handler ran\n") and json.loads(r.stdout[: -len("handler ran\n")])


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="no /dev/full")
def test_console_entry_reports_a_failed_flush_as_the_interpreter_does():
    # the output cannot be written at exit (a full device): exit status 120, as without the early end
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}
    code = "import sys\nfrom subcert.cli import main\nsys.exit(main())"
    with open("/dev/full", "w") as full:
        r = subprocess.run([sys.executable, "-c", code, "--version"], stdout=full, stderr=subprocess.PIPE, text=True,
                           env=env)
    assert r.returncode == 120 and "No space left on device" in r.stderr
