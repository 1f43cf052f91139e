"""Producers: every certificate they produce passes the independent checker; tampered ones do not.

The He et al. audit (≈ 30 s) runs once per module (fixture); everything else is cheap.
"""

from __future__ import annotations

import copy
import glob
import json
import os
import time
from fractions import Fraction as F

import pytest

from subcert.analysis import analyze
from subcert.analysis.regularity import holder_exponent
from subcert.analysis.regularity.engine import _norm_bound
from subcert.certify import check as C
from subcert.certify import assemble as P
from subcert.certify import writer as W
from subcert.claims.audit import run_audit
from subcert.analysis.region import region_1d
from subcert.claims.checks import CHECKS
from subcert.claims.kinds import design_families as DF
from subcert.claims.kinds import regularity as REG
from subcert.claims.model import Proof, Verdict
from subcert.exact.ratfunc import RatFunc, Ring
from subcert.scheme import load_scheme

from .conftest import HE2025_GROUP, checked

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIT = os.path.join(ROOT, "proofs", "literature")
HE = os.path.join(ROOT, "proofs", "he2025")
HE_CLAIMS = os.path.join(HE, "claims.toml")
LIT_CLAIMS = os.path.join(LIT, "claims.toml")
HE_POINT = {"omega": F(3, 1000), "mu3": F(3734, 10000)}

# verdicts that must get a certificate (a regression below these fails)
HE_CERTIFIED = {"rules-3.1", "lemma-2.3", "symbol-3.1", "factor-3.1", "prescribed-values-3", "thm-3.1-C0",
                "thm-3.1-C1", "thm-3.1-C2", "thm-3.2-tau", "thm-3.2-derivatives", "thm-3.2-degree3", "thm-3.2-a4",
                "example-3.3-C0", "example-3.3-C1", "example-3.3-C2", "example-3.3-best", "example-3.3-best-C2",
                "example-3.3-nearer-smoother", "title-dual-interpolatory", "thm-3.1-C0-lower", "thm-3.1-C0-upper",
                "thm-3.1-C1-lower", "thm-3.1-C1-upper", "thm-3.1-C2-lower", "thm-3.1-C2-upper", "thm-3.2-no-degree4",
                "thm-3.2-no-degree4-argument", "parameters-effective", "norm-S1", "norm-S2", "norm-S3", "lhs-3",
                "families-3"}
LIT_CERTIFIED = {"dlg-C1-L2", "planted-C1-L2-too-wide", "dlg-tau", "planted-cubic-reproduction", "dlg-interpolatory",
                 "dd4-C1", "planted-C2-at-w-1/32"}


def accepts(obj, root=None) -> bool:
    try:
        return C.check_certificate(json.loads(W.dumps(obj)), inputs_root=root) == []
    except C.Malformed:
        return False


pytestmark = HE2025_GROUP


@pytest.fixture(scope="module")
def he_audit(he2025_audit, he2025_certificates):
    """The session's he2025 audit and its certificates (conftest: made once per process, shared with
    test_obligations_kinds and test_smoothness_claim_certificates; this module's tests read copies)."""
    return he2025_audit, copy.deepcopy(he2025_certificates)


@pytest.fixture(scope="module")
def lit_audit():
    report = run_audit(LIT_CLAIMS)
    return report, P.audit_certificates(report, LIT_CLAIMS)


# ---- audit verdicts ---------------------------------------------------------------------------------------

def _check_all(report, certs, root=ROOT):
    assert list(certs) == [r.claim.id for r in report.results]
    for r in report.results:
        c = certs[r.claim.id]
        if not c:
            assert isinstance(c, P.NoCertificate) and c.reason, r.claim.id
            continue
        assert c["subject"] == {**c["subject"], "kind": "audit-claim", "id": r.claim.id,
                                "verdict": r.verdict.verdict}
        assert c["subject"]["statement"].startswith(r.claim.statement)
        if r.verdict.correction:
            assert r.verdict.correction in c["subject"]["statement"]
        failures, _, _, seconds = checked(c, root)  # = C.check_certificate(json.loads(W.dumps(c)), root), timed
        assert failures == [], r.claim.id
        assert seconds < 5, r.claim.id
        paths = [i["path"] for i in c["inputs"]]
        assert paths and all(not os.path.isabs(p) and not p.startswith("..") for p in paths)


def test_literature_audit_certificates(lit_audit):
    report, certs = lit_audit
    _check_all(report, certs)
    got = {k for k, c in certs.items() if c}
    assert LIT_CERTIFIED <= got
    assert len(got) >= 7
    assert certs["dlg-C1-L2"]["inputs"][0]["path"] == "proofs/literature/claims.toml"
    assert "proofs/literature/dyn-levin-gregory-4point-family.toml" in [i["path"] for i in certs["dlg-C1-L2"]["inputs"]]
    lv, conv = certs["dlg-interpolatory"]["steps"]
    assert lv["kind"] == "limit_values" and lv["interpolatory"] == "primal" and "family" in lv
    assert (conv["kind"], conv["n"], conv["relation"], conv["bound"]) == ("norm", 1, "<", "1")  # C^0 (Dyn)
    assert conv["point"] == lv["rank_point"]  # the member proved convergent is where simplicity is checked
    (hc,) = certs["planted-C2-at-w-1/32"]["steps"]
    assert (hc["kind"], hc["claim"], hc["bound"], hc["expect"]) == ("holder_claim", "C^n", "2", "fails")
    assert hc["point"] == {"w": "1/32"} and [b["kind"] for b in hc["bounds"]] == ["spectral_lower"]
    (hc,) = certs["dd4-C1"]["steps"]
    assert (hc["kind"], hc["claim"], hc["bound"], hc.get("expect", "holds")) == ("holder_claim", "C^n", "1", "holds")


def test_every_kind_is_certified_by_its_check():
    """Every registered kind's check is one of claims/kinds/, which build their steps with their verdict (the next
    test: every verdict of both audits carries its Proof): no producer is left to recompute a case split."""
    assert CHECKS and all(fn.__module__.startswith("subcert.claims.kinds.") for fn in CHECKS.values())


def test_verdicts_carry_the_steps_of_their_certificates(he_audit, lit_audit):
    """Every verdict carries a Proof, and its certificate's steps are exactly those steps, bound to the schemes the
    proof names (none for a claim of a [[design]] table, which the claims file holds)."""
    seen = 0
    for report, certs in (he_audit, lit_audit):
        for r in report.results:
            proof = r.verdict.proof
            assert isinstance(proof, Proof), r.claim.id
            cert = certs[r.claim.id]
            if r.verdict.verdict == "undetermined" and r.claim.kind != "norm_classes":  # none, or one without steps
                assert not cert or cert["steps"] == [], r.claim.id
                continue
            if proof.reason is not None:
                assert not cert, r.claim.id
                continue
            assert cert["steps"] == list(proof.steps), r.claim.id
            assert all(s in report.schemes for s in proof.schemes), r.claim.id
            # a claim of a [[design]] table (lemma24_lhs, design_families) binds to the claims file only; every
            # other to its schemes
            assert bool(proof.schemes) == (r.claim.kind not in ("lemma24_lhs", "design_families")), r.claim.id
            seen += 1
    assert seen >= 12


def test_he_audit_certificates(he_audit):
    report, certs = he_audit
    _check_all(report, certs)
    got = {k for k, c in certs.items() if c}
    assert HE_CERTIFIED <= got, HE_CERTIFIED - got
    assert len(got) >= 33
    pe = certs["parameters-effective"]
    assert [(st["kind"], st.get("expect", "holds"), st.get("role", "proof")) for st in pe["steps"]] == [
        ("effective_parameters", "fails", "witness"), ("effective_parameters", "holds", "correction"),
        ("reparametrisation", "holds", "correction")]
    assert pe["steps"][0]["count"] == 2 and pe["steps"][1]["count"] == 1
    (ho,) = certs["example-3.3-nearer-smoother"]["steps"]
    assert ho["kind"] == "holder_order" and ho["relation"] == ">=" and ho["expect"] == "fails"
    assert [b["kind"] for b in ho["first"]["bounds"]] == ["spectral_lower"]
    assert ho["first"]["point"] == {"mu3": "1867/5000", "omega": "3/1000"}
    lv, conv = certs["title-dual-interpolatory"]["steps"]
    assert lv["interpolatory"] == "dual" and lv["tau"] == "1/2"
    assert conv["kind"] == "norm" and conv["n"] == 1 and conv["point"] == lv["rank_point"]
    assert certs["rules-3.1"]["steps"] == []  # the checker compares the printed rules with the mask itself
    pv = certs["prescribed-values-3"]["steps"]
    assert [(s["kind"], s.get("expect", "holds")) for s in pv] == [("limit_values", "holds"), ("norm", "holds"),
                                                                   ("polynomial_identity", "fails")]
    b0 = certs["thm-3.1-C0-lower"]["steps"]
    assert [st["kind"] for st in b0] == ["reparametrisation", "boundary_line", "boundary_line"]
    assert all([x["kind"] for x in st["steps"]] == ["criterion_on_interval", "criterion_fails_on_interval"]
               for st in b0[1:])
    b1 = [(st["kind"], st.get("expect", "holds"), st.get("role", "proof")) for st in certs["thm-3.1-C1-lower"]["steps"]]
    assert b1 == [("reparametrisation", "holds", "proof"), ("boundary_line", "holds", "proof"),
                  ("boundary_line", "fails", "witness"), ("boundary_line", "holds", "correction")]
    (ns,) = certs["thm-3.2-no-degree4-argument"]["steps"]
    assert ns["kind"] == "no_solution" and ns["expect"] == "fails" and isinstance(ns["point"]["mu3"], dict)
    assert [st["kind"] for st in certs["thm-3.2-no-degree4"]["steps"]] == ["family_divides", "reparametrisation",
                                                                           "nowhere_divides", "nowhere_divides"]
    assert certs["norm-S3"]["subject"]["verdict"] == "undetermined"
    assert [st["kind"] for st in certs["norm-S3"]["steps"]] == ["class_sum"] * 3
    assert certs["lhs-3"]["steps"] == []  # the checker builds the sum from the claims file's [[design]] table
    assert "builds the sum from the [[design]] table itself" in certs["lhs-3"]["subject"]["statement"]
    fam = certs["families-3"]
    assert [(st["kind"], st.get("expect", "holds"), st.get("role", "proof")) for st in fam["steps"]] == [
        ("design_solution", "fails", "witness"), ("design_solution", "holds", "correction")] * 2 + [
        ("design_solution", "holds", "proof"), ("design_solution", "fails", "witness"),
        ("design_solution", "holds", "correction")]
    assert all(st["ansatz"] == fam["steps"][0]["ansatz"] and st["values"] == fam["steps"][0]["values"]
               for st in fam["steps"])
    assert [len(f) for f in fam["steps"][0]["ansatz"][0]] == [1, 6, 6, 6, 6, 8]  # 1/216, sigma_6^4, B (printed)
    assert fam["steps"][0]["shift"] == -13 and [e[0] for e in fam["steps"][0]["eliminate"]] == ["b3"]
    assert "not certified" in fam["subject"]["statement"]
    kinds = [s["kind"] for s in certs["thm-3.1-C0"]["steps"]]
    assert kinds.count("wedge") == 2 and "reparametrisation" in kinds and "criterion_on_interval" in kinds
    c1 = certs["thm-3.1-C1"]
    roles = [(s["kind"], s.get("role", "proof"), s.get("expect", "holds")) for s in c1["steps"]]
    assert ("norm", "witness", "fails") in roles and not any(k == "point_in_set" for k, _, _ in roles)
    assert ("criterion_on_interval", "correction", "holds") in roles
    ex = certs["example-3.3-C0"]
    assert [s.get("role") for s in ex["steps"]] == ["witness", "correction"]
    assert ex["steps"][1]["param"] == "mu3"
    lem = certs["lemma-2.3"]
    assert any(s.get("expect") == "fails" and s["kind"] == "value" and s["k"] == 1 for s in lem["steps"])
    sym = certs["symbol-3.1"]
    assert any(s["kind"] == "polynomial_identity" and s.get("role") == "correction" for s in sym["steps"])


def test_counts(he_audit, lit_audit):
    """How many verdicts get a certificate (all 33 of the paper's, all 7 of the literature's)."""
    n_he = sum(1 for c in he_audit[1].values() if c)
    n_lit = sum(1 for c in lit_audit[1].values() if c)
    assert n_he >= 33 and n_lit >= 7
    print(f"certified: he2025 {n_he}/{len(he_audit[1])}, literature {n_lit}/{len(lit_audit[1])}")


def test_swapped_verdicts_rejected(he_audit, lit_audit):
    certs = {**he_audit[1], **lit_audit[1]}
    for cid, c in certs.items():
        if not c:
            continue
        v = c["subject"]["verdict"]
        # (undetermined and confirmed both forbid failing steps: the rules cannot tell them apart)
        swaps = ["refuted", "corrected"] if v in ("confirmed", "undetermined") else ["confirmed", "holds", "undetermined"]
        for w in swaps:
            bad = copy.deepcopy(c)
            bad["subject"]["verdict"] = w
            assert not accepts(bad), (cid, w)


def test_witness_moved_into_certified_region_rejected(he_audit, lit_audit):
    # literature: w = 1/5 -> 1/10, inside the certified (0, (sqrt 5 - 1)/8); the norm value updated to the truth
    c = copy.deepcopy(lit_audit[1]["planted-C1-L2-too-wide"])
    (nrm,) = c["steps"]
    nrm["point"] = {"w": "1/10"}
    fam = W.Family(["w"], [{(i,): F(x) for i, x in enumerate(co)} for co in [[0, -1], [], [F(1, 2), 1], [1],
                                                                            [F(1, 2), 1], [], [0, -1]]])
    nrm["value"] = W.num(W.norm_value(fam.at({"w": F(1, 10)}), 2, 2, 2))
    assert F(nrm["value"]) < 1
    assert C.check_certificate(json.loads(W.dumps(lit_audit[1]["planted-C1-L2-too-wide"]))) == []
    assert not accepts(c)
    # the paper: the C^1 witness moved onto the exact wedge (t in the certified interval, omega > -2)
    c = copy.deepcopy(he_audit[1]["thm-3.1-C1"])
    crit = next(s for s in c["steps"] if s["kind"] == "criterion_on_interval")
    t = F(crit["cells"][0]["sample"])
    pt = {"omega": F(-1), "mu3": F(75, 64) + t * (F(-1) + 2)}
    for s in c["steps"]:
        if s["kind"] == "norm":
            s["point"] = {k: W.num(v) for k, v in pt.items()}
            fam = W.Family(s["family"]["vars"], [{tuple(e): F(x) for x, e in n} for n in s["family"]["numerators"]],
                           {tuple(e): F(x) for x, e in s["family"]["denominator"]})
            s["value"] = W.num(W.norm_value(fam.at(pt), 6, s["n"], s["L"]))
            assert F(s["value"]) < 1
    assert not accepts(c)


def test_holder_statements_tampered_rejected(he_audit, lit_audit):
    # the planted C^2 refutation moved to C^1 (alpha ~ 1.228 does not refute C^1): rejected
    c = copy.deepcopy(lit_audit[1]["planted-C2-at-w-1/32"])
    c["steps"][0]["bound"] = "1"
    assert not accepts(c)
    # the bound taken at another member of the family than the one the claim names: rejected
    c = copy.deepcopy(lit_audit[1]["planted-C2-at-w-1/32"])
    c["steps"][0]["point"]["w"] = "1/16"
    assert not accepts(c)
    # the two points of the order claim exchanged: the bounds then decide nothing (and the refutation fails)
    c = copy.deepcopy(he_audit[1]["example-3.3-nearer-smoother"])
    st = c["steps"][0]
    st["first"], st["second"] = st["second"], st["first"]
    assert not accepts(c)
    # a limit value changed: the refinement equation fails
    c = copy.deepcopy(he_audit[1]["title-dual-interpolatory"])
    c["steps"][0]["values"][0][1][0][0] = W.num(F(c["steps"][0]["values"][0][1][0][0]) + 1)
    assert not accepts(c)


def test_boundary_and_new_statements_tampered_rejected(he_audit):
    certs = he_audit[1]
    # a confirmed boundary line whose slope is moved off the region end: no longer proved
    c = copy.deepcopy(certs["thm-3.1-C0-lower"])
    c["steps"][1]["line"]["a1"] = W.num(F(c["steps"][1]["line"]["a1"]) + F(1, 10**6))
    assert not accepts(c)
    # the outside (failing) interval dropped: one side only does not make a boundary
    c = copy.deepcopy(certs["thm-3.1-C0-lower"])
    c["steps"][1]["steps"] = c["steps"][1]["steps"][:1]
    assert not accepts(c)
    # the failing interval widened into the region: the criterion holds there, the failure check rejects it
    c = copy.deepcopy(certs["thm-3.1-C0-lower"])
    out = c["steps"][1]["steps"][1]
    ends = out["interval"]
    k = 0 if isinstance(ends[1], dict) else 1  # the rational end is the far one; move the exact end inwards
    ins = c["steps"][1]["steps"][0]["interval"]
    far = next(e for e in ins if isinstance(e, str))
    out["interval"][1 - k] = far
    assert not accepts(c)
    # the witness point of a wrong branch moved to the other side of the apex: not on the branch
    c = copy.deepcopy(certs["thm-3.1-C1-lower"])
    wit = next(st for st in c["steps"] if st.get("expect") == "fails")
    wit["x"] = W.num(2 * F(c["steps"][1]["apex"][0]) - F(wit["x"]))
    assert not accepts(c)
    # the correction's line replaced by the printed (wrong) one: rejected
    c = copy.deepcopy(certs["thm-3.1-C1-lower"])
    corr = next(st for st in c["steps"] if st.get("role") == "correction")
    corr["line"] = dict(wit["line"])
    assert not accepts(c)
    # the exact solution perturbed: no longer a solution
    c = copy.deepcopy(certs["thm-3.2-no-degree4-argument"])
    c["steps"][0]["point"]["mu3"]["u"] = W.num(F(c["steps"][0]["point"]["mu3"]["u"]) + F(1, 10**9))
    assert not accepts(c)
    # sigma^4 does divide (generation degree 3): nowhere_divides with n = 4 is false
    c = copy.deepcopy(certs["thm-3.2-no-degree4"])
    c["steps"][2]["n"] = 4
    assert not accepts(c)
    # the printed count lowered to 1: a one-variable reparametrisation does not refute it
    c = copy.deepcopy(certs["parameters-effective"])
    c["steps"][0]["count"] = 1
    assert not accepts(c)
    # a printed class weight changed: the match no longer adds up; the witness of S1 moved onto the
    # correct class: the printed sum there is a class sum again (or the checker rejects the point)
    c = copy.deepcopy(certs["norm-S3"])
    c["steps"][0]["terms"][0][0] = W.num(F(c["steps"][0]["terms"][0][0]) * 2)
    assert not accepts(c)
    c = copy.deepcopy(certs["norm-S1"])
    good = next(st for st in c["steps"] if st["kind"] == "class_sum" and st.get("role", "proof") == "proof")
    wit = c["steps"][0]
    wit["terms"] = good["terms"]
    assert not accepts(c)


def test_the_ansatz_is_read_as_its_printed_product():
    """The design_families steps' ansatz: the rational constant first, z^k as the shift, each other factor of the
    top-level product in printed order (a power repeated), their product the printed ansatz exactly; a factor
    that is not a polynomial, or a power beyond the degree limit, is refused with the reason."""
    names = ["b0", "b1", "w"]
    ring = Ring(tuple(names))
    for text, shift, lens in [("z^(-13)*(1+z+z^2)^2*(b0 + b1*z)/216", -13, [1, 3, 3, 2]),
                              ("-(z^2*(1+z))^2/(3*z)*2", 3, [1, 2, 2]),
                              ("(b0 - b0 + 2)*(1 + w*z)*z^0", 0, [1, 2]), ("b0 + z*b1", 0, [2])]:
        got_shift, factors = DF.ansatz_product(text, names)
        assert (got_shift, [len(f) for f in factors]) == (shift, lens)  # a dict: the constant, else an fmpq_mpoly
        prod = RatFunc(ring, ring.z()) ** shift
        for f in factors:
            prod = prod * (RatFunc.const(ring, f[(0,) * 4]) if isinstance(f, dict) else RatFunc(ring, f))
        assert prod == RatFunc.parse(ring, text), text
    assert DF.ansatz_product("(1+z)/(b0+z)", names) == "a factor of the ansatz is not a polynomial"
    assert DF.ansatz_product("1 + 1/z", names) == "a factor of the ansatz is not a polynomial"
    assert "degree limit" in DF.ansatz_product("((1+z)^1000)^3", names)


def test_design_certificates_tampered_rejected(he_audit):
    certs = he_audit[1]

    def rel(st, var):
        return next(r for r in st["relations"] if r[0] == var)[1]

    # family 1's repair omega = -2 put back to the printed omega = 2: the correction no longer holds
    c = copy.deepcopy(certs["families-3"])
    rel(c["steps"][1], "omega")["numerator"][0][0] = "2"
    assert not accepts(c)
    # the printed family 1 replaced by its repair while still marked as failing: it is a solution, rejected
    c = copy.deepcopy(certs["families-3"])
    c["steps"][0]["relations"] = c["steps"][1]["relations"]
    assert not accepts(c)
    # family 4's added mu1 dropped from the correction: mu1 stays free, the equations do not vanish
    c = copy.deepcopy(certs["families-3"])
    c["steps"][6]["relations"] = [r for r in c["steps"][6]["relations"] if r[0] != "mu1"]
    assert not accepts(c)
    # a prescribed value changed (phi(1/2) = 75 omega/128 + mu3 -> 75 omega/128 + 2 mu3): family 3 no longer solves
    c = copy.deepcopy(certs["families-3"])
    for st in c["steps"]:
        for x, p in st["values"]:
            if x in ("1/2", "-1/2"):
                for t in p:
                    if t[0] == "1":
                        t[0] = "2"
    assert not accepts(c)
    # the ansatz's sigma_6^4 made sigma_6^3: the sum rules fail for every family
    c = copy.deepcopy(certs["families-3"])
    c["steps"][4]["ansatz"][0].pop(1)
    assert not accepts(c)


def test_dropped_correction_rejected(he_audit):
    for cid, c in he_audit[1].items():
        if not c or c["subject"]["verdict"] != "corrected":
            continue
        bad = copy.deepcopy(c)
        bad["steps"] = [s for s in bad["steps"] if s.get("role") != "correction"]
        assert not accepts(bad), cid
        bad = copy.deepcopy(c)
        for s in bad["steps"]:
            if s.get("role") == "correction":
                s.pop("role")
        assert not accepts(bad), cid
        bad = copy.deepcopy(c)  # the refuting step turned into a claim that holds: false
        for s in bad["steps"]:
            s.pop("expect", None)
        assert not accepts(bad), cid


def test_deterministic(he_audit, lit_audit):
    report, certs = he_audit
    again = P.audit_certificates(report, HE_CLAIMS)
    for cid, c in certs.items():
        if c:
            assert W.dumps(c) == W.dumps(again[cid])
    rep2 = run_audit(LIT_CLAIMS)  # a fresh audit: the same bytes
    for cid, c in P.audit_certificates(rep2, LIT_CLAIMS).items():
        if c:
            assert W.dumps(c) == W.dumps(lit_audit[1][cid])


def test_inputs_hash_the_files(lit_audit):
    c = lit_audit[1]["dlg-C1-L2"]
    bad = copy.deepcopy(c)
    bad["inputs"][0]["sha256"] = "0" * 64
    assert accepts(c, ROOT) and not accepts(bad, ROOT) and accepts(bad)


# ---- analyze ----------------------------------------------------------------------------------------------------

def _schemes():
    return [p for p in sorted(glob.glob(os.path.join(LIT, "*.toml"))) if not p.endswith("claims.toml")]


def test_analysis_certificates_corpus():
    for path in _schemes() + [os.path.join(HE, "scheme-normalised.toml")]:
        s = load_scheme(path)
        an = analyze(s)
        c = P.analysis_certificate(s, an, path)
        assert c["subject"]["kind"] == "analysis" and c["subject"]["verdict"] == "holds"
        assert accepts(c, ROOT), path
        kinds = [st["kind"] for st in c["steps"]]
        if s.is_parametric:
            assert "family_divides" in kinds and "norm" not in kinds and "not_divides" in kinds
        else:
            assert kinds[:2] == ["divides", "not_divides"] and kinds.count("norm") == len(an.norms)
            assert c["steps"][0]["n"] == an.sigma_multiplicity
        bad = copy.deepcopy(c)
        bad["subject"]["verdict"] = "fails"
        assert not accepts(bad)


def test_analysis_certificate_he_point_and_budget():
    s = load_scheme(os.path.join(HE, "scheme-normalised.toml")).at(HE_POINT)
    an = analyze(s, max_L=3)
    c = P.analysis_certificate(s, an, os.path.join(HE, "scheme-normalised.toml"))
    norms = [st for st in c["steps"] if st["kind"] == "norm"]
    assert len(norms) == 12 and {st["L"] for st in norms} == {1, 2, 3}  # L = 3: 216 classes, still cheap
    t0 = time.process_time()
    assert accepts(c)
    assert time.process_time() - t0 < 3
    for st in norms:
        assert (F(st["value"]) < 1) == (st["relation"] == "<")
    # L = 4 of a six-ary scheme costs the checker seconds: left out, and said so
    b = load_scheme(os.path.join(LIT, "bspline-six-ary-order4.toml"))
    c = P.analysis_certificate(b, analyze(b, max_L=4, max_n=1))
    assert "(n, L) = (1, 4)" in c["subject"]["statement"]
    assert max(st["L"] for st in c["steps"] if st["kind"] == "norm") == 3
    assert accepts(c)


# ---- regularity -------------------------------------------------------------------------------------------------

def _regularity(path, at=None):
    s = load_scheme(path)
    if at:
        s = s.at(at)
    h = holder_exponent(s)
    c = P.regularity_certificate(s, h, path)
    t0 = time.process_time()
    assert accepts(c, ROOT), path
    return h, c, time.process_time() - t0


def _alpha(c):
    lo = [F(st["alpha_lower"]) for st in c["steps"] if "alpha_lower" in st]
    hi = [F(st["alpha_upper"]) for st in c["steps"] if "alpha_upper" in st]
    return (lo[0] if lo else None), (hi[0] if hi else None)


@pytest.mark.parametrize("name, r", [("bspline-binary-order2", 2), ("bspline-binary-order4", 4),
                                     ("bspline-binary-order5", 5), ("chaikin", 3), ("bspline-ternary-order3", 3),
                                     ("bspline-ternary-order4", 4), ("bspline-quaternary-order3", 3),
                                     ("bspline-six-ary-order4", 4)])
def test_regularity_bsplines(name, r):
    h, c, secs = _regularity(os.path.join(LIT, name + ".toml"))
    assert _alpha(c) == (r - 1, r - 1)
    assert f"alpha = {r - 1} exactly" in c["subject"]["statement"]
    assert secs < 1


def test_regularity_dubuc_deslauriers_and_he():
    _, c, secs = _regularity(os.path.join(LIT, "dubuc-deslauriers-4point.toml"))
    assert _alpha(c) == (2, 2) and secs < 1
    _, c, secs = _regularity(os.path.join(LIT, "dubuc-deslauriers-6point.toml"))
    lo, hi = _alpha(c)
    import math
    assert lo <= math.log2(64 / 9) <= hi and hi - lo < F(1, 10**6) and secs < 1
    assert "log_2(64/9)" in c["subject"]["statement"]
    h, c, secs = _regularity(os.path.join(HE, "scheme-normalised.toml"), HE_POINT)
    lo, hi = _alpha(c)
    assert lo <= h.lower and h.upper <= hi and 2 < lo and secs < 1
    kinds = [st["kind"] for st in c["steps"]]
    assert kinds == ["spectral_lower", "polytope_upper"]
    assert all(st["size"] == h.certificate["index_range"]["N"] and st["offset"] == 0 for st in c["steps"])
    bad = copy.deepcopy(c)  # a stronger lower bound than the polytope gives is rejected
    bad["steps"][1]["alpha_lower"] = W.num(hi + F(1, 1000))
    assert not accepts(bad)


def test_regularity_without_checkable_lower_and_norm_fallback():
    s = load_scheme(os.path.join(LIT, "dubuc-deslauriers-6point.toml"))
    h = holder_exponent(s)
    h2 = copy.deepcopy(h)
    h2.certificate["lower"] = {**h2.certificate["lower"], "kind": "complex"}
    c = P.regularity_certificate(s, h2)
    assert [st["kind"] for st in c["steps"]] == ["polytope_upper"]
    assert "only the lower bound of alpha" in c["subject"]["statement"] and accepts(c)
    h3 = copy.deepcopy(h)  # the engine's norm fallback (column sums): re-done with the checker's row sums
    d = [F(x) for x in h.certificate["difference_mask"]]
    rho, up = _norm_bound([W.q(x) for x in d], 2, 6, time.monotonic() + 5, F(1, 10**6))
    h3.certificate["upper"] = up
    c = P.regularity_certificate(s, h3)
    assert [st["kind"] for st in c["steps"]] == ["spectral_lower", "norms_upper"] and accepts(c)
    lo, hi = _alpha(c)
    assert lo <= hi


# ---- one-parameter regions ---------------------------------------------------------------------------------------

def test_region_certificates():
    path = os.path.join(LIT, "hassan-ivrissimtzis-dodgson-sabin-ternary-4point-family.toml")
    s = load_scheme(path)
    reg, _ = region_1d(s, 2, 1, (None, None))
    c = P.region_certificate(s, reg, path, 2, 1)
    assert accepts(c, ROOT) and c["subject"]["kind"] == "region"
    (st,) = c["steps"]
    assert st["interval"] == ["1/15", "1/9"] and st["n"] == 3  # C^2 for 1/15 < mu < 1/9 (Hassan et al. 2002)
    bad = copy.deepcopy(c)
    bad["steps"][0]["interval"][1] = "1/8"
    assert not accepts(bad)
    # unbounded intervals and ends of degree > 2 are skipped and said so
    from subcert.analysis.region1d import Interval
    from subcert.exact.algebraic import RealAlgebraic, real_roots
    from flint import fmpz_poly

    reg2 = copy.copy(reg)
    reg2.intervals = [Interval(None, RealAlgebraic.rational(W.q(-5)))] + reg2.intervals
    c2 = P.region_certificate(s, reg2, path, 2, 1)
    assert "unbounded" in c2["subject"]["statement"] and len(c2["steps"]) == 1 and accepts(c2)
    reg3 = copy.copy(reg)
    cub = real_roots(fmpz_poly([-2, 0, 0, 1000]))[0]  # 2^(1/3)/10 ≈ 0.126, degree 3
    assert cub.degree == 3
    reg3.intervals = [Interval(RealAlgebraic.rational(W.q(F(1, 9))), cub)]
    none = P.region_certificate(s, reg3, path, 2, 1)
    assert not none and "degree > 2" in none.reason
    dlg = os.path.join(LIT, "dyn-levin-gregory-4point-family.toml")
    s = load_scheme(dlg)
    reg, _ = region_1d(s, 1, 2, (None, None))
    c = P.region_certificate(s, reg, dlg, 1, 2)
    assert accepts(c)
    with pytest.raises(ValueError):
        P.region_certificate(s, reg, dlg, 1, 3)


def test_regularity_not_convergent():
    for coeffs in ([1, 2], [F(3, 4), F(3, 4)]):  # no sum rule; a(1) = 3/2 != 2
        h = holder_exponent((coeffs, 2))
        assert not h.convergent
        c = P.regularity_certificate(None, h)
        assert "does not converge" in c["subject"]["statement"] and accepts(c)


# ---- every verdict a certificate: value claims at a point, refuted divides, undetermined regularity --------------

def _mini_root(tmp_path, claims: str):
    """A root with proofs/lit (copies of literature scheme files) and a claims file of its own."""
    import shutil

    root = tmp_path / "r"
    shutil.copytree(LIT, root / "proofs" / "lit")
    (root / "pyproject.toml").write_text("")
    (root / "proofs" / "lit" / "mini.toml").write_text(claims)
    return str(root), str(root / "proofs" / "lit" / "mini.toml")


MINI = '''[paper]
id = "mini"
title = "value claims at a point, symmetry, a refuted divisibility"
source = "made up for the tests"

[[scheme]]
id = "b4"
file = "bspline-binary-order4.toml"
[[scheme]]
id = "dlg"
file = "dyn-levin-gregory-4point-family.toml"
[[claim]]
id = "dlg-at-support"
location = "x"
statement = "at w = 1/16 the mask has nine coefficients"
kind = "value"
quantity = "support"
scheme = "dlg"
at = { w = "1/16" }
expected = [-3, 3]
[[claim]]
id = "dlg-at-sigma"
location = "x"
statement = "at w = 1/16 sigma has multiplicity 4"
kind = "value"
quantity = "sigma_multiplicity"
scheme = "dlg"
at = { w = "1/16" }
expected = 4
[[claim]]
id = "dlg-at-order"
location = "x"
statement = "at w = 1/16 the approximation order is 4"
kind = "value"
quantity = "approximation_order"
scheme = "dlg"
at = { w = "1/16" }
expected = 4
[[claim]]
id = "dlg-primal"
location = "x"
statement = "the mask is symmetric about an integer"
kind = "value"
quantity = "symmetry"
scheme = "dlg"
expected = "primal"
[[claim]]
id = "dlg-tau-at"
location = "x"
statement = "at w = 1/16 tau is 0"
kind = "value"
quantity = "tau"
scheme = "dlg"
at = { w = "1/16" }
expected = "0"
[[claim]]
id = "b4-sigma5"
location = "x"
statement = "(1 + z)^5 divides a(z)"
kind = "divides"
scheme = "b4"
factor = "(1 + z)^5"
[[claim]]
id = "b4-C1"
location = "x"
statement = "the cubic B-spline is C^1"
kind = "regularity"
scheme = "b4"
at = {}
smoothness = 1
'''


def test_every_verdict_of_a_mini_audit_has_a_checked_certificate(tmp_path):
    root, claims = _mini_root(tmp_path, MINI)
    report = run_audit(claims)
    got = {r.claim.id: r.verdict.verdict for r in report.results}
    assert got["b4-sigma5"] == "refuted" and got["b4-C1"] == "confirmed", got
    results = list(report.results)
    # an undetermined regularity verdict (the audit's verdict replaced, with what the check tries when the bounds do
    # not decide): the bounds that were tried, nothing more
    und = copy.copy(next(r for r in results if r.claim.id == "b4-C1"))
    h = report.context.holder(und.claim.scheme, {})
    und.verdict = Verdict("undetermined", "the bounds do not decide", {}, proof=REG.tried(und.claim, h))
    results.append(und)
    for r in results:
        c = P.claim_certificate(r, report, claims)
        assert c, (r.claim.id, getattr(c, "reason", None))
        failures, _, statement = C.verify(json.loads(W.dumps(c)), root)
        assert failures == [] and statement.startswith(r.verdict.verdict + ": "), (r.claim.id, failures, statement)
        for v in ("confirmed", "refuted", "corrected", "undetermined"):  # the verdict word is bound both ways
            if v != r.verdict.verdict:
                bad = copy.deepcopy(c)
                bad["subject"]["verdict"] = v
                assert C.verify(bad, root)[0], (r.claim.id, v)
        if r is und:
            assert c["steps"] and "[undetermined: the certified bounds of alpha" in c["subject"]["statement"]
            assert {st["kind"] for st in c["steps"]} <= {"spectral_lower", "polytope_upper", "norms_upper"}


def test_steps_that_do_not_support_the_verdict_give_no_certificate_not_a_crash(tmp_path):
    """A kind whose steps contradict its verdict (a defect of its check) costs that verdict its certificate, with
    the reason; the audit goes on (it stopped with an internal error)."""
    root, claims = _mini_root(tmp_path, MINI)
    report = run_audit(claims)
    r = copy.copy(next(r for r in report.results if r.claim.id == "b4-C1"))
    good = r.verdict.proof
    assert P.claim_certificate(r, report, claims)  # as the check made it: a certificate
    r.verdict = Verdict("refuted", "a verdict its steps do not support", {}, proof=good)
    c = P.claim_certificate(r, report, claims)
    assert not c and "the steps do not support the verdict" in c.reason, c
