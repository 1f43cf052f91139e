"""Certificates from the command line: written by analyze/region/regularity/audit, re-checked by `subcert check`;
`subcert report` tables and figures; bad input."""

import glob
import json
import os

import pytest

from subcert.cli import main

from .conftest import LITERATURE

DD4 = os.path.join(LITERATURE, "dubuc-deslauriers-4point.toml")
DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
CLAIMS = os.path.join(LITERATURE, "claims.toml")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_every_command_writes_a_certificate_that_checks(capsys, tmp_path):
    made = []
    for argv, name in (
        (["analyze", DD4], "analysis"),
        (["regularity", DD4], "regularity"),
        (["region", DLG, "--smoothness", "1", "--L", "2"], "region"),
    ):
        dest = str(tmp_path / f"{name}.cert.json")
        code, _, err = run(capsys, *argv, "--cert", dest)
        assert code == 0 and "certificate written" in err, err
        made.append(dest)
    code, _, err = run(capsys, "audit", CLAIMS, "--quiet", "--certificates", str(tmp_path / "audit"))
    assert code == 0 and "7 of 7 verdicts" in err
    made += sorted(glob.glob(str(tmp_path / "audit" / "*.cert.json")))
    code, out, _ = run(capsys, "check", *made)
    assert code == 0 and out.count(": ok") == len(made) == 10


def test_check_names_the_first_failing_step(capsys, tmp_path):
    dest = tmp_path / "dd4.cert.json"
    assert run(capsys, "analyze", DD4, "--cert", str(dest))[0] == 0
    cert = json.loads(dest.read_text())
    i = next(i for i, s in enumerate(cert["steps"]) if s["kind"] == "norm")
    cert["steps"][i]["value"] = "1/3"
    dest.write_text(json.dumps(cert))
    code, out, _ = run(capsys, "check", str(dest))
    assert code == 1 and f"step {i} (norm)" in out
    dest.write_text("{not json")
    code, out, err = run(capsys, "check", str(dest))
    assert code == 2 and out == "" and "Traceback" not in err
    assert err.startswith(f"subcert: error: {dest}: key '(file)': not a certificate") and err.count("\n") == 1


def test_report_tables_and_figures(capsys, tmp_path):
    code, out, _ = run(capsys, "report", DLG, "--tables", str(tmp_path / "t"), "--at", "w=1/16",
                       "--figures", str(tmp_path / "f"))
    assert code == 0
    written = out.split()
    assert {"mask.tex", "norms.tex", "region.tex", "holder.tex"} <= {os.path.basename(p) for p in written}
    holder = (tmp_path / "t" / "holder.tex").read_text()
    assert r"16 & \(2\) & \(2\)" in holder  # w = 1/16 (Dubuc-Deslauriers): alpha = 2 exactly
    assert any(p.endswith(".pdf") for p in written) and any(p.endswith(".png") for p in written)


@pytest.mark.parametrize("argv,needle", [
    (["report", DD4], "--tables"),
    (["report", DLG, "--figures", "x"], "--at"),
    (["report", DD4, "--tables", "x", "--max-L", "9"], "--max-L"),
])
def test_report_bad_input(capsys, argv, needle):
    code, out, err = run(capsys, *argv)
    assert code == 2 and needle in err and out == ""
