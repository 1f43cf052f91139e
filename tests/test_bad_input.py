"""The known bad inputs of the fuzzing report, one named regression case each: exit 2 with ONE line
`subcert: error: ...` naming the file or option, the key and the reason, nothing written; or, where the input
is legal, exit 0 within the documented limits. In-process (`subcert.cli.main`) except where a crash of the
interpreter itself (a GMP abort) is what is being ruled out."""

import os
import stat
import subprocess
import sys

import pytest

from subcert.atomic import read_input, safe_filename, write_text
from subcert.cli import main
from subcert.errors import InputError, OutputError
from subcert.exact import expr
from subcert.options import join_dash_values, parse_box, parse_orders, parse_window

from .conftest import LITERATURE, ROOT

CHAIKIN = os.path.join(LITERATURE, "chaikin.toml")
DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
DLG2 = os.path.join(ROOT, "tests", "data", "dlg-4point-two-parameter.toml")
BIG_INT = "1" * 5000


def scheme(symbol: str, params=("w",)) -> str:
    names = ", ".join(f'"{p}"' for p in params)
    return f'name = "x"\narity = 2\nparameters = [{names}]\nsymbol = "{symbol}"\n'


SMALL_CLAIMS = ('[paper]\ntitle = "t"\nsource = "s"\n[[scheme]]\nid = "s"\nfile = "s.toml"\n[[claim]]\nid = "c1"\n'
                'location = "x"\nstatement = "x"\nkind = "divides"\nscheme = "s"\nfactor = "1+z"\n')
SQRT_CLAIMS = SMALL_CLAIMS.replace('kind = "divides"', 'kind = "region"').replace(
    'factor = "1+z"', 'smoothness = 0\nL = 1\ncondition = ["sqrt(-1) < w < 1/4"]')
FAMILY = scheme("-w*z^(-3) + (1/2 + w)*z^(-1) + 1 + (1/2 + w)*z - w*z^3")

# name: (files to create in tmp, argv ({tmp} is the folder), text the one-line message must contain)
BAD = {
    # output paths: every OSError of a writer is exit 2 naming the option and the path
    "cert into /proc": ({}, ["analyze", CHAIKIN, "--cert", "/proc/x.cert.json"], "/proc/x.cert.json: key '--cert'"),
    "tables onto a file": ({"f": "x"}, ["report", CHAIKIN, "--tables", "{tmp}/f"], "key '--tables': cannot create"),
    "cert under a file": ({"f": "x"}, ["analyze", CHAIKIN, "--cert", "{tmp}/f/c.cert.json"], "key '--cert'"),
    "plot under a file": ({"f": "x"}, ["region", DLG, "--smoothness", "0", "--plot", "{tmp}/f/p"], "key '--plot'"),
    "json under a file": ({"f": "x", "s.toml": scheme("(1+z)^3/4", ()), "c.toml": SMALL_CLAIMS},
                          ["audit", "{tmp}/c.toml", "--quiet", "--json", "{tmp}/f/a.json"], "key '--json'"),
    "empty --json": ({"s.toml": scheme("(1+z)^3/4", ()), "c.toml": SMALL_CLAIMS},
                     ["audit", "{tmp}/c.toml", "--json", ""], "key '--json': empty path"),
    "empty --cert": ({}, ["analyze", CHAIKIN, "--cert", ""], "key '--cert': empty path"),
    "empty --plot": ({}, ["region", DLG, "--smoothness", "0", "--plot", ""], "key '--plot': empty path"),
    "cert is a directory": ({"d/x": "x"}, ["analyze", CHAIKIN, "--cert", "{tmp}/d"], "is a directory"),
    # numbers past Python's 4,300-digit int/str limit, and values past GMP's
    "5000-digit literal": ({"s.toml": scheme(f"{BIG_INT}*z")}, ["analyze", "{tmp}/s.toml"], "5000 digits"),
    "--at with 10^5 digits": ({}, ["analyze", DLG, "--at", "w=" + "1" * 100_000], "key '--at w'"),
    "huge exponent value": ({"s.toml": scheme("z^((2^1000)^1000)")}, ["analyze", "{tmp}/s.toml"], "bad exponent"),
    "huge power value": ({"s.toml": scheme("((2^1000)^1000)^1000*z")}, ["analyze", "{tmp}/s.toml"], "too large"),
    "1e99999999": ({"s.toml": scheme("1e99999999*z")}, ["analyze", "{tmp}/s.toml"], "out of range"),
    # small inputs without a bound
    "(1+z)^1000": ({"s.toml": scheme("(1+z)^1000")}, ["analyze", "{tmp}/s.toml"], "at most 256"),
    "15000 factors": ({"s.toml": scheme("*".join(["(1+z)"] * 15000))}, ["analyze", "{tmp}/s.toml"], "too large"),
    "--steps 1000": ({}, ["report", CHAIKIN, "--figures", "{tmp}/figs", "--steps", "1000"], "key '--steps'"),
    "--steps 0": ({}, ["report", CHAIKIN, "--figures", "{tmp}/figs", "--steps", "0"], "key '--steps'"),
    "--steps -1": ({}, ["report", CHAIKIN, "--figures", "{tmp}/figs", "--steps", "-1"], "key '--steps'"),
    "sqrt(-1) in a condition": ({"s.toml": FAMILY, "c.toml": SQRT_CLAIMS}, ["audit", "{tmp}/c.toml", "--quiet"],
                                "sqrt of a negative number"),
    # paths
    "null byte in a path": ({}, ["analyze", "a\0.toml"], "null byte"),
    "/dev/zero": ({}, ["analyze", "/dev/zero"], "not a regular file"),
    "a directory": ({"d/x": "x"}, ["analyze", "{tmp}/d"], "is a directory"),
    "5000-digit TOML integer": ({"s.toml": f'name = "x"\narity = {BIG_INT}\nsymbol = "1"\n'},
                                ["analyze", "{tmp}/s.toml"], "an integer with more than 4300 digits"),
    "nested TOML": ({"s.toml": "a = " + "[" * 5000 + "]" * 5000 + "\n"}, ["analyze", "{tmp}/s.toml"], "not valid TOML"),
    "a result past 4,300 digits": ({"s.toml": scheme("(1+z)^2/2 * (1 + (2^1000)^3*3^600/7^700 * (z-1)^3)", ())},
                                   ["analyze", "{tmp}/s.toml", "--max-L", "4", "--cert", "{tmp}/c.cert.json"],
                                   "more than 4300 digits"),
    "beyond float range": ({"s.toml": scheme("(1+z)^2/2 * (1 + (2^1000)^3*3^600/7^700 * (z-1)^3)", ())},
                           ["regularity", "{tmp}/s.toml"], "beyond the floating-point range"),
    # ranges
    "--L 0": ({}, ["region", DLG, "--smoothness", "1", "--L", "0"], "key '--L'"),
    "--L 9": ({}, ["region", DLG, "--smoothness", "0", "--L", "9"], "key '--L': must be from 1 to 8"),
    "--smoothness -1": ({}, ["region", DLG, "--smoothness", "-1"], "key '--smoothness'"),
    "--max-n -1": ({}, ["analyze", CHAIKIN, "--max-n", "-1"], "key '--max-n'"),
    "--workers 0": ({}, ["region", DLG2, "--smoothness", "0", "--box", "w=0:1/8", "--box", "v=0:1/8", "--workers", "0"],
                    "key '--workers'"),
    "--workers -1": ({}, ["region", DLG, "--smoothness", "0", "--workers=-1"], "key '--workers'"),
    "--max-seconds -1": ({}, ["region", DLG, "--smoothness", "0", "--max-seconds=-1"], "key '--max-seconds'"),
    "--max-seconds nan": ({}, ["regularity", CHAIKIN, "--max-seconds", "nan"], "key '--max-seconds'"),
    "repeated --box": ({}, ["region", DLG2, "--smoothness", "0", "--box", "w=0:1/8", "--box", "w=0:1/4"],
                       "given twice"),
    # ASCII only
    "fullwidth digit": ({"s.toml": scheme("１/2*(1+z)^2", ())}, ["analyze", "{tmp}/s.toml"], "unexpected character"),
    "non-ASCII parameter": ({"s.toml": scheme("(1+z)^2/2", ("ǅ",))}, ["analyze", "{tmp}/s.toml"], "parameters[0]"),
    # argparse: one line, no usage block
    "missing argument": ({}, ["region"], "subcert: error: region: the following arguments are required"),
    "unknown option": ({}, ["analyze", CHAIKIN, "--bogus"], "unrecognized arguments: --bogus"),
    "not an int": ({}, ["analyze", CHAIKIN, "--max-L", "x"], "argument --max-L: invalid int value"),
}


def _setup(tmp_path, files):
    for name, text in files.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
    return sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*"))


@pytest.mark.parametrize("case", list(BAD))
def test_known_bad_input_exits_2_with_one_line(case, tmp_path, capsys):
    files, argv, needle = BAD[case]
    before = _setup(tmp_path, files)
    code = main([a.replace("{tmp}", str(tmp_path)) for a in argv])
    out, err = capsys.readouterr()
    assert code == 2, (code, err)
    assert err.startswith("subcert: error: ") and err.count("\n") == 1, err
    assert needle.replace("{tmp}", str(tmp_path)) in err, err
    assert "Traceback" not in err and "internal error" not in err
    assert out == ""
    assert sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*")) == before  # nothing written


@pytest.mark.parametrize("symbol", ["((2^1000)^1000)^1000*z", "(((2^1000)^1000)^1000)^1000*z"])
def test_gmp_sized_powers_do_not_kill_the_interpreter(symbol, tmp_path):
    """Once SIGABRT inside GMP, then SIGFPE: a signal is only observable from outside the process."""
    p = tmp_path / "s.toml"
    p.write_text(scheme(symbol), encoding="utf-8")
    r = subprocess.run([sys.executable, "-m", "subcert", "analyze", str(p)], capture_output=True, text=True,
                       timeout=120, env={**os.environ, "PYTHONPATH": os.path.join(ROOT, "src")})
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "too large" in r.stderr, r.stderr


# ---- legal inputs that were refused or mishandled --------------------------------------------------------

def test_devices_are_written_to_not_replaced(capsys):
    code = main(["analyze", CHAIKIN, "--cert", "/dev/null"])
    capsys.readouterr()
    assert code == 0 and stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_audit_json_to_dev_null_keeps_the_device(tmp_path, capsys):
    _setup(tmp_path, {"s.toml": scheme("(1+z)^3/4", ()), "c.toml": SMALL_CLAIMS})
    code = main(["audit", str(tmp_path / "c.toml"), "--quiet", "--json", "/dev/null"])
    capsys.readouterr()
    assert code == 0 and stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_dev_full_is_a_named_error(capsys):
    code = main(["analyze", CHAIKIN, "--cert", "/dev/full"])
    _, err = capsys.readouterr()
    assert code == 2 and "/dev/full: key '--cert': cannot write" in err and err.count("\n") == 1
    assert stat.S_ISCHR(os.stat("/dev/full").st_mode)


def test_fifo_without_a_reader_is_an_error_not_a_hang(tmp_path, capsys):
    fifo = tmp_path / "p"
    os.mkfifo(fifo)
    assert main(["analyze", CHAIKIN, "--cert", str(fifo)]) == 2
    assert "a FIFO without a reader" in capsys.readouterr().err
    assert main(["analyze", str(fifo)]) == 2  # reading it: refused, not blocked on
    assert "not a regular file" in capsys.readouterr().err
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


def test_plot_into_a_missing_folder_creates_it(tmp_path, capsys):
    code = main(["region", DLG, "--smoothness", "0", "--plot", str(tmp_path / "a" / "b" / "p")])
    capsys.readouterr()
    assert code == 0 and sorted(os.listdir(tmp_path / "a" / "b")) == ["p.pdf", "p.png"]


def test_negative_values_are_read_as_written(capsys):
    assert main(["region", DLG, "--smoothness", "0", "--window", "-1/8:1/4", "--json"]) == 0
    assert '"-1/8"' in capsys.readouterr().out
    assert main(["region", DLG2, "--smoothness", "0", "--box", "w=-1/8:1/8", "--box", "v=-1/16:1/16",
                 "--max-seconds", "5", "--json"]) == 0
    assert '"-1/16"' in capsys.readouterr().out
    assert main(["analyze", DLG, "--at", "w", "-1/16"]) == 2  # still NAME=VALUE, not two words
    err = capsys.readouterr().err
    assert err == "subcert: error: unrecognized arguments: -1/16\n"


def test_several_smoothness_orders_in_one_call(capsys):
    import json

    assert main(["region", DLG, "--smoothness", "0,1", "--window", "-1:1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [d["smoothness"] for d in out] == [0, 1] and all("intervals" in d for d in out)
    assert main(["region", DLG, "--smoothness", "0,1", "--window", "-1:1"]) == 0
    text = capsys.readouterr().out
    assert "C^0 by" in text and "C^1 by" in text
    assert main(["region", DLG, "--smoothness", "1,1"]) == 2
    assert "given twice" in capsys.readouterr().err


def test_several_orders_write_one_plot_and_certificate_each(tmp_path, capsys):
    assert main(["region", DLG, "--smoothness", "0,1", "--window", "-1:1", "--plot", str(tmp_path / "p"),
                 "--cert", str(tmp_path / "r.cert.json")]) == 0
    err = capsys.readouterr().err
    names = sorted(os.listdir(tmp_path))
    assert {"p-C0.pdf", "p-C0.png", "p-C1.pdf", "p-C1.png", "r-C0.cert.json"} <= set(names), names
    # C^1 with L = 1 holds nowhere for this family: said plainly, one line per order
    assert f"certificate written to {tmp_path / 'r-C0.cert.json'}" in err and "no certificate for this region" in err


def test_help_is_not_an_error(capsys):
    assert main(["--help"]) == 0
    assert "usage" in capsys.readouterr().out


# ---- the helpers ------------------------------------------------------------------------------------

def test_read_input_caps_what_it_reads_and_confines(tmp_path):
    (tmp_path / "a").write_bytes(b"x" * 11)
    assert read_input(str(tmp_path / "a"), cap=11) == b"x" * 11
    with pytest.raises(InputError, match="larger than 10 bytes"):
        read_input(str(tmp_path / "a"), cap=10)
    with pytest.raises(InputError, match="not a regular file"):
        read_input("/dev/zero", cap=10)
    inner = tmp_path / "root"
    inner.mkdir()
    os.symlink(tmp_path / "a", inner / "link")
    (inner / "ok").write_bytes(b"1")
    assert read_input(str(inner / "ok"), cap=10, root=str(inner)) == b"1"
    with pytest.raises(InputError, match="outside"):
        read_input(str(inner / "link"), cap=100, root=str(inner))
    with pytest.raises(InputError, match="outside"):
        read_input(str(inner / ".." / "a"), cap=100, root=str(inner))


def test_write_text_is_atomic_and_leaves_no_temporary(tmp_path):
    p = str(tmp_path / "x" / "f.txt")
    write_text(p, "one")
    write_text(p, "two")
    assert open(p).read() == "two" and os.listdir(tmp_path / "x") == ["f.txt"]
    with pytest.raises(OutputError, match="is a directory"):
        write_text(str(tmp_path / "x"), "three")
    assert os.listdir(tmp_path / "x") == ["f.txt"]


def test_safe_filename():
    assert safe_filename("../a b/c.d") == ".._a_b_c.d" and safe_filename("") == "_"
    assert safe_filename("a.b/c", dots=False) == "a_b_c"


def test_option_readers():
    assert parse_window("-1:1/2") == (-1, expr.constant("1/2")) and parse_window(":3") == (None, 3)
    with pytest.raises(InputError, match="empty window"):
        parse_window("1:1")
    with pytest.raises(InputError, match="both ends"):
        parse_box(["w=:1"], ["w"])
    assert parse_orders("0, 2,1") == [0, 2, 1]
    for bad in ("", "1,", "-1", "１", "1.5"):
        with pytest.raises(InputError):
            parse_orders(bad)
    assert join_dash_values(["--window", "-1:1", "--box", "w=-1:0", "--at", "--json"]) == \
        ["--window=-1:1", "--box", "w=-1:0", "--at", "--json"]


def test_a_symbolic_link_keeps_pointing_at_the_new_file(tmp_path):
    target, link = tmp_path / "t.json", tmp_path / "l.json"
    target.write_text("old")
    os.symlink(target, link)
    write_text(str(link), "new")
    assert os.path.islink(link) and target.read_text() == "new" and sorted(os.listdir(tmp_path)) == ["l.json", "t.json"]


@pytest.mark.parametrize("dest", ["-", "/dev/stdout"])
def test_standard_output_is_written_in_order_not_replaced(dest, capsys):
    code = main(["analyze", CHAIKIN, "--cert", dest])
    out, err = capsys.readouterr()
    assert code == 0 and out.startswith('{\n "format"') and "scheme" in out.split("\n}\n", 1)[1]
    assert os.path.islink("/dev/stdout")


def test_written_files_get_the_mode_a_plain_open_gives(tmp_path):
    """The atomic writer's temporary file is private (mkstemp); the result is not: 0666 less the umask for a
    new file, the old mode for a replaced one."""
    import stat as st_

    from subcert.atomic import write_text

    new = tmp_path / "new.json"
    old_mask = os.umask(0o022)
    try:
        write_text(str(new), "{}\n")
    finally:
        os.umask(old_mask)
    assert st_.S_IMODE(os.stat(new).st_mode) == 0o644
    kept = tmp_path / "kept.json"
    kept.write_text("x")
    os.chmod(kept, 0o640)
    write_text(str(kept), "y")
    assert st_.S_IMODE(os.stat(kept).st_mode) == 0o640 and kept.read_text() == "y"
