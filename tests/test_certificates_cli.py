"""Certificates from the command line: written by analyze/region/regularity/audit, re-checked by `subcert check`;
`subcert report` tables and figures; bad input."""

import glob
import json
import os

import pytest

from subcert.certify import writer as W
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


# ---- the checker reads the problem: claims and scheme files under --root ----------------------------------------

@pytest.fixture(scope="module")
def literature_audit(tmp_path_factory):
    """A copy of proofs/literature under a fresh root, and the audit's certificates of it."""
    import shutil

    root = tmp_path_factory.mktemp("root")
    shutil.copytree(LITERATURE, root / "proofs" / "literature")
    (root / "pyproject.toml").write_text("")  # the producers record input paths relative to this root
    certs = root / "certs"
    assert main(["audit", str(root / "proofs" / "literature" / "claims.toml"), "--quiet",
                 "--certificates", str(certs)]) == 0
    return root, {os.path.basename(p)[: -len(".cert.json")]: p for p in glob.glob(str(certs / "*.cert.json"))}


def check_json(capsys, root, *paths):
    code, out, err = run(capsys, "check", "--root", str(root), "--json", *paths)
    return code, (json.loads(out) if out.strip() else None), err


def test_check_json_reports_claim_verdict_and_the_verified_statement(capsys, literature_audit):
    root, certs = literature_audit
    code, res, _ = check_json(capsys, root, *sorted(certs.values()))
    assert code == 0 and len(res) == 7 and all(r["ok"] for r in res)
    assert {r["claim"] for r in res} == {"dlg-C1-L2", "planted-C1-L2-too-wide", "dlg-tau", "dd4-C1", "dlg-interpolatory",
                                         "planted-cubic-reproduction", "planted-C2-at-w-1/32"}
    assert set(res[0]) == {"certificate", "claim", "verdict", "ok", "reason"}
    by = {r["claim"]: r for r in res}
    assert by["dd4-C1"]["verdict"] == "confirmed" and by["planted-C2-at-w-1/32"]["verdict"] == "refuted"


def test_a_certificate_copied_to_another_claim_fails(capsys, literature_audit, tmp_path):
    root, certs = literature_audit
    cert = json.loads(open(certs["dd4-C1"]).read())
    cert["subject"]["id"] = "planted-C2-at-w-1/32"  # same scheme, another point: the masks do not bind
    p = tmp_path / "copied.cert.json"
    p.write_text(json.dumps(cert))
    code, res, _ = check_json(capsys, root, str(p))
    assert code == 1 and not res[0]["ok"] and "subject.claim_sha256 is not the SHA-256" in res[0]["reason"]
    # bound to the other claim as well, the masks still do not bind: a proof at another point
    cert["subject"]["claim_sha256"] = W.claim_sha256(str(root / "proofs" / "literature" / "claims.toml"),
                                                     "planted-C2-at-w-1/32")
    p.write_text(json.dumps(cert))
    code, res, _ = check_json(capsys, root, str(p))
    assert code == 1 and not res[0]["ok"] and "not at the claim's at" in res[0]["reason"]
    cert["subject"]["id"] = "no-such-claim"
    p.write_text(json.dumps(cert))
    code, res, _ = check_json(capsys, root, str(p))
    assert code == 1 and "is not a claim id" in res[0]["reason"]


@pytest.mark.parametrize("name", ["claims.toml", "dyn-levin-gregory-4point-family.toml"])
def test_a_changed_claims_or_scheme_file_fails(capsys, literature_audit, tmp_path, name):
    import shutil

    root, certs = literature_audit
    copy_root = tmp_path / "root"
    shutil.copytree(root / "proofs", copy_root / "proofs")
    f = copy_root / "proofs" / "literature" / name
    f.write_text(f.read_text() + "\n# an edit\n")
    code, res, _ = check_json(capsys, copy_root, certs["dlg-tau"])
    assert code == 1 and "SHA-256 differs" in res[0]["reason"]
    assert check_json(capsys, root, certs["dlg-tau"])[0] == 0


def test_a_missing_input_exits_2(capsys, literature_audit, tmp_path):
    _, certs = literature_audit
    code, res, err = check_json(capsys, tmp_path, certs["dlg-tau"])
    assert code == 2 and res is None and "missing input" in err and err.count("\n") == 1
