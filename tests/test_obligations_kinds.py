"""The obligations of obligations_kinds.DERIVE: genuine audit certificates are accepted with their verdict, and
mutations are rejected (the printed value changed in the claims file, the certificate copied to another claim,
witness or proof steps deleted, the verdict word flipped).

The he2025 certificates come from the shared session audit of proofs/he2025 (conftest), bound to the repository;
the dfh2005 ones from one audit per module on a copy of proofs/dfh2005 (only the claims of the kinds bound here);
each mutation re-checks one certificate with the standard-library checker.
"""

from __future__ import annotations

import copy
import glob
import hashlib
import json
import os
import shutil
import tomllib
from fractions import Fraction

import pytest

from subcert.certify import check as C
from subcert.certify import writer as W
from subcert.certify.obligations import convergence_proof
from subcert.certify.problem import Scheme
from subcert.cli import main

from .conftest import PROOFS, ROOT, checked

HE = ["rules-3.1", "lemma-2.3", "norm-S2", "norm-S3", "lhs-3", "families-3", "prescribed-values-3",
      "thm-3.2-derivatives", "thm-3.2-no-degree4", "thm-3.2-no-degree4-argument", "example-3.3-best",
      "parameters-effective", "thm-3.1-C0", "thm-3.1-C1", "thm-3.1-C0-lower", "thm-3.1-C1-lower",
      "thm-3.2-degree3", "symbol-3.1"]
DFH = ["dfh-w0-chaikin", "dfh-w1/128-mask", "dfh-w1/128-fourth-order", "dfh-w1/128-sigma5", "dfh-w1/128-support",
       "dfh-dual", "dfh-w1/128-approximation-order", "dfh-sigma3"]

# claim id -> (text in the claim's table, its replacement): each makes the printed claim's truth differ from
# the certificate's verdict, so the genuine certificate must then be rejected (the others: a changed false print,
# or an undetermined one, stays what it was)
CHANGE = {
    "rules-3.1": ("support = [-13, 14]", "support = [-13, 15]"),
    "lemma-2.3": ('factor = "tau - 1"', 'factor = "tau - l"'),
    "norm-S2": ("n = 2", "n = 1"),
    "lhs-3": ("150*z^24", "151*z^24"),
    "families-3": ("mu3 = \"75/64\"", "mu3 = \"75/63\""),
    "thm-3.2-derivatives": ('[1, "1/2"]', '[1, "1/3"]'),
    "thm-3.2-no-degree4": ("degree = 3", "degree = 2"),
    "thm-3.2-no-degree4-argument": ('equation = "d4 = -15/16"', 'equation = "d4 = -15/17"'),
    "example-3.3-best": ('omega = "0.003"', 'omega = "0.004"'),
    "parameters-effective": ("count = 2", "count = 1"),
    "thm-3.1-C0": ("954048 - 48*sqrt(28263841)", "954049 - 48*sqrt(28263841)"),
    "thm-3.1-C1": ("smoothness = 1", "smoothness = 0"),
    "thm-3.1-C0-lower": ("954048 - 48*sqrt(28263841)", "954049 - 48*sqrt(28263841)"),
    "thm-3.1-C1-lower": ("smoothness = 1", "smoothness = 0"),
    "thm-3.2-degree3": ("expected = 3", "expected = 2"),
    "dfh-w0-chaikin": ('expected = "(1 + z)^3/4"', 'expected = "(1 + z)^3/3"'),
    "dfh-w1/128-mask": ("105*z^3", "104*z^3"),
    "dfh-w1/128-fourth-order": ("expected = 3", "expected = 2"),
    "dfh-w1/128-sigma5": ("expected = 5", "expected = 4"),
    "dfh-w1/128-support": ("expected = [0, 7]", "expected = [0, 8]"),
    "dfh-dual": ('expected = "dual"', 'expected = "primal"'),
    "dfh-w1/128-approximation-order": ("expected = 4", "expected = 5"),
    "dfh-sigma3": ('factor = "(1 + z)^3"', 'factor = "(1 + z)^4"'),
}
# the step kind an obligation rests on (deleting those steps must be rejected); the checker computes the others
KEY_STEPS = {"norm-S2": "class_sum", "norm-S3": "class_sum",
             "families-3": "design_solution", "prescribed-values-3": "limit_values",
             "thm-3.2-no-degree4": "nowhere_divides", "thm-3.2-no-degree4-argument": "no_solution",
             "example-3.3-best": "norm", "parameters-effective": "effective_parameters", "thm-3.1-C0": "wedge",
             "thm-3.1-C1": "norm", "thm-3.1-C0-lower": "boundary_line", "thm-3.1-C1-lower": "boundary_line"}


# refutations the checker computes from the claims and scheme files itself: a witness step there only restates it
RECOMPUTED = ("lemma-2.3", "prescribed-values-3", "symbol-3.1")


@pytest.fixture(scope="module")
def certs(he2025_audit, he2025_certificates, tmp_path_factory):
    """({claim id: root}, {claim id: certificate}) for the claims above: the he2025 ones the producers made of the
    shared session audit of proofs/he2025 (conftest, made once per process), bound to the repository; the dfh2005
    ones audited on a copy of the proofs."""
    roots, out = {}, {}
    for r in he2025_audit.results:
        if r.claim.id in HE:
            c = he2025_certificates[r.claim.id]  # assemble.claim_certificate(r, he2025_audit, HE2025_CLAIMS)
            if c:  # a NoCertificate is falsy: test_every_claim_has_a_certificate then fails
                out[r.claim.id] = json.loads(W.dumps(c))  # the bytes `audit --certificates` writes
                roots[r.claim.id] = ROOT
    root = tmp_path_factory.mktemp("bound")
    for paper in ("dfh2005", "literature"):
        shutil.copytree(os.path.join(PROOFS, paper), root / "proofs" / paper)
    (root / "pyproject.toml").write_text("")
    assert main(["audit", str(root / "proofs" / "dfh2005" / "claims.toml"), "--quiet", "--only", ",".join(DFH),
                 "--certificates", str(root / "certs" / "dfh2005")]) == 0
    for p in glob.glob(str(root / "certs" / "*" / "*.cert.json")):
        c = json.load(open(p))
        out[c["subject"]["id"]] = c
        roots[c["subject"]["id"]] = str(root)
    return roots, out


def verify(root, c):
    return C.verify(copy.deepcopy(c), root)


def test_every_claim_has_a_certificate(certs):
    _, cs = certs
    assert sorted(cs) == sorted(HE + DFH)


@pytest.mark.parametrize("cid", HE + DFH)
def test_genuine_certificate_is_accepted_with_its_verdict(certs, cid):
    roots, cs = certs
    root = roots[cid]
    failures, label, statement, _ = checked(cs[cid], root)  # = verify(root, cs[cid]), once per process (conftest)
    assert failures == [] and label == cid, failures
    assert statement.startswith(cs[cid]["subject"]["verdict"] + ": "), statement
    assert "not bound yet" not in statement  # (a partial statement says what it leaves open, e.g. "not bound")


@pytest.mark.parametrize("cid", HE + DFH)
def test_flipped_verdict_is_rejected(certs, cid):
    roots, cs = certs
    root = roots[cid]
    was = cs[cid]["subject"]["verdict"]
    for v in ("confirmed", "refuted", "corrected", "undetermined"):
        if v != was and (was, v) != ("corrected", "refuted"):  # a corrected one's refutation still refutes
            c = copy.deepcopy(cs[cid])
            c["subject"]["verdict"] = v
            assert verify(root, c)[0], (cid, v)


@pytest.mark.parametrize("cid", HE + DFH)
def test_certificate_copied_to_another_claim_is_rejected(certs, cid):
    roots, cs = certs
    root = roots[cid]
    others = [o for o in (HE if cid in HE else DFH) if o != cid]
    for other in others:
        c = copy.deepcopy(cs[cid])
        c["subject"]["id"] = other
        try:
            failures, _, statement = verify(root, c)
        except C.Malformed:
            continue  # also a rejection (exit 2)
        # rejected always, also where the checker decides the other claim itself: bound to its own claim's table
        assert failures and "subject.claim_sha256" in failures[0], (cid, other, failures)


@pytest.mark.parametrize("cid", HE + DFH)
def test_changed_printed_claim_is_rejected(certs, cid, tmp_path):
    roots, cs = certs
    if cid not in CHANGE:
        pytest.skip("no change of this print flips its truth")
    new = tmp_path / "root"
    c = copy.deepcopy(cs[cid])
    for folder in sorted({os.path.dirname(i["path"]) for i in c["inputs"]}):  # the claims' and schemes' folders
        shutil.copytree(os.path.join(roots[cid], folder), new / folder, dirs_exist_ok=True)
    assert verify(str(new), c)[0] == [], cid  # the copy binds the genuine certificate: a rejection below is the change's
    path = [i["path"] for i in c["inputs"] if i["path"].endswith("claims.toml")][0]
    text = open(new / path).read()
    start = text.index(f'id = "{cid}"')
    end = text.find("\n[[", start)
    end = len(text) if end < 0 else end
    old, repl = CHANGE[cid]
    assert old in text[start:end], (cid, old)
    text = text[:start] + text[start:end].replace(old, repl, 1) + text[end:]
    (new / path).write_text(text)
    for inp in c["inputs"]:  # re-hashed, so only the printed claim differs
        inp["sha256"] = hashlib.sha256(open(new / inp["path"], "rb").read()).hexdigest()
    assert verify(str(new), c)[0], cid


@pytest.mark.parametrize("cid", HE + DFH)
def test_deleted_witness_or_key_steps_are_rejected(certs, cid):
    roots, cs = certs
    root = roots[cid]
    c0 = cs[cid]
    drops = []
    if any(s.get("role") == "witness" or s.get("expect") == "fails" for s in c0["steps"]):
        drops.append(lambda s: s.get("role") == "witness" or s.get("expect") == "fails")
    if cid in KEY_STEPS:
        drops.append(lambda s: s.get("kind") == KEY_STEPS[cid])
    if not drops:
        pytest.skip("the checker computes this quantity itself from the scheme file: no step to delete")
    for j, drop in enumerate(drops):
        c = copy.deepcopy(c0)
        c["steps"] = [s for s in c["steps"] if not drop(s)]
        got = verify(root, c)
        if cid in RECOMPUTED and j == 0:  # the witness restated what the checker computes from the problem itself
            assert not got[0] and got[2] == verify(root, c0)[2], (cid, got)
        else:
            assert got[0], cid


def test_two_parameter_correction_without_its_witness_does_not_confirm(certs):
    """thm-3.1-C1 with the witness steps deleted and the verdict 'confirmed': the correction's wedges are not the
    printed branches, so nothing confirms the printed region."""
    roots, cs = certs
    root = roots["thm-3.1-C1"]
    c = copy.deepcopy(cs["thm-3.1-C1"])
    c["steps"] = [s for s in c["steps"] if s.get("role") != "witness"]
    c["subject"]["verdict"] = "confirmed"
    failures = verify(root, c)[0]
    assert failures and "no wedge step is the printed branch" in failures[0]


def test_undetermined_is_accepted_only_as_undetermined(certs):
    roots, cs = certs
    root = roots["norm-S3"]
    c = cs["norm-S3"]
    assert c["subject"]["verdict"] == "undetermined"
    assert verify(root, c)[2].startswith("undetermined: ")
    flipped = copy.deepcopy(c)
    flipped["subject"]["verdict"] = "confirmed"
    assert "the steps prove 'undetermined'" in verify(root, flipped)[0][0]


@pytest.mark.parametrize("mask, m, proved", [(["1/2", 1, "1/2"], 2, True),      # a(1) = 2: the hat function
                                             (["1/4", "1/2", "1/4"], 2, False)])  # a(1) = 1: not normalised
def test_convergence_proof_needs_a_of_1_equal_m(mask, m, proved):
    """Dyn's criterion needs a(1) = m besides sigma_m | a and the norm: the checker reads a(1) from the scheme file,
    so a holding norm step (n = 1, < 1) of an unnormalised mask is no convergence proof."""
    S = Scheme(tomllib.loads(f'name = "s"\narity = {m}\n[mask]\nfirst = 0\ncoefficients = {json.dumps(mask)}\n'), "s")
    norm = W.norm_step([Fraction(c) for c in mask], m, 1, 1, "<", 1)  # holds for both masks
    assert C.check_certificate(json.loads(W.dumps(W.certificate(W.subject("fact", "f", "s", "holds"), [], [norm])))) \
        == []
    lv = {"kind": "limit_values"}
    got = convergence_proof(S, None, [lv, norm], lv)
    assert (got is not None) == proved and (not got or got[:2] == (1, 1)), got
    assert convergence_proof(S, None, [lv, {**norm, "n": 2}], lv) is None  # a C^1 step is not the C^0 one asked
