"""Attacks on the certificate checker, as named regression tests.

Each test is a certificate (or a command line) an adversary wrote against an earlier checker that accepted
false mathematics, ran without bound, or read files it had no business reading. Every test asserts the
exact outcome: exit 2 naming the limit or key for input that is not an admissible certificate, a failing
step (exit 1) for false mathematics; and, where it makes sense, that the genuine certificate next to the
attack is still accepted (a checker that rejects everything fails these tests).
"""

from __future__ import annotations

import copy
import hashlib
import json
import os
from fractions import Fraction as F

import pytest

from subcert.certify import check as C
from subcert.certify import writer as W
from subcert.certify.problem import claim_digest

DD4 = [F(-1, 16), 0, F(9, 16), 1, F(9, 16), 0, F(-1, 16)]
DLG = [[0, -1], [], [F(1, 2), 1], [1], [F(1, 2), 1], [], [0, -1]]


def cert(*steps, verdict="holds"):
    return W.certificate(W.subject("fact", "test", "test statement", verdict), [], copy.deepcopy(list(steps)))


def run_main(capsys, path, *opts):
    code = C.main([*opts, str(path)])
    out, err = capsys.readouterr()
    return code, out, err


def write(tmp_path, obj, name="x.cert.json") -> str:
    p = tmp_path / name
    p.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    return str(p)


def assert_limit(capsys, path, name, key=None):
    code, out, err = run_main(capsys, path)
    assert code == 2 and out == "" and err.count("\n") == 1 and "Traceback" not in err, (code, out, err)
    assert f"exceeds the limit {name} = " in err, err
    if key is not None:
        assert f"key '{key}'" in err, err


# ---- resource bounds -----------------------------------------------------------------------------------------

def test_attack_divides_sigma64_power200_is_refused_by_a_degree_limit(capsys, tmp_path):
    # 347 bytes: the old checker formed sigma_64^200 (degree 12600) by 200 dense products.
    step = {"kind": "divides", "m": 64, "n": 200, "mask": ["1"], "quotient": ["1"]}
    assert_limit(capsys, write(tmp_path, cert(step)), "MAX_DEGREE")
    ok = W.divides_step(DD4, 2, 4)
    assert C.check_certificate(cert(ok)) == []


def test_attack_no_solution_dense_degree_200_is_refused(capsys, tmp_path):
    # 12 KB: a dense one-variable polynomial of degree 200 whose Sturm sequence the old checker computed.
    dense = [[str(i + 1), [i]] for i in range(201)]
    step = {"kind": "no_solution", "quantity": "mask_at_one", "m": 2,
            "family": {"vars": ["w"], "numerators": [dense], "denominator": [["1", [0]]]},
            "value": {"numerator": [["2", [0]]], "denominator": [["1", [0]]]}}
    assert_limit(capsys, write(tmp_path, cert(step)), "MAX_ROOT_DEGREE")


def test_attack_criterion_with_free_signs_is_refused_before_any_sign_test(capsys, tmp_path):
    # 132 KB of cells whose every term is marked free: 2^free sign choices per residue and cell.
    step = W.criterion_interval_step(DLG, 2, 2, 2, F(1, 100), F(1, 10), param="w")
    assert C.check_certificate(cert(step)) == []
    attack = copy.deepcopy(step)
    cells, bps = [], []
    for i in range(2000):
        bps.append(str(F(1, 100) + F(i + 1, 40000)))
    for i in range(2001):
        cells.append({"sample": str(F(1, 100) + F(2 * i + 1, 80000)),
                      "signs": ["?" * len(s) for s in step["cells"][0]["signs"]]})
    attack["breakpoints"], attack["cells"] = bps, cells
    assert_limit(capsys, write(tmp_path, cert(attack)), "MAX_SIGN_CHOICES")
    one_cell = copy.deepcopy(step)
    one_cell["cells"][0]["signs"][0] = "?" * 17
    assert_limit(capsys, write(tmp_path, cert(one_cell)), "MAX_SIGN_CHOICES")


def test_attack_million_digit_integer_is_refused_before_conversion(capsys, tmp_path):
    big = '{"format": "subcert-certificate/1", "x": ' + "9" * 1_000_000 + "}"
    assert_limit(capsys, write(tmp_path, big), "MAX_BYTES")
    five_k = '{"format": "subcert-certificate/1", "x": ' + "9" * 5000 + "}"
    assert_limit(capsys, write(tmp_path, five_k), "MAX_DIGITS")
    step = W.divides_step(DD4, 2, 4)
    step["quotient"][0] = "1/" + "3" * 5000
    assert_limit(capsys, write(tmp_path, cert(step)), "MAX_DIGITS", "steps[0].quotient[0]")


def test_attack_duplicate_keys_are_refused(capsys, tmp_path):
    text = json.dumps(cert(W.divides_step(DD4, 2, 4)))
    dup = text.replace('"verdict": "holds"', '"verdict": "fails", "verdict": "holds"', 1)
    assert dup != text
    code, out, err = run_main(capsys, write(tmp_path, dup))
    assert code == 2 and "key 'verdict': duplicate key" in err and err.count("\n") == 1
    assert run_main(capsys, write(tmp_path, text, "ok.cert.json"))[0] == 0


def test_attack_deep_nesting_and_special_values_are_refused(capsys, tmp_path):
    deep = '{"format": "subcert-certificate/1", "x": ' + "[" * 100 + "]" * 100 + "}"
    assert_limit(capsys, write(tmp_path, deep), "MAX_DEPTH")
    code, _, err = run_main(capsys, write(tmp_path, '{"x": NaN}'))
    assert code == 2 and "NaN is not a number" in err


# ---- inputs are confined to the root --------------------------------------------------------------------------

def inputs_cert(path: str):
    c = cert(W.divides_step(DD4, 2, 4))
    c["inputs"] = [{"path": path, "sha256": "0" * 64}]
    return c


@pytest.mark.parametrize("path, why", [
    ("/etc/hostname", "expected a relative path inside the root"),
    ("../..", "lies outside the root"),
    ("../../etc/hostname", "lies outside the root"),
    ("/dev/zero", "expected a relative path inside the root"),
    ("zero", "lies outside the root"),          # a symbolic link to /dev/zero inside the root
    ("fifo", "is not a regular file"),          # a FIFO inside the root (opening it would block)
    ("sub", "is not a regular file"),           # a folder
    ("outside", "lies outside the root"),       # a symbolic link out of the root
    ("missing.toml", "missing input"),
])
def test_attack_inputs_outside_the_root_or_special_files_are_refused(capsys, tmp_path, path, why):
    root = tmp_path / "root"
    root.mkdir()
    os.symlink("/dev/zero", root / "zero")
    os.symlink(str(tmp_path), root / "outside")
    os.mkfifo(root / "fifo")
    (root / "sub").mkdir()
    p = write(tmp_path, inputs_cert(path))
    code, out, err = run_main(capsys, p, "--root", str(root))
    assert code == 2 and out == "" and why in err and "key 'inputs[0].path'" in err, err


def test_inputs_inside_the_root_are_hashed(capsys, tmp_path):
    root = tmp_path / "root"
    (root / "sub").mkdir(parents=True)
    f = root / "sub" / "scheme.toml"
    f.write_text("arity = 2\n")
    c = cert(W.divides_step(DD4, 2, 4))
    c["inputs"] = [{"path": "sub/scheme.toml", "sha256": W.sha256_file(str(f))}]
    p = write(tmp_path, c)
    assert run_main(capsys, p, "--root", str(root))[0] == 0
    f.write_text("arity = 3\n")
    code, out, _ = run_main(capsys, p, "--root", str(root))
    assert code == 1 and "differs from the recorded one" in out


# ---- Hölder and criterion steps: the theorem's hypotheses are obligations ------------------------------------

def fr(x):
    return str(x if isinstance(x, (int, F)) else F(str(x)))


def holder(claim, bound, bounds, mask, expect="holds"):
    s = {"kind": "holder_claim", "m": 2, "claim": claim, "bound": fr(bound), "bounds": bounds,
         "mask": [fr(c) for c in mask]}
    if expect == "fails":
        s["expect"] = "fails"
    return s


def window_polytope(mask, k, offset, entries, rho, alpha_lower):
    """A polytope_upper step on a 1x1 window (T_e = [entries[e]]) with the single vertex [1]."""
    return {"kind": "polytope_upper", "m": 2, "k": k, "mask": [fr(c) for c in mask], "size": 1, "offset": offset,
            "matrices": [[[fr(x)]] for x in entries], "rho": fr(rho), "vertices": [["1"]], "basis": [0],
            "beta": [["1"]], "coefficients": [[[fr(F(x) / F(rho))]] for x in entries], "alpha_lower": fr(alpha_lower)}


def failing_step(obj):
    failures = C.check_certificate(obj)
    assert failures, "the checker accepted false mathematics"
    return failures[0]


def test_attack_window_of_size_1_dd4_is_c3():
    # d = (-1/2, 2, -1/2) for DD4 (k = 4); a window at offset 2 sees T_0 = [-1/2], T_1 = [0]: "rho = 1/2".
    step = window_polytope(DD4, 4, 2, [F(-1, 2), 0], F(1, 2), F(7, 2))
    why = failing_step(cert(holder("C^n", 3, [step], DD4)))
    assert "not the canonical size 2 and offset 0" in why
    with pytest.raises(ValueError, match="canonical"):
        W.polytope_upper_step(DD4, 2, 4, 1, 2, F(1, 2), [[1]], alpha_lower=F(7, 2))
    good = W.polytope_upper_step(DD4, 2, 4, 2, 0, 2, [[1, 0], [0, 1]], alpha_lower=2)
    assert C.check_certificate(cert(holder("alpha >=", 2, [good], DD4))) == []
    assert failing_step(cert(holder("C^n", 2, [good], DD4)))  # alpha = 2 exactly: C^2 is not proved


def test_attack_window_alpha_at_least_999():
    step = window_polytope(DD4, 4, 3, [0, 0], F(1, 2**1000), 999)
    assert "canonical" in failing_step(cert(holder("alpha >=", 999, [step], DD4)))


def dd6():
    return [F(c, 256) for c in (3, 0, -25, 0, 150, 256, 150, 0, -25, 0, 3)]


def test_attack_window_false_refutation_dd6_alpha_at_least_2_8():
    a = dd6()
    d = W.difference_mask(a, 2, 6)
    j = max(range(len(d)), key=lambda i: abs(d[i]))
    x = F(int(d[j].p), int(d[j].q))
    # a 1x1 window on the largest coefficient: "rho >= |d_j|", hence "alpha <= 5 - log2 |d_j| < 2.8"
    step = {"kind": "spectral_lower", "m": 2, "k": 6, "mask": [fr(c) for c in a], "size": 1, "offset": j,
            "matrices": [[[fr(d[j])]], [[fr(d[j + 1]) if j + 1 < len(d) else "0"]]], "product": [0],
            "bracket": [fr(x - F(1, 1000)), fr(x + F(1, 1000))],
            "rho": fr(abs(x) - F(1, 1000)), "alpha_upper": "11/4"}
    assert abs(x) > 4  # the window the attack needs: 5 - log2(4) = 3 > 2.8 would not refute
    why = failing_step(cert(holder("alpha >=", F(14, 5), [step], a, expect="fails"), verdict="refuted"))
    assert "canonical" in why


def test_attack_negative_mask_is_not_c0():
    a = [F(-1, 2), -1, F(-1, 2)]  # -(1+z)^2/2: a(1) = -2
    step = {"kind": "polytope_upper", "m": 2, "k": 2, "mask": [fr(c) for c in a], "size": 1, "offset": 0,
            "matrices": [[["-1"]], [["0"]]], "rho": "1", "vertices": [["1"]], "basis": [0], "beta": [["1"]],
            "coefficients": [[["-1"]], [["0"]]], "alpha_lower": "1"}
    assert "a(1) = -2, not m = 2" in failing_step(cert(holder("C^n", 0, [step], a)))
    b = [F(1, 2), 1, F(1, 2)]  # (1+z)^2/2: the hat function, alpha = 1 exactly
    good = W.polytope_upper_step(b, 2, 2, 1, 0, 1, [[1]], alpha_lower=1)
    assert C.check_certificate(cert(holder("alpha >=", 1, [good], b))) == []


def test_attack_negated_dlg_family_is_not_c1_by_the_criterion():
    step = W.criterion_interval_step(DLG, 2, 2, 2, F(1, 100), F(1, 10), param="w")
    assert C.check_certificate(cert(step)) == []
    neg = copy.deepcopy(step)
    neg["mask"] = [[fr(-F(c)) for c in p] for p in step["mask"]]
    assert "sum rules fail" in failing_step(cert(neg))


def test_refutations_from_upper_bounds_of_alpha_state_the_stability_assumption():
    s = W.spectral_lower_step(DD4, 2, 4, 2, 0, [0], 2, alpha_upper=2)
    c = cert(holder("alpha >", 2, [s], DD4, expect="fails"), verdict="refuted")
    assert C.check_certificate(c) == []
    assert "stable" in C.STABILITY
    with pytest.raises(C.Refuted, match="assuming the integer shifts of phi are stable"):
        C.check_holder_claim({k: v for k, v in c["steps"][0].items() if k != "expect"}, "steps[0]")


# ---- the subject is bound to the claim: obligations derived from the claim's fields ---------------------------

LIT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "proofs", "literature")


@pytest.fixture(scope="module")
def lit(tmp_path_factory):
    """A root holding a copy of proofs/literature and the audit's certificates of it: (root, {claim: cert})."""
    import glob
    import shutil

    from subcert.cli import main

    root = tmp_path_factory.mktemp("root")
    shutil.copytree(LIT, root / "proofs" / "literature")
    (root / "pyproject.toml").write_text("")
    assert main(["audit", str(root / "proofs" / "literature" / "claims.toml"), "--quiet",
                 "--certificates", str(root / "certs")]) == 0
    certs = {}
    for p in glob.glob(str(root / "certs" / "*.cert.json")):
        c = json.load(open(p))
        certs[c["subject"]["id"]] = c
    return str(root), certs


def verdict_of(root, c):
    failures, _, statement = C.verify(copy.deepcopy(c), root)
    return failures, statement


def test_genuine_audit_certificates_discharge_their_claims(lit):
    root, certs = lit
    for cid, c in certs.items():
        failures, statement = verdict_of(root, c)
        assert failures == [], (cid, failures)
        assert statement.startswith(c["subject"]["verdict"] + ": "), (cid, statement)  # every kind is bound
        assert "not bound yet" not in statement, (cid, statement)


def test_attack_one_trivial_step_confirms_nothing(lit):
    root, certs = lit
    c = copy.deepcopy(certs["dd4-C1"])
    c["steps"] = [W.divides_step(DD4, 2, 4)]  # true, and about the right mask (w = 1/16), but not the claim
    failures, _ = verdict_of(root, c)
    assert failures and "the steps prove 'undetermined'" in failures[0]


def test_attack_a_weaker_statement_does_not_confirm_the_printed_one(lit):
    root, certs = lit
    c = copy.deepcopy(certs["dd4-C1"])
    c["steps"][0]["bound"] = "0"  # C^0 holds too; the claim is C^1
    failures, _ = verdict_of(root, c)
    assert failures and "obligation" in failures[0]


def test_attack_refutation_at_a_point_outside_the_printed_set(lit):
    root, certs = lit
    c = copy.deepcopy(certs["planted-C1-L2-too-wide"])
    assert verdict_of(root, c)[0] == []
    w = F(3, 10)  # the criterion fails there too, but 3/10 is not in the printed 0 < w < 1/4
    (norm,) = c["steps"]
    norm["point"] = {"w": str(w)}
    a = [-w, 0, F(1, 2) + w, 1, F(1, 2) + w, 0, -w]
    norm["value"] = str(C.norm_value(a, 2, 2, 2))
    assert C.check_certificate(c) == []  # every step holds as stated ...
    failures, _ = verdict_of(root, c)
    assert failures and "a point of the printed set" in failures[0]  # ... but refutes nothing printed


def test_attack_refuting_another_value_than_the_printed_one(lit):
    root, certs = lit
    c = copy.deepcopy(certs["dlg-tau"])
    c["subject"]["verdict"] = "refuted"
    c["steps"][0]["value"] = {"numerator": [["1", [0]]], "denominator": [["2", [0]]]}  # tau != 1/2: true
    c["steps"][0]["expect"] = "fails"
    assert C.check_certificate(c) == []
    failures, _ = verdict_of(root, c)
    assert failures and "the steps prove 'confirmed'" in failures[0]  # the checker computes tau itself


def test_attack_region_confirmed_by_a_criterion_on_a_smaller_interval(lit):
    root, certs = lit
    c = copy.deepcopy(certs["dlg-C1-L2"])
    c["steps"] = [W.criterion_interval_step(DLG, 2, 2, 2, F(1, 100), F(1, 10), param="w")]
    assert C.check_certificate(c) == []
    failures, _ = verdict_of(root, c)
    assert failures and "on an interval containing the printed set" in failures[0]


def divides_problem(tmp_path, factor):
    root = tmp_path / "r"
    (root / "p").mkdir(parents=True)
    (root / "p" / "dd4.toml").write_text(
        'name = "dd4"\narity = 2\n[mask]\nfirst = -3\ncoefficients = ["-1/16", 0, "9/16", 1, "9/16", 0, "-1/16"]\n')
    (root / "p" / "claims.toml").write_text(
        f'[[scheme]]\nid = "dd4"\nfile = "dd4.toml"\n[[claim]]\nid = "c"\nkind = "divides"\nscheme = "dd4"\n'
        f'factor = "{factor}"\n')
    files = [str(root / "p" / "claims.toml"), str(root / "p" / "dd4.toml")]
    return str(root), W.inputs(files, root=str(root))


@pytest.mark.parametrize("factor, truth", [("(1+z)^4", "confirmed"), ("(1+z)^5", "refuted"),
                                           ("z^2*(1+z)^2", "confirmed"), ("1 - 4*z + z^2", "confirmed"),
                                           ("1 + 4*z + z^2", "refuted")])
def test_divides_is_decided_by_the_checker_both_ways(tmp_path, factor, truth):
    root, inputs = divides_problem(tmp_path, factor)
    for printed in ("confirmed", "refuted"):
        steps = [W.divides_step(DD4, 2, 4)]
        if printed == "refuted":  # a step that fails as it expects (a(1) is 2, not 3): refutes nothing printed
            steps = [W.value_step("mask_at_one", DD4, 2, shift=-3)]
            steps[0]["value"], steps[0]["expect"] = "3", "fails"
        c = W.certificate(W.subject("audit-claim", "c", "s", printed, claims=os.path.join(root, "p", "claims.toml")),
                          inputs, steps)
        failures, _, statement = C.verify(c, root)
        if printed == truth:
            assert failures == [] and statement.startswith(truth), (factor, printed, failures)
        else:
            assert failures and "obligation" in failures[0], (factor, printed, failures)


def value_claims(tmp_path, claims):
    """A root with the DD4 scheme and a claims file of ``claims`` [(id, quantity, expected TOML)]:
    (root, claims path, inputs)."""
    root = tmp_path / "r"
    (root / "p").mkdir(parents=True)
    (root / "p" / "dd4.toml").write_text(
        'name = "dd4"\narity = 2\n[mask]\nfirst = -3\ncoefficients = ["-1/16", 0, "9/16", 1, "9/16", 0, "-1/16"]\n')
    text = '[[scheme]]\nid = "dd4"\nfile = "dd4.toml"\n'
    for cid, q, exp in claims:
        text += f'[[claim]]\nid = "{cid}"\nkind = "value"\nscheme = "dd4"\nquantity = "{q}"\nexpected = {exp}\n'
    (root / "p" / "claims.toml").write_text(text)
    files = [str(root / "p" / "claims.toml"), str(root / "p" / "dd4.toml")]
    return str(root), files[0], W.inputs(files, root=str(root))


def test_certificate_copied_to_another_true_claim_of_a_checker_computed_kind_is_rejected(tmp_path):
    """Both claims are true and the checker computes both values itself; the certificate of one, with only
    subject.id changed, is rejected because it is bound to the first claim's table."""
    root, claims, inputs = value_claims(tmp_path, [("sig", "sigma_multiplicity", "4"),
                                                   ("sup", "support", "[-3, 3]")])
    steps = [W.divides_step(DD4, 2, 4), W.not_divides_step(DD4, 2, 5)]
    c = W.certificate(W.subject("audit-claim", "sig", "s", "confirmed", claims=claims), inputs, steps)
    failures, statement = verdict_of(root, c)
    assert failures == [] and statement.startswith("confirmed: sigma_multiplicity"), (failures, statement)
    copied = copy.deepcopy(c)
    copied["subject"]["id"] = "sup"
    failures, _ = verdict_of(root, copied)
    assert failures and "subject.claim_sha256 is not the SHA-256 of claim 'sup'" in failures[0], failures
    rebound = W.certificate(W.subject("audit-claim", "sup", "s", "confirmed", claims=claims), inputs, steps)
    assert verdict_of(root, rebound)[0] == []  # bound to the other claim, the other claim's obligation holds
    unbound = copy.deepcopy(c)
    del unbound["subject"]["claim_sha256"]
    failures, _ = verdict_of(root, unbound)
    assert failures and "subject.claim_sha256" in failures[0], failures


def test_claim_binding_covers_every_printed_field(tmp_path):
    """Changing any printed field (re-hashing the file, so the input hashes match) breaks the binding."""
    root, claims, inputs = value_claims(tmp_path, [("sig", "sigma_multiplicity", "4")])
    steps = [W.divides_step(DD4, 2, 4), W.not_divides_step(DD4, 2, 5)]
    c = W.certificate(W.subject("audit-claim", "sig", "s", "confirmed", claims=claims), inputs, steps)
    with open(claims, "a") as fh:
        fh.write('note = "an added field"\n')
    c["inputs"] = W.inputs([claims, os.path.join(root, "p", "dd4.toml")], root=root)
    failures, _ = verdict_of(root, c)
    assert failures and "claim_sha256" in failures[0], failures
    assert claim_digest({"id": "sig", "b": 1, "a": [1, "x"]}) == \
        hashlib.sha256(b'{"a":[1,"x"],"b":1,"id":"sig"}').hexdigest()


# ---- linked steps: a wedge is where the criterion step proved smoothness ------------------------------------------

PENCIL = ('name = "pencil"\narity = 2\nparameters = ["x", "y"]\n'
          'symbol = "-((y-1)/(x+2))*z^(-3) + (1/2 + (y-1)/(x+2))*z^(-1) + 1 + (1/2 + (y-1)/(x+2))*z'
          ' - ((y-1)/(x+2))*z^3"\n')
SQRT5_END = (F(-1, 8), F(1, 8), 5)


def pencil_problem(tmp_path):
    from flint import fmpq

    root = tmp_path / "r"
    (root / "p").mkdir(parents=True)
    (root / "p" / "pencil.toml").write_text(PENCIL)
    (root / "p" / "claims.toml").write_text(
        '[[scheme]]\nid = "p"\nfile = "pencil.toml"\n[[claim]]\nid = "c2"\nkind = "region"\nscheme = "p"\n'
        'smoothness = 1\nL = 2\nany_of = [["x > -2", "y > 1", "y < 1 + (x + 2)*(sqrt(5) - 1)/8"]]\n')
    ctx = W.fmpq_mpoly_ctx.get(("x", "y"), "lex")
    x, y = ctx.gens()
    P, Q = y - 1, x + 2
    nums = [sum((fmpq(F(c).numerator, F(c).denominator) * P**e * Q ** (1 - e) for e, c in enumerate(p)), ctx.constant(0))
            for p in DLG]
    fam2 = W.Family(["x", "y"], nums, Q)
    dlg = W.Family(["w"], [{(e,): c for e, c in enumerate(p)} for p in DLG], 1)
    steps = [W.reparametrisation_step(fam2, dlg, (P, Q)),
             W.criterion_interval_step(DLG, 2, 2, 2, 0, SQRT5_END, param="w"),
             W.wedge_step(["x", "y"], [-2, 1], 1, [0, SQRT5_END])]
    files = [str(root / "p" / "claims.toml"), str(root / "p" / "pencil.toml")]
    return str(root), W.certificate(W.subject("audit-claim", "c2", "s", "confirmed", claims=files[0]),
                                    W.inputs(files, root=str(root)),
                                    steps)


def test_wedges_are_linked_to_the_criterion_and_the_reparametrisation(tmp_path):
    root, c = pencil_problem(tmp_path)
    failures, _, statement = C.verify(copy.deepcopy(c), root)
    assert failures == [] and statement.startswith("confirmed: every printed branch is a wedge")  # now bound


def test_attack_widened_wedge_is_not_covered_by_the_criterion(tmp_path):
    root, c = pencil_problem(tmp_path)
    wide = copy.deepcopy(c)
    wide["steps"][2] = W.wedge_step(["x", "y"], [-2, 1], 1, [0, F(1, 4)])  # a true set identity, but wider
    assert C.check_certificate(wide) == []
    failures, _, _ = C.verify(wide, root)
    assert failures and "step 2 (wedge): its t-interval is not inside" in failures[0]


def test_attack_wedge_at_another_apex_is_not_the_reparametrisation(tmp_path):
    root, c = pencil_problem(tmp_path)
    moved = copy.deepcopy(c)
    moved["steps"][2] = W.wedge_step(["x", "y"], [-2, 0], 1, [0, SQRT5_END])
    assert C.check_certificate(moved) == []
    failures, _, _ = C.verify(moved, root)
    assert failures and "t = (y - y*)/(x - x*)" in failures[0]


def test_a_reduced_family_not_of_the_reparametrisation_is_not_bound(tmp_path):
    root, c = pencil_problem(tmp_path)
    other = copy.deepcopy(c)
    other["steps"][1] = W.criterion_interval_step([[F(1, 2)], [1], [F(1, 2)]], 2, 1, 1, 0, 1, param="w")  # the hat
    assert C.check_certificate(other) == []
    failures, _, _ = C.verify(other, root)
    assert failures and "step 1 (criterion_on_interval): its mask is not the problem's" in failures[0]


def test_attack_flipped_nearer_smoother_by_a_window():
    """The shape of the flipped `example-3.3-nearer-smoother`: alpha(first) >= alpha(second) 'proved' from a 1x1
    window on the first mask. Here first = DD4 (alpha = 2), second = the cubic B-spline (alpha = 3): false."""
    cubic = [F(1, 8), F(1, 2), F(3, 4), F(1, 2), F(1, 8)]
    window = window_polytope(DD4, 4, 2, [F(-1, 2), 0], F(1, 2), F(7, 2))
    upper = W.spectral_lower_step(cubic, 2, 4, 1, 0, [0], 1, alpha_upper=3)
    step = {"kind": "holder_order", "m": 2, "relation": ">=",
            "first": {"mask": [fr(c) for c in DD4], "bounds": [window]},
            "second": {"mask": [fr(c) for c in cubic], "bounds": [upper]}}
    assert "canonical" in failing_step(cert(step))
    genuine = copy.deepcopy(step)  # the canonical bounds refute it: alpha(DD4) <= 2 < 3 <= alpha(cubic)
    genuine["first"]["bounds"] = [W.spectral_lower_step(DD4, 2, 4, 2, 0, [0], 2, alpha_upper=2)]
    genuine["second"]["bounds"] = [W.polytope_upper_step(cubic, 2, 4, 1, 0, 1, [[1]], alpha_lower=3)]
    genuine["expect"] = "fails"
    assert C.check_certificate(cert(genuine, verdict="refuted")) == []
    genuine.pop("expect")
    assert failing_step(cert(genuine))


def test_interpolatory_needs_a_convergence_proof(lit):
    """Lattice values are phi's only for a convergent scheme: the C^0 norm step (Dyn's criterion) at the rank
    point is part of the obligation; without it, or at another member, confirmed is not discharged."""
    root, certs = lit
    c = copy.deepcopy(certs["dlg-interpolatory"])
    failures, statement = verdict_of(root, c)
    assert failures == [] and "(C^0 by Dyn's criterion" in statement, (failures, statement)
    assert [s["kind"] for s in c["steps"]] == ["limit_values", "norm"]
    gone = copy.deepcopy(c)
    gone["steps"] = gone["steps"][:1]
    failures, _ = verdict_of(root, gone)
    assert failures and "no C^0 convergence proof" in failures[0], failures
    moved = copy.deepcopy(c)  # a true norm step, at a member other than the rank point
    moved["steps"][1] = W.norm_step(W.Family(["w"], [{(e,): x for e, x in enumerate(p)} for p in DLG], 1), 2, 1, 1,
                                    "<", 1, point={"w": F(1, 16)})
    assert moved["steps"][1]["point"] != c["steps"][0]["rank_point"]
    assert C.check_certificate(moved) == []
    failures, _ = verdict_of(root, moved)
    assert failures and "no C^0 convergence proof" in failures[0], failures
    higher = copy.deepcopy(c)  # a norm step of C^1 (n = 2) is not the C^0 step asked for
    higher["steps"][1] = W.norm_step(W.Family(["w"], [{(e,): x for e, x in enumerate(p)} for p in DLG], 1), 2, 2, 2,
                                     "<", 1, point={"w": F(1, 16)})
    higher["steps"][0]["rank_point"] = {"w": "1/16"}
    failures, _ = verdict_of(root, higher)
    assert failures and "no C^0 convergence proof" in failures[0], failures


def test_interpolatory_needs_the_printed_kind_of_interpolation(lit):
    root, certs = lit
    c = copy.deepcopy(certs["dlg-interpolatory"])
    assert "the scheme converges" in verdict_of(root, c)[1]
    c["steps"][0].pop("interpolatory")  # phi's lattice values still hold; interpolation is no longer stated
    assert C.check_certificate(c) == []
    failures, _ = verdict_of(root, c)
    assert failures and "no limit_values step proves the scheme primal interpolatory" in failures[0]
