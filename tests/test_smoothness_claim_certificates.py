"""Certificates of `smoothness` claim verdicts (the steps its check builds, claims/kinds/smoothness.py): audit-claim
certificates whose steps are the holder_interval steps of the true region's pieces (plus a reparametrisation
step for a pencil family read in its invariant t), and the checker's obligation (obligations.py): the genuine
certificates are accepted; the verdict swapped, a piece removed so the cover breaks, the refuting piece
removed, or the certificate moved to another claim's id, are rejected."""

from __future__ import annotations

import copy
import json
import os
from fractions import Fraction as F
from types import SimpleNamespace

import pytest

from subcert.certify import check as C
from subcert.certify import assemble as P
from subcert.certify import writer as W

from .conftest import HE2025_GROUP, LITERATURE, ROOT, checked
from .test_smoothness_claims import claims_folder, dlg_audit

DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
# the worker of the he2025 session audit (the seed's claims are read from it; dlg_audit is a few seconds)
pytestmark = HE2025_GROUP
PENCIL_C2 = "thm-3.1-C2-true"  # C^2 for t in the printed interval, window [-41/100, -37/100] in t
AT_C2 = "example-3.3-C2-true"  # with omega = 0.003: C^2 for 0.3733 < mu3 < 0.3735, window [0.3725, 0.3745]


def verify(c, root):
    return C.verify(json.loads(W.dumps(c)), root)


def accepts(c, root) -> bool:
    try:
        return verify(c, root)[0] == []
    except C.Malformed:
        return False


@pytest.fixture(scope="module")
def dlg(tmp_path_factory):
    d = claims_folder(tmp_path_factory)
    report = dlg_audit(d)  # test_smoothness_claims' audit of CLAIMS, made once per process
    return d, report, P.audit_certificates(report, os.path.join(d, "claims.toml"))


@pytest.fixture(scope="module")
def seed(he2025_audit, he2025_certificates):
    """The two C^2 smoothness claims of the he2025 session audit (conftest): PENCIL_C2, the pencil family in its
    invariant t, and AT_C2, the family at omega = 0.003 in mu3 (window [0.3725, 0.3745], printed
    [0.3733, 0.3735]); their certificates (the producers' claim_certificate, made once per process in conftest)
    bound to the repository's proofs/he2025."""
    results = [r for r in he2025_audit.results if r.claim.id in (PENCIL_C2, AT_C2)]
    assert [r.claim.id for r in results] == [PENCIL_C2, AT_C2]
    certs = {r.claim.id: copy.deepcopy(he2025_certificates[r.claim.id]) for r in results}
    return ROOT, SimpleNamespace(results=results), certs


def test_genuine_certificates_accepted(dlg, seed):
    for root, report, certs in (dlg, seed):
        for r in report.results:
            c = certs[r.claim.id]
            if r.verdict.verdict == "undetermined" and not c:
                assert "no piece" in c.reason
                continue
            assert c, (r.claim.id, c)
            assert c["subject"]["kind"] == "audit-claim" and c["subject"]["verdict"] == r.verdict.verdict
            failures, label, statement, _ = checked(c, root)  # = verify(c, root), once per process (conftest)
            assert failures == [] and label == r.claim.id, failures
            assert statement.startswith(r.verdict.verdict + ":"), statement
    kinds = [s["kind"] for s in seed[2][PENCIL_C2]["steps"]]
    assert kinds[0] == "reparametrisation" and set(kinds[1:]) == {"holder_interval"}
    assert all(s["family"]["param"] == "t" for s in seed[2][PENCIL_C2]["steps"][1:])
    assert {s["family"]["param"] for s in seed[2][AT_C2]["steps"]} == {"mu3"}
    roles = {(s["verdict"], s.get("role", "proof")) for s in dlg[2]["too-wide"]["steps"]}
    assert ("above", "witness") in roles and ("below", "correction") in roles


def test_swapped_verdicts_rejected(dlg, seed):
    for root, _, certs in (dlg, seed):
        for cid, c in certs.items():
            if not c:
                continue
            for w in {"confirmed", "refuted", "corrected", "undetermined"} - {c["subject"]["verdict"]}:
                bad = copy.deepcopy(c)
                bad["subject"]["verdict"] = w
                assert not accepts(bad, root), (cid, w)


def _drop_covering_piece(c, x):
    """The certificate without the "below" piece that contains x, a point of the printed interval: the cover breaks."""
    bad = copy.deepcopy(c)
    i = next(i for i, s in enumerate(bad["steps"]) if s.get("kind") == "holder_interval" and s["verdict"] == "below"
             and F(s["lower"]) < x < F(s["upper"]))
    del bad["steps"][i]
    return bad


def test_cover_broken_rejected(dlg, seed):
    for root, cert, x in ((dlg[0], dlg[2]["true"], F(3, 40)), (seed[0], seed[2][AT_C2], F(3734, 10000)),
                          (seed[0], seed[2][PENCIL_C2], F(-39864, 100000))):
        assert accepts(cert, root)
        bad = _drop_covering_piece(cert, x)
        failures, _, statement = verify(bad, root)
        # the steps left prove less than C^n on the printed set: undetermined, not the printed confirmed
        assert any("obligation" in f for f in failures) and "'undetermined'" in failures[0], failures
        bad["subject"]["verdict"] = "undetermined"
        assert accepts(bad, root)  # what the steps certify: nothing decided about the printed set


def test_refutation_needs_a_refuting_piece(dlg):
    root, _, certs = dlg
    c = certs["too-wide"]
    bad = copy.deepcopy(c)
    bad["steps"] = [s for s in bad["steps"] if s["verdict"] != "above"]
    assert not accepts(bad, root)
    bad = copy.deepcopy(c)  # the witnesses kept as plain proof steps: no refutation is printed
    for s in bad["steps"]:
        s.pop("role", None)
    assert not accepts(bad, root)


def test_moved_to_another_claim_rejected(dlg, seed):
    root, _, certs = dlg
    for cid, other in (("true", "too-wide"), ("too-wide", "true"), ("true", "nonexistent")):
        bad = copy.deepcopy(certs[cid])
        bad["subject"]["id"] = other
        assert not accepts(bad, root), (cid, other)
    # "no-time" prints the same set and order: a copy is still bound to the claim "true" (its table's SHA-256);
    # bound to "no-time" instead, the pieces do prove it confirmed (the obligation is mathematical)
    same = copy.deepcopy(certs["true"])
    same["subject"]["id"] = "no-time"
    assert not accepts(same, root)
    same["subject"]["claim_sha256"] = W.claim_sha256(os.path.join(root, "claims.toml"), "no-time")
    assert accepts(same, root)
    root, _, certs = seed
    bad = copy.deepcopy(certs[AT_C2])
    bad["subject"]["id"] = PENCIL_C2
    assert not accepts(bad, root)
    bad = copy.deepcopy(certs[PENCIL_C2])
    bad["subject"]["id"] = AT_C2
    assert not accepts(bad, root)


def test_invariant_needs_the_reparametrisation(seed):
    root, _, certs = seed
    bad = copy.deepcopy(certs[PENCIL_C2])
    del bad["steps"][0]
    assert not accepts(bad, root)


def test_confirmed_keeps_only_the_pieces_on_the_printed_set(seed):
    # the window is [0.3725, 0.3745], the printed interval [0.3733, 0.3735]: pieces off it are left out
    steps = seed[2][AT_C2]["steps"]
    assert steps and all(F(s["lower"]) <= F(3735, 10000) and F(s["upper"]) >= F(3733, 10000) for s in steps)


def test_own_parameter_refuses_a_reparametrisation(seed):
    # a reduced family could be renamed into the claim's parameter: a claim in mu3 admits no reparametrisation step
    root, _, certs = seed
    bad = copy.deepcopy(certs[AT_C2])
    bad["steps"].insert(0, certs[PENCIL_C2]["steps"][0])
    assert accepts(certs[AT_C2], root) and not accepts(bad, root)
