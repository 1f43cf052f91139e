"""`subcert audit --workers N`: the searches shared with worker processes change nothing in the output (text,
JSON but the seconds a search took, certificates) and leave the memo of this process as it was."""

import json
import os
import shutil

import pytest

from subcert.analysis import smoothness
from subcert.analysis.regularity import engine
from subcert.claims import audit as A
from subcert.cli import main
from subcert.errors import SubcertError

from .conftest import DLG_CLAIMS_HEAD, LITERATURE, drop_seconds

CLAIMS = DLG_CLAIMS_HEAD + '''
[[claim]]
id = "dlg-C1-true"
location = "test"
statement = "C^1 for 1/20 <= w <= 1/10"
kind = "smoothness"
scheme = "dlg"
smoothness = 1
condition = ["1/20 <= w", "w <= 1/10"]
window = { w = "1/25:3/25" }

[[claim]]
id = "dd4-C1"
location = "test"
statement = "at w = 1/16 the scheme is C^1"
kind = "regularity"
scheme = "dlg"
at = { w = "1/16" }
smoothness = 1

[[claim]]
id = "planted-C2"
location = "test"
statement = "at w = 1/32 the scheme is C^2"
kind = "regularity"
scheme = "dlg"
at = { w = "1/32" }
smoothness = 2
'''




def _claims(tmp_path) -> str:
    d = tmp_path / "paper"
    d.mkdir()
    shutil.copy(os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml"), d)
    (d / "claims.toml").write_text(CLAIMS)
    return str(d / "claims.toml")


def test_workers_print_and_write_what_one_process_does(tmp_path, capfd, monkeypatch):
    """`subcert audit --workers 2` prints, and writes as JSON and certificates, what `--workers 1` does. The command
    runs in this process (``main``, as the other command tests run it; this file's other tests call run_audit here
    too), its output read at the file descriptors: what the spawned worker process writes to them would be read
    as well. An interpreter started for each run cost about 2 CPU-s of imports and checked nothing more: the audit
    makes no figure, so no state of this process's plotting can reach the output."""
    path = _claims(tmp_path)
    assert A.ahead_tasks(path) == [("claim", "dlg-C0-true"), ("claim", "dlg-C1-true"), ("claim", "dd4-C1"),
                                   ("claim", "planted-C2")]
    monkeypatch.chdir(tmp_path)
    runs = {}
    for n in (1, 2):
        out = tmp_path / f"w{n}"
        capfd.readouterr()
        code = main(["audit", path, "--json", str(out / "audit.json"), "--certificates", str(out / "certs"),
                     "--workers", str(n)])
        stdout, stderr = capfd.readouterr()
        assert code == 0, stdout + stderr
        certs = {f: (out / "certs" / f).read_bytes() for f in sorted(os.listdir(out / "certs"))}
        runs[n] = (stdout, stderr, json.loads((out / "audit.json").read_text()), certs)
    (text1, err1, json1, certs1), (text2, err2, json2, certs2) = runs[1], runs[2]
    assert text1 == text2 and err1.replace(str(tmp_path / "w1"), str(tmp_path / "w2")) == err2
    assert drop_seconds(json1) == drop_seconds(json2)
    assert [c["verdict"] for c in json1["claims"]] == ["confirmed", "confirmed", "confirmed", "confirmed", "refuted"]
    assert certs1.keys() == certs2.keys() and len(certs1) >= 5
    assert [f for f in certs1 if certs1[f] != certs2[f]] == []


def test_run_audit_with_workers_leaves_the_memo_off(tmp_path):
    path = _claims(tmp_path)
    got = A.run_audit(path, only=["dlg-C0-true", "dlg-tau", "dd4-C1", "planted-C2"], workers=2)
    assert [r.verdict.verdict for r in got.results] == ["confirmed", "confirmed", "confirmed", "refuted"]
    assert not smoothness._MEMO.on and not engine._MEMO.on
    assert smoothness.memo_entries() == {} and engine.memo_entries() == {}


def test_too_few_searches_start_no_worker(tmp_path, monkeypatch):
    path = _claims(tmp_path)

    def no_pool(*a, **k):
        raise AssertionError("a worker was started")

    monkeypatch.setattr(A, "_Ahead", no_pool)
    got = A.run_audit(path, only=["dlg-tau", "dd4-C1", "planted-C2"], workers=2)
    assert [r.verdict.verdict for r in got.results] == ["confirmed", "confirmed", "refuted"]
    with pytest.raises(AssertionError, match="a worker was started"):
        A.run_audit(path, only=["dlg-C0-true", "dd4-C1", "planted-C2"], workers=2)


BAD = '''
[[claim]]
id = "bad-invariant"
location = "test"
statement = "C^0 for 1/20 <= w <= 1/10"
kind = "smoothness"
scheme = "dlg"
smoothness = 0
condition = ["1/20 <= w", "w <= 1/10"]
invariant = true
'''


def test_a_bad_claim_stops_the_audit_where_one_process_stops(tmp_path):
    """The searches done ahead meet the bad claim first; the audit still reports it at its turn, after the
    claims before it, with the same message."""
    path = _claims(tmp_path)
    with open(path, "a") as f:
        f.write(BAD)
    outcomes = []
    for n in (1, 2):
        seen = []
        with pytest.raises(SubcertError) as e:
            A.run_audit(path, workers=n, on_result=lambda r, rep: seen.append(r.claim.id))
        outcomes.append((seen, str(e.value)))
    assert outcomes[0] == outcomes[1]
    assert outcomes[0][0] == ["dlg-C0-true", "dlg-tau", "dlg-C1-true", "dd4-C1", "planted-C2"]
    assert "bad-invariant" in outcomes[0][1] and "pencil" in outcomes[0][1]
