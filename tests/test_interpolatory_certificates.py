"""Certificates of refuted `interpolatory` claims, re-checked by the trusted checker from the claim itself.

A refutation is a `limit_values` step of the *printed* kind expecting `fails` (the lattice values of φ hold:
refinement, partition of unity, a simple eigenvalue 1 at the rank point; and there τ is not of that kind or
φ(n) ≠ δ_(n,0) at an integer n) with the C^0 convergence proof of Dyn's criterion (a `norm` step n = 1, `<` 1
at the rank point). Both ways: the genuine certificates are accepted with the statement they prove (a checker
that rejects everything fails), and every mutation is rejected (a checker that accepts everything fails).
"""

from __future__ import annotations

import copy
import hashlib
import json
import os
import shutil
from fractions import Fraction as F

import pytest

from subcert.analysis import analyze
from subcert.certify import check as C
from subcert.certify import assemble
from subcert.certify import writer as W
from subcert.claims.audit import run_audit
from subcert.cli import main
from subcert.scheme import load_scheme

from .conftest import LITERATURE

SCHEMES = {"dlg": "dyn-levin-gregory-4point-family.toml", "dq": "dual-interpolatory-quaternary.toml",
           "chaikin": "chaikin.toml", "dd4": "dubuc-deslauriers-4point.toml"}
DFH = os.path.join(os.path.dirname(LITERATURE), "dfh2005", "scheme.toml")
# claim id -> (scheme, printed kind): the paper's 4-point scheme (primal) claimed dual, the constructed dual scheme
# claimed primal, and the approximating Chaikin scheme and Dyn-Floater-Hormann dual family claimed both ways;
# "no" (not interpolatory) printed of the two interpolatory schemes and of Chaikin
CLAIMS = {"dlg-dual": ("dlg", "dual"), "dq-primal": ("dq", "primal"), "chaikin-primal": ("chaikin", "primal"),
          "chaikin-dual": ("chaikin", "dual"), "dfh-dual": ("dfh", "dual"), "dfh-primal": ("dfh", "primal"),
          "dd4-dual": ("dd4", "dual"), "dd4-primal": ("dd4", "primal"), "bad-primal": ("bad", "primal"),
          "dlg-no": ("dlg", "no"), "dd4-no": ("dd4", "no"), "chaikin-no": ("chaikin", "no"), "bad-no": ("bad", "no")}
# sum rules fail (even residues 3/2, odd 1/2): the scheme does not converge
BAD = 'name = "no sum rules"\narity = 2\n[mask]\nfirst = 0\ncoefficients = ["1", "1/2", "1/2"]\n'


def claims_toml(claims=CLAIMS) -> str:
    out = ['[paper]\nid = "interp"\ntitle = "interpolation claims"\nsource = "test"\n']
    files = dict(SCHEMES, dfh="dfh.toml", bad="bad.toml")
    out += [f'[[scheme]]\nid = "{sid}"\nfile = "{f}"\n' for sid, f in files.items()]
    out += [f'[[claim]]\nid = "{cid}"\nlocation = "test"\nstatement = "{kind}"\nkind = "interpolatory"\n'
            f'scheme = "{sid}"\nexpected = "{kind}"\n' for cid, (sid, kind) in claims.items()]
    return "\n".join(out)


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """(root, {claim: certificate}, {claim: NoCertificate reason}) of the audit of CLAIMS."""
    root = tmp_path_factory.mktemp("interp")
    (root / "s").mkdir()
    for f in SCHEMES.values():
        shutil.copy(os.path.join(LITERATURE, f), root / "s" / f)
    shutil.copy(DFH, root / "s" / "dfh.toml")
    (root / "s" / "bad.toml").write_text(BAD)
    (root / "s" / "claims.toml").write_text(claims_toml())
    (root / "pyproject.toml").write_text("")
    claims = str(root / "s" / "claims.toml")
    assert main(["audit", claims, "--quiet", "--certificates", str(root / "certs")]) == 0
    report = run_audit(claims)
    got = assemble.audit_certificates(report, claims)
    certs = {cid: c for cid, c in got.items() if isinstance(c, dict)}
    for cid, c in certs.items():  # the audit command wrote the same certificates
        assert json.loads((root / "certs" / f"{cid}.cert.json").read_text())["steps"] == c["steps"], cid
    return root, certs, {cid: str(c) for cid, c in got.items() if not isinstance(c, dict)}


def verdict_of(root, c):
    failures, _, statement = C.verify(copy.deepcopy(c), str(root))
    return failures, statement


def rebind(made_root, tmp_path, c, claims):
    """A copy of the root whose claims file prints ``claims``, and ``c`` bound to it (input and claim digests
    recomputed), so that only the obligation and the steps can reject it."""
    root = tmp_path / "rebound"
    shutil.copytree(made_root, root)
    path = root / "s" / "claims.toml"
    path.write_text(claims_toml(claims))
    c = copy.deepcopy(c)
    for inp in c["inputs"]:
        inp["sha256"] = hashlib.sha256((root / inp["path"]).read_bytes()).hexdigest()
    c["subject"]["claim_sha256"] = W.claim_sha256(str(path), c["subject"]["id"])
    return root, c


def test_genuine_refutations_are_accepted(made):
    root, certs, _ = made
    want = {"dlg-dual": ["tau = 0 is not in Z + 1/2", "at the member w = "],
            "dq-primal": ["tau = 1/2 is not in Z"],
            "chaikin-primal": ["tau = 3/2 is not in Z"],
            "chaikin-dual": ["phi(n) != delta_(n,0) at an integer n"],
            "dfh-dual": ["phi(n) != delta_(n,0) at an integer n", "at the member w = "],
            "dfh-primal": ["tau = 7/2 is not in Z"],
            "dd4-dual": ["tau = 0 is not in Z + 1/2"]}
    assert set(want) <= set(certs)
    for cid, parts in want.items():
        c = certs[cid]
        kind = CLAIMS[cid][1]
        assert c["subject"]["verdict"] == "refuted", cid
        assert [s["kind"] for s in c["steps"]] == ["limit_values", "norm"], cid
        lv, norm = c["steps"]
        assert lv["interpolatory"] == kind and lv["expect"] == "fails", cid
        assert (norm["n"], norm["relation"], norm["bound"]) == (1, "<", "1") and "expect" not in norm, cid
        assert lv.get("rank_point") == norm.get("point"), cid
        assert C.check_certificate(copy.deepcopy(c)) == [], cid
        failures, statement = verdict_of(root, c)
        assert failures == [], (cid, failures)
        assert statement.startswith(f"refuted: phi is not {kind} interpolatory: "), (cid, statement)
        assert "the scheme converges" in statement and "C^0 by Dyn's criterion" in statement, (cid, statement)
        for p in parts:
            assert p in statement, (cid, p, statement)
    # the producer's note names the witness the checker finds itself
    assert certs["chaikin-dual"]["steps"][0]["note"].startswith("not dual interpolatory: phi(-1) = 1/8, not 0")
    assert "at the rank point" in certs["dfh-dual"]["steps"][0]["note"]


def test_the_true_kind_is_still_confirmed(made):
    root, certs, _ = made
    c = certs["dd4-primal"]
    assert c["subject"]["verdict"] == "confirmed" and "expect" not in c["steps"][0]
    failures, statement = verdict_of(root, c)
    assert failures == [] and statement.startswith("confirmed: phi(n) = delta_(n,0)"), (failures, statement)


def test_no_refutation_certificate_without_convergence(made):
    root, certs, reasons = made
    assert "bad-primal" not in certs
    assert reasons["bad-primal"] == ("the sum rules fail, so the scheme does not converge: no limit function to "
                                     "refute with")
    report = run_audit(str(root / "s" / "claims.toml"))
    verdicts = {r.claim.id: r.verdict.verdict for r in report.results}
    assert verdicts["bad-primal"] == "refuted"  # the engine's verdict stands; it only has no certificate
    # "not interpolatory" of a scheme that does not converge: confirmed by the engine, no certificate either
    assert verdicts["bad-no"] == "confirmed" and "bad-no" not in certs
    assert reasons["bad-no"] == ("the sum rules fail, so the scheme does not converge: no limit function to "
                                 "certify with")


def test_flipped_printed_kind_is_rejected(made, tmp_path):
    root, certs, _ = made
    # the claim printing the other kind (rebound properly): no step refutes that kind
    r, c = rebind(root, tmp_path, certs["chaikin-dual"], dict(CLAIMS, **{"chaikin-dual": ("chaikin", "primal")}))
    assert C.check_certificate(copy.deepcopy(c)) == []
    failures, _ = verdict_of(r, c)
    assert failures == ["obligation: no limit_values step proves the scheme not primal interpolatory"], failures
    # unbound: the claims file changed under the certificate
    bare = copy.deepcopy(certs["chaikin-dual"])
    failures, _ = verdict_of(r, bare)
    assert failures and "sha256" in failures[0].lower(), failures
    # the step's kind flipped instead: chaikin is not primal either (the step is still refuted), but it no
    # longer speaks of the printed kind
    c = copy.deepcopy(certs["chaikin-dual"])
    c["steps"][0]["interpolatory"] = "primal"
    assert C.check_certificate(copy.deepcopy(c)) == []
    failures, _ = verdict_of(root, c)
    assert failures == ["obligation: no limit_values step proves the scheme not dual interpolatory"], failures
    # the step's kind flipped to the true one: the step holds, so it cannot expect fails
    c = copy.deepcopy(certs["dlg-dual"])
    c["steps"][0]["interpolatory"] = "primal"
    failures = C.check_certificate(copy.deepcopy(c))
    assert failures == ["step 0 (limit_values): expected to fail (expect = 'fails'), but the statement holds"]
    # and a confirmed claim rebound to print the false kind
    r, c = rebind(root, tmp_path / "b", certs["dd4-primal"], dict(CLAIMS, **{"dd4-primal": ("dd4", "dual")}))
    failures, _ = verdict_of(r, c)
    assert failures == ["obligation: no limit_values step proves the scheme dual interpolatory"], failures


def test_changed_lattice_values_are_rejected(made):
    root, certs, _ = made
    c = copy.deepcopy(certs["chaikin-dual"])
    c["steps"][0]["values"][0][1] = "1/4"
    failures, _ = verdict_of(root, c)
    assert failures and failures[0].startswith("step 0 (limit_values): "), failures
    c = copy.deepcopy(certs["dq-primal"])
    c["steps"][0]["values"] = [[x, "1" if x == "0" else "0"] for x, _ in c["steps"][0]["values"]]
    failures, _ = verdict_of(root, c)
    assert failures and failures[0].startswith("step 0 (limit_values): the refinement equation fails"), failures
    c = copy.deepcopy(certs["dfh-dual"])  # a family: one value's numerator changed
    c["steps"][0]["values"][0][1][0][0] = "7"
    failures, _ = verdict_of(root, c)
    assert failures and failures[0].startswith("step 0 (limit_values): "), failures
    c = copy.deepcopy(certs["dlg-dual"])  # tau changed to fit the printed kind
    c["steps"][0]["tau"] = "1/2"
    failures, _ = verdict_of(root, c)
    assert failures == ["step 0 (limit_values): tau = a'(1)/m is not 1/2"], failures


def test_dropped_or_moved_convergence_step_is_rejected(made):
    root, certs, _ = made
    for cid in ("dq-primal", "chaikin-dual", "dfh-dual"):
        c = copy.deepcopy(certs[cid])
        c["steps"] = c["steps"][:1]
        assert C.check_certificate(copy.deepcopy(c)) == []
        failures, _ = verdict_of(root, c)
        assert failures and failures[0].startswith("obligation: no C^0 convergence proof"), (cid, failures)
    c = copy.deepcopy(certs["dfh-dual"])  # the lattice values certified at another member than the norm step's
    c["steps"][0]["rank_point"] = {"w": "1/64"}
    assert C.check_certificate(copy.deepcopy(c)) == []
    failures, _ = verdict_of(root, c)
    assert failures and failures[0].startswith("obligation: no C^0 convergence proof"), failures


def test_copied_to_another_claim_is_rejected(made):
    root, certs, _ = made
    c = copy.deepcopy(certs["chaikin-dual"])  # phi(-1) = 1/8: it would refute dd4-dual too, were its steps dd4's
    c["subject"]["id"] = "dd4-dual"
    failures, _ = verdict_of(root, c)
    assert failures and "subject.claim_sha256 is not the SHA-256 of claim" in failures[0], failures
    c["subject"]["claim_sha256"] = certs["dd4-dual"]["subject"]["claim_sha256"]  # rebound to the claim
    with pytest.raises(C.Malformed, match="the claim's scheme 'dd4'"):
        verdict_of(root, c)  # whose scheme is not an input
    c["inputs"] = copy.deepcopy(certs["dd4-dual"]["inputs"])  # and to its scheme file: the masks are not its
    failures, _ = verdict_of(root, c)
    assert len(failures) == 2 and all("mask is not the problem's" in f for f in failures), failures


def test_verdict_word_changed_is_rejected(made):
    root, certs, _ = made
    for cid in ("dlg-dual", "chaikin-dual"):
        for word in ("confirmed", "undetermined"):
            c = copy.deepcopy(certs[cid])
            c["subject"]["verdict"] = word
            failures, _ = verdict_of(root, c)
            assert any("verdict " + word + ": a step expects its statement to fail" in f for f in failures), \
                (cid, word, failures)
        c = copy.deepcopy(certs[cid])  # confirmed with the step claimed to hold: the step fails
        c["subject"]["verdict"] = "confirmed"
        c["steps"][0].pop("expect")
        failures, _ = verdict_of(root, c)
        assert failures and failures[0].startswith("step 0 (limit_values): "), (cid, failures)
        assert any(w in failures[0] for w in ("tau = ", "phi(")), failures


def test_a_limit_values_step_without_a_kind_refutes_nothing(made):
    root, certs, _ = made
    c = copy.deepcopy(certs["chaikin-dual"])
    c["steps"][0].pop("interpolatory")
    failures = C.check_certificate(copy.deepcopy(c))
    assert failures == ["step 0 (limit_values): expected to fail (expect = 'fails'), but the statement holds"]
    with pytest.raises(ValueError, match="needs the"):
        W.limit_values_step([F(1, 4), F(3, 4), F(3, 4), F(1, 4)], 2, {F(1, 2): F(1, 2)}, expect="fails")


def test_a_family_refutation_must_hold_at_the_rank_point(tmp_path):
    """a = (1 - w) DD4 + w B3 (cubic B-spline): phi(n) = delta_(n,0) only at w = 0. At w = 1/2 the step of kind
    primal is refuted; moved to the rank point w = 0, where that member is interpolatory, it neither holds
    (phi(1) != 0 identically) nor is refuted: rejected both ways."""
    p = tmp_path / "blend.toml"
    p.write_text('name = "blend"\narity = 2\nparameters = ["w"]\nsymbol = "(1 - w)*(-1/16*z^-3 + 9/16*z^-1 + 1 + '
                 '9/16*z - 1/16*z^3) + w*(1/8*z^-2 + 1/2*z^-1 + 3/4 + 1/2*z + 1/8*z^2)"\n')
    s = load_scheme(str(p))
    lv = analyze(s, max_L=1, max_n=0).lattice
    fam, shift = W.family_from_laurent(s.symbol)
    vals = {F(j, lv.T): v for j, v in zip(lv.indices, lv.values) if not v.is_zero()}
    step = W.limit_values_step(fam, 2, vals, shift=shift, rank_point={"w": F(1, 2)}, interpolatory="primal",
                               expect="fails")
    cert = W.certificate(W.subject("fact", "t", "t", "refuted"), [], [step])
    assert C.check_certificate(copy.deepcopy(cert)) == []
    with pytest.raises(ValueError, match="interpolatory"):
        W.limit_values_step(fam, 2, vals, shift=shift, rank_point={"w": 0}, interpolatory="primal", expect="fails")
    moved = copy.deepcopy(cert)
    moved["steps"][0]["rank_point"] = {"w": "0"}
    failures = C.check_certificate(copy.deepcopy(moved))
    assert len(failures) == 1 and "(identically; at the rank point it is)" in failures[0], failures
    holds = copy.deepcopy(moved)
    holds["subject"]["verdict"] = "holds"
    holds["steps"][0].pop("expect")
    failures = C.check_certificate(holds)
    assert len(failures) == 1 and "(identically; at the rank point it is)" in failures[0], failures


def test_printed_not_interpolatory_is_certified_both_ways(made, tmp_path):
    """Printed "no": confirmed by a holding limit_values step of kind "no" (phi(n) != delta_(n,0) at an integer n:
    Chaikin, phi(-1) = 1/8), refuted by one expecting fails (phi(n) = delta_(n,0) identically: the 4-point family
    and DD4), each with the convergence proof; a flipped verdict, expect or printed kind is rejected."""
    root, certs, _ = made
    for cid, verdict, start in (("chaikin-no", "confirmed", "confirmed: phi is not interpolatory: phi(n) != "),
                                ("dlg-no", "refuted", "refuted: phi is interpolatory: phi(n) = delta_(n,0) at every"),
                                ("dd4-no", "refuted", "refuted: phi is interpolatory: phi(n) = delta_(n,0) at every")):
        c = certs[cid]
        lv = c["steps"][0]
        assert c["subject"]["verdict"] == verdict and lv["interpolatory"] == "no", cid
        assert ("expect" in lv) == (verdict == "refuted"), cid
        failures, statement = verdict_of(root, c)
        assert failures == [] and statement.startswith(start) and "C^0 by Dyn's criterion" in statement, \
            (cid, failures, statement)
        flipped = copy.deepcopy(c)  # the other verdict with the other expect: the step itself is then false
        flipped["subject"]["verdict"] = "refuted" if verdict == "confirmed" else "confirmed"
        if verdict == "confirmed":
            flipped["steps"][0]["expect"] = "fails"
        else:
            flipped["steps"][0].pop("expect")
        failures, _ = verdict_of(root, flipped)
        assert failures and failures[0].startswith("step 0 (limit_values): "), (cid, failures)
        no_conv = copy.deepcopy(c)
        no_conv["steps"] = no_conv["steps"][:1]
        failures, _ = verdict_of(root, no_conv)
        assert failures and failures[0].startswith("obligation: no C^0 convergence proof"), (cid, failures)
    # the refutation of "no" rebound to a claim printing "primal": no step of that kind
    r, c = rebind(root, tmp_path, certs["dd4-no"], dict(CLAIMS, **{"dd4-no": ("dd4", "primal")}))
    failures, _ = verdict_of(r, c)
    assert failures == ["obligation: no limit_values step proves the scheme not primal interpolatory"], failures
    # and Chaikin's confirmation moved to DD4's claim: the step's values are not DD4's lattice values
    c = copy.deepcopy(certs["chaikin-no"])
    c["steps"][0]["interpolatory"] = "no"
    c["steps"][0]["values"] = [[x, "1" if x == "0" else "0"] for x, _ in c["steps"][0]["values"]]
    failures, _ = verdict_of(root, c)
    assert failures and failures[0].startswith("step 0 (limit_values): "), failures
