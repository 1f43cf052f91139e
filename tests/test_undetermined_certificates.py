"""Undetermined verdicts get certificates, and the checker reads them as undetermined, never as more.

A claims file of its own (in a temporary root, with copies of scheme files under proofs/) whose claims the audit
leaves undetermined for several kinds: an interpolation claim whose scheme the C^0 criterion does not prove
convergent (w = 2/5 of the 4-point family: ||(1/2 S_1)^L|| >= 1 for L = 1, 2, 3), C^2 at the Dubuc-Deslauriers
point (alpha = 2 exactly: the bounds meet at 2), a Hölder order whose certified intervals overlap, a region with
an unbounded printed interval, a two-parameter region that is not a union of wedges (he2025), a norm value of a
family, a reproduction rule no witness distinguishes, a maximal reproduction degree and an equation that the
engine cannot decide. Each certificate is accepted with verdict undetermined (the checker's statement says so and
what the steps established); it is rejected when the verdict word is changed, a step is made false, it is copied
to another claim, or the claims file changes; and a confirmed certificate relabelled undetermined is rejected.
"""

from __future__ import annotations

import copy
import json
import os
import shutil
from fractions import Fraction as F

import jsonschema
import pytest

from subcert.certify import check as C
from subcert.certify import assemble as P
from subcert.certify import writer as W
from subcert.claims.audit import run_audit
from subcert.claims.kinds import example_interval as EI
from subcert.claims.kinds import holder_order as HO
from subcert.cli import main
from subcert.errors import DomainError

from .conftest import LITERATURE, PROOFS

SCHEMA = os.path.join(os.path.dirname(C.__file__), "schema.json")

CLAIMS = '''[paper]
id = "undetermined"
title = "claims the audit leaves undetermined, and two it confirms"
source = "made up for the tests"

[[scheme]]
id = "dlg"
file = "dyn-levin-gregory-4point-family.toml"
[[scheme]]
id = "w25"
file = "dlg-w2_5.toml"
[[scheme]]
id = "dd4"
file = "dubuc-deslauriers-4point.toml"
[[scheme]]
id = "he"
file = "he-normalised.toml"

[[claim]]
id = "w25-interpolatory"
location = "x"
statement = "the 4-point scheme with w = 2/5 is interpolatory"
kind = "interpolatory"
scheme = "w25"
expected = "primal"

[[claim]]
id = "dd4-C2"
location = "x"
statement = "the 4-point scheme is C^2 at w = 1/16"
kind = "regularity"
scheme = "dlg"
at = { w = "1/16" }
smoothness = 2

[[claim]]
id = "order"
location = "x"
statement = "smoother nearer w = 1/10 than at w = 1/10"
kind = "holder_order"
scheme = "dlg"
nearer = { w = "1/10" }
farther = { w = "1/10" }

[[claim]]
id = "unbounded"
location = "x"
statement = "C^1 for w > 0 by the L = 2 criterion"
kind = "region"
scheme = "dlg"
smoothness = 1
L = 2
condition = ["0 < w"]

[[claim]]
id = "box"
location = "x"
statement = "C^0 on a small box of (omega, mu3) by the L = 1 criterion"
kind = "region"
scheme = "he"
smoothness = 0
L = 1
any_of = [["0 < omega", "omega < 1/100", "37/100 < mu3", "mu3 < 38/100"]]

[[claim]]
id = "norm-family"
location = "x"
statement = "||(1/2 S_1)|| = 1 for every w"
kind = "value"
quantity = "norm"
scheme = "dlg"
n = 1
L = 1
expected = "1"

[[claim]]
id = "rule"
location = "x"
statement = "a^(k)(1) = m prod_(l<k) (tau - l) for a scheme reproducing degree d, k <= d"
kind = "reproduction_rule"
factor = "tau - l"
witnesses = ["dd4"]

[[claim]]
id = "max-reproduction"
location = "x"
statement = "the 4-point family reproduces at most degree 1"
kind = "max_reproduction"
scheme = "dlg"
degree = 1

[[claim]]
id = "no-solution"
location = "x"
statement = "a''(1)/2 = 5 for no w"
kind = "no_solution"
scheme = "dlg"
equation = "d2 = 5"

[[claim]]
id = "interval"
location = "x"
statement = "C^1 for 0.01 < w < 0.3 by the L = 2 criterion"
kind = "example_interval"
scheme = "dlg"
at = {}
param = "w"
interval = ["0.01", "0.3"]
smoothness = 1
L = 2

[[claim]]
id = "dd4-C1"
location = "x"
statement = "the Dubuc-Deslauriers scheme is C^1"
kind = "regularity"
scheme = "dd4"
at = {}
smoothness = 1

[[claim]]
id = "dd4-interpolatory"
location = "x"
statement = "the Dubuc-Deslauriers scheme is interpolatory"
kind = "interpolatory"
scheme = "dd4"
expected = "primal"
'''

W25 = '''name = "4-point scheme, w = 2/5"
arity = 2
[mask]
first = -3
coefficients = ["-2/5", "0", "9/10", "1", "9/10", "0", "-2/5"]
'''

UNDETERMINED = ["w25-interpolatory", "dd4-C2", "order", "unbounded", "box", "norm-family", "rule",
                "max-reproduction", "no-solution"]
STEPLESS = ["unbounded", "norm-family", "rule", "max-reproduction", "no-solution"]
CONFIRMED = ["dd4-C1", "dd4-interpolatory"]


def _root(folder):
    lit = folder / "proofs" / "u"
    lit.mkdir(parents=True)
    for f in ("dyn-levin-gregory-4point-family.toml", "dubuc-deslauriers-4point.toml"):
        shutil.copy(os.path.join(LITERATURE, f), lit / f)
    shutil.copy(os.path.join(PROOFS, "he2025", "scheme-normalised.toml"), lit / "he-normalised.toml")
    (lit / "dlg-w2_5.toml").write_text(W25)
    (lit / "claims.toml").write_text(CLAIMS)
    (folder / "pyproject.toml").write_text("")
    return str(folder), str(lit / "claims.toml")


@pytest.fixture(scope="module")
def audit(tmp_path_factory):
    """(root, claims path, {claim id: certificate}, index.json, audit JSON) of `subcert audit --certificates`."""
    root, claims = _root(tmp_path_factory.mktemp("undetermined"))
    certs, out = os.path.join(root, "certs"), os.path.join(root, "audit.json")
    assert main(["audit", claims, "--quiet", "--certificates", certs, "--json", out]) == 0
    index = json.load(open(os.path.join(certs, "index.json")))
    got = {cid: json.load(open(os.path.join(certs, f))) for cid, f in index.items() if f.endswith(".cert.json")}
    return root, claims, got, index, json.load(open(out))


def verify(root, c):
    return C.verify(copy.deepcopy(c), root)


def test_every_undetermined_verdict_has_a_certificate(audit):
    _, _, certs, index, report = audit
    verdicts = {r["id"]: r["verdict"] for r in report["claims"]}
    assert {cid: verdicts[cid] for cid in UNDETERMINED} == dict.fromkeys(UNDETERMINED, "undetermined"), verdicts
    assert {verdicts[cid] for cid in CONFIRMED} == {"confirmed"}
    assert not [v for v in index.values() if v.startswith("no certificate")], index
    for cid in UNDETERMINED:
        assert certs[cid]["subject"]["verdict"] == "undetermined"
        assert bool(certs[cid]["steps"]) == (cid not in STEPLESS), cid
        if cid in STEPLESS:  # the statement's scope says that nothing re-checkable was computed
            assert "[undetermined: " in certs[cid]["subject"]["statement"]
            assert "no steps" in certs[cid]["subject"]["statement"]
    validator = jsonschema.Draft202012Validator(json.load(open(SCHEMA)))
    for c in certs.values():
        assert not list(validator.iter_errors(c)), c["subject"]["id"]
    bad = copy.deepcopy(certs["dd4-C1"])
    bad["steps"] = []  # an audit claim may have none: the checker derives its obligation, or rejects it
    assert not [e for e in validator.iter_errors(bad) if e.validator == "minItems"]
    bad["subject"].update(kind="regularity", verdict="holds")  # a decided result about a scheme needs a step
    assert [e for e in validator.iter_errors(bad) if e.validator == "minItems"]


@pytest.mark.parametrize("cid", UNDETERMINED)
def test_accepted_as_undetermined(audit, cid):
    root, _, certs, _, _ = audit
    failures, label, statement = verify(root, certs[cid])
    assert failures == [] and label == cid, failures
    assert statement.startswith("undetermined: ") and "discharge neither the confirmed nor the refuted" in statement
    assert ("no steps" in statement) == (cid in STEPLESS), statement


def test_the_statement_says_what_the_steps_established(audit):
    root, _, certs, _, _ = audit
    said = {cid: verify(root, certs[cid])[2] for cid in ("w25-interpolatory", "dd4-C2", "order", "box")}
    for L, v in ((1, "13/10"), (2, "129/100"), (3, "1157/1000")):  # Dyn's criterion fails at every L tried
        assert f"||(1/m S_1)^{L}|| = {v} >= 1" in said["w25-interpolatory"], said
    assert "limit_values" in said["w25-interpolatory"]
    assert "no holder_claim step for C^2" in said["dd4-C2"] and "alpha <= " in said["dd4-C2"]
    assert "alpha >= " in said["order"] and "(x2)" in said["order"]
    assert {"reparametrisation", "criterion_on_interval"} <= {s["kind"] for s in certs["box"]["steps"]}
    assert [s["relation"] for s in certs["w25-interpolatory"]["steps"] if s["kind"] == "norm"] == [">="] * 3


def test_command_line_check(audit, capsys):
    root, _, certs, index, _ = audit
    files = [os.path.join(root, "certs", index[cid]) for cid in UNDETERMINED]
    assert main(["check", "--root", root, "--json", *files]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [(r["verdict"], r["ok"]) for r in rows] == [("undetermined", True)] * len(files)
    assert all(r["reason"].startswith("undetermined: ") for r in rows)


@pytest.mark.parametrize("cid", UNDETERMINED)
def test_verdict_word_changed_is_rejected(audit, cid):
    root, _, certs, _, _ = audit
    for v in ("confirmed", "refuted", "corrected"):
        bad = copy.deepcopy(certs[cid])
        bad["subject"]["verdict"] = v
        assert verify(root, bad)[0], (cid, v)  # stepless: only a verdict the checker derives itself could hold


def _falsify(step):
    """The step with one number changed so that what it states is false (None for a kind not handled here)."""
    s, kind = copy.deepcopy(step), step["kind"]
    if kind == "norm":
        s["value"] = str(F(s["value"]) + 1)
    elif kind == "holder_claim":
        s["bound"] = str(F(s["bound"]) + 1)
    elif kind == "limit_values":
        s["values"][0][1] = str(F(s["values"][0][1]) + 1)
    elif kind == "spectral_lower":
        s["rho"] = str(2 * F(s["rho"]))
    elif kind in ("polytope_upper", "norms_upper"):
        s["rho"] = str(F(s["rho"]) / 2)
    elif kind == "criterion_on_interval":
        s["interval"] = ["-100", "100"]
    else:
        return None
    return s


@pytest.mark.parametrize("cid", [c for c in UNDETERMINED if c not in STEPLESS])
def test_a_false_step_is_rejected(audit, cid):
    root, _, certs, _, _ = audit
    done = 0
    for i, step in enumerate(certs[cid]["steps"]):
        false = _falsify(step)
        if false is None:
            continue
        bad = copy.deepcopy(certs[cid])
        bad["steps"][i] = false
        failures = verify(root, bad)[0]
        assert failures and failures[0].startswith(f"step {i} "), (cid, i, failures)
        done += 1
    assert done, cid


@pytest.mark.parametrize("cid", UNDETERMINED)
def test_copied_to_another_claim_is_rejected(audit, cid):
    root, _, certs, _, _ = audit
    for other in UNDETERMINED + CONFIRMED:
        if other != cid:
            bad = copy.deepcopy(certs[cid])
            bad["subject"]["id"] = other
            failures = verify(root, bad)[0]
            assert failures and "claim_sha256" in failures[0], (cid, other, failures)


def test_changed_claims_file_is_rejected(audit, tmp_path):
    root, claims, certs, _, _ = audit
    moved = tmp_path / "r"
    shutil.copytree(root, moved)
    with open(moved / os.path.relpath(claims, root), "a") as fh:
        fh.write("# one more line\n")
    for cid in UNDETERMINED:
        failures = verify(str(moved), certs[cid])[0]
        assert failures and "SHA-256 differs from the recorded one" in failures[0], (cid, failures)


def test_a_decided_print_behind_an_undetermined_certificate_is_rejected(audit, tmp_path):
    """The reproduction rule printed with (tau - 1) instead of (tau - l), its digests recomputed: the checker's own
    computation on the witness refutes it, so the same (stepless) undetermined certificate is no longer accepted."""
    root, claims, certs, _, _ = audit
    moved = tmp_path / "r"
    shutil.copytree(root, moved)
    path = moved / os.path.relpath(claims, root)
    path.write_text(CLAIMS.replace('factor = "tau - l"', 'factor = "tau - 1"'))
    bad = copy.deepcopy(certs["rule"])
    bad["subject"]["claim_sha256"] = W.claim_sha256(str(path), "rule")
    files = [os.path.join(str(moved), x["path"]) for x in bad["inputs"]]
    bad["inputs"] = W.inputs(files, str(moved))
    failures = verify(str(moved), bad)[0]
    assert failures and "the steps prove 'refuted'" in failures[0], failures
    bad["subject"]["verdict"] = "refuted"  # the checker's own computation on the witness scheme refutes it
    failures, _, statement = verify(str(moved), bad)
    assert failures == [] and "computed by the checker from the scheme file" in statement, (failures, statement)


@pytest.mark.parametrize("cid", CONFIRMED)
def test_a_confirmed_certificate_relabelled_undetermined_is_rejected(audit, cid):
    root, _, certs, _, _ = audit
    assert verify(root, certs[cid])[0] == []
    bad = copy.deepcopy(certs[cid])
    bad["subject"]["verdict"] = "undetermined"
    failures = verify(root, bad)[0]
    assert failures and "the steps prove 'confirmed'" in failures[0], failures


def test_a_confirmed_certificate_without_its_proving_step(audit):
    """The interpolation proof without its C^0 norm step: not confirmed; what is left (the lattice values of phi)
    is an undetermined certificate, and the checker says so."""
    root, _, certs, _, _ = audit
    bad = copy.deepcopy(certs["dd4-interpolatory"])
    bad["steps"] = [s for s in bad["steps"] if s["kind"] != "norm"]
    assert bad["steps"] and verify(root, bad)[0]
    bad["subject"]["verdict"] = "undetermined"
    failures, _, statement = verify(root, bad)
    assert failures == [] and statement.startswith("undetermined: the steps hold: limit_values"), statement
    bad["steps"] = certs["dd4-interpolatory"]["steps"]  # with it, the steps confirm: not undetermined
    assert "the steps prove 'confirmed'" in verify(root, bad)[0][0]


def test_writer_and_format_allow_no_step_only_when_undetermined_or_an_audit_claim():
    """No step: an undetermined verdict, or an audit claim (whose obligation the checker may derive itself); a
    stepless decided certificate whose obligation is not derived fails."""
    with pytest.raises(ValueError):
        W.certificate(W.subject("fact", "x", "s", "holds"), [], [])
    c = W.certificate(W.subject("audit-claim", "x", "s", "undetermined"), [], [])
    C.check_header(c)
    c["subject"].update(kind="fact", verdict="holds")
    with pytest.raises(C.Malformed):
        C.check_header(c)
    c = W.certificate(W.subject("audit-claim", "x", "s", "confirmed"), [], [])
    C.check_header(c)  # the format allows it; read as stated (no claims file), nothing proves it
    assert C.check_certificate(c) == ["verdict confirmed: no step, and no obligation of the claim derived by the "
                                      "checker"]


def test_an_engine_error_while_building_what_was_tried_gives_no_steps(audit, monkeypatch):
    """The checker steps of the Hölder bounds of an undetermined order raise while its check builds them: the
    verdict stays undetermined, its certificate has no steps and says why (the audit does not stop), and the checker
    reads it as undetermined."""
    root, claims, _, _, _ = audit

    def fails(*args, **kwargs):
        raise DomainError("a pole at the point")

    monkeypatch.setattr(HO, "holder_steps", fails)
    report = run_audit(claims, only=["order"])
    (r,) = report.results
    assert r.verdict.verdict == "undetermined" and r.verdict.reason == "the certified intervals overlap"
    c = P.claim_certificate(r, report, claims)
    assert c and c["steps"] == [] and "DomainError: a pole at the point" in c["subject"]["statement"]
    failures, _, statement = verify(root, json.loads(W.dumps(c)))
    assert failures == [] and statement.startswith("undetermined: no steps; they discharge neither"), statement


def test_an_example_interval_left_undetermined_certifies_the_criterion_intervals_it_meets(audit):
    """The audit's verdict (corrected: the exact interval (0, (sqrt 5 - 1)/8) does not contain the print) replaced
    by undetermined, as when its witness lies in another certified interval: the certificate holds the criterion
    steps of the exact intervals that meet the print, none containing it, so the checker decides nothing."""
    root, claims, certs, _, _ = audit
    assert certs["interval"]["subject"]["verdict"] == "corrected"
    report = run_audit(claims, only=["interval"])
    (r,) = report.results
    r.verdict = EI.undetermined(r.claim, report.context, "the printed interval leaves the exact one")
    c = json.loads(W.dumps(P.claim_certificate(r, report, claims)))
    assert [s["kind"] for s in c["steps"]] == ["criterion_on_interval"]
    failures, _, statement = verify(root, c)
    assert failures == [] and statement.startswith("undetermined: the steps hold: criterion_on_interval"), statement
    for v in ("confirmed", "refuted", "corrected"):
        bad = copy.deepcopy(c)
        bad["subject"]["verdict"] = v
        assert verify(root, bad)[0], v
