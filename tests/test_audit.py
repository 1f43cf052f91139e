"""The audit of the paper: each verdict and the evidence it rests on, pinned; the literature claims file
(true and planted false claims); bad claims files."""

import json
from fractions import Fraction
import os

import pytest

from subcert.claims.audit import run_audit
from subcert.cli import main

from .conftest import HE2025_GROUP, PROOFS

pytestmark = HE2025_GROUP

HE = os.path.join(PROOFS, "he2025", "claims.toml")
LIT = os.path.join(PROOFS, "literature", "claims.toml")

REQUIRED = ["rules-3.1", "lemma-2.3", "lhs-3", "families-3", "symbol-3.1", "factor-3.1", "norm-S1", "norm-S2",
            "norm-S3", "thm-3.1-C0-lower", "thm-3.1-C0-upper", "thm-3.1-C1-lower", "thm-3.1-C1-upper",
            "thm-3.1-C2-lower", "thm-3.1-C2-upper", "thm-3.1-C0", "thm-3.1-C1", "thm-3.1-C2", "thm-3.2-tau",
            "thm-3.2-derivatives", "thm-3.2-degree3", "thm-3.2-a4", "thm-3.2-no-degree4", "example-3.3-C0",
            "example-3.3-C1", "example-3.3-C2", "example-3.3-best", "title-dual-interpolatory",
            "parameters-effective"]


@pytest.fixture(scope="module")
def he(he2025_audit):
    rep = he2025_audit
    return {r.claim.id: r for r in rep.results}, rep


def v(he, cid):
    return he[0][cid].verdict


EXPECTED = {
    "rules-3.1": "confirmed",
    "lhs-3": "confirmed",
    "families-3": "corrected",
    "prescribed-values-3": "refuted",
    "lemma-2.3": "corrected",
    "symbol-3.1": "corrected",
    "factor-3.1": "confirmed",
    "norm-S1": "corrected",
    "norm-S2": "corrected",
    "norm-S3": "undetermined",
    "thm-3.1-C0-lower": "confirmed",
    "thm-3.1-C0-upper": "confirmed",
    "thm-3.1-C1-lower": "corrected",
    "thm-3.1-C1-upper": "corrected",
    "thm-3.1-C2-lower": "corrected",
    "thm-3.1-C2-upper": "corrected",
    "thm-3.1-C0": "confirmed",
    "thm-3.1-C1": "corrected",
    "thm-3.1-C2": "corrected",
    "thm-3.2-tau": "confirmed",
    "thm-3.2-derivatives": "confirmed",
    "thm-3.2-degree3": "confirmed",
    "thm-3.2-a4": "confirmed",
    "thm-3.2-no-degree4": "confirmed",
    "thm-3.2-no-degree4-argument": "refuted",
    "example-3.3-C0": "corrected",
    "example-3.3-C1": "corrected",
    "example-3.3-C2": "corrected",
    "example-3.3-best": "confirmed",
    "example-3.3-best-C2": "confirmed",
    "example-3.3-nearer-smoother": "refuted",
    "title-dual-interpolatory": "confirmed",
    "parameters-effective": "corrected",
}


@pytest.mark.parametrize("cid", sorted(EXPECTED))
def test_verdict(he, cid):
    assert v(he, cid).verdict == EXPECTED[cid], v(he, cid).reason


def test_every_required_id_is_audited(he):
    assert set(REQUIRED) <= set(he[0])


def test_refutations_carry_exact_witnesses(he):
    for cid, r in he[0].items():
        if r.verdict.verdict in ("refuted", "corrected") and r.claim.kind in ("region", "boundary", "example_interval"):
            ev = r.verdict.evidence
            assert "counterexample" in ev and "value" in ev, cid


def test_region_witness_is_inside_the_print_and_fails_exactly(he):
    from fractions import Fraction

    from subcert.analysis import analyze
    from subcert.claims.conditions import parse_conditions

    rep = he[1]
    r = he[0]["thm-3.1-C1"]
    pt = {k: Fraction(x) for k, x in r.verdict.evidence["counterexample"].items()}
    assert pt == {"omega": Fraction(-1), "mu3": Fraction(125, 171)}
    branch = r.claim.fields["any_of"][1]
    conds = [c for t in branch for c in parse_conditions(t, ["omega", "mu3"])]
    assert all(c.holds_at(pt) for c in conds)
    from subcert.scheme import load_scheme

    s = load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml"))
    assert analyze(s.at(pt), max_L=1, max_n=2).norm(2, 1).value() >= 1
    assert rep.counts()["refuted"] >= 1


def test_boundary_corrections_name_the_wrong_digits(he):
    assert "denominator: printed 4622208, correct 4373376" in v(he, "thm-3.1-C1-lower").reason
    assert "denominator: printed 151072, correct 1510272" in v(he, "thm-3.1-C2-upper").reason
    assert "4373376" in v(he, "thm-3.1-C1").correction and "1510272" in v(he, "thm-3.1-C2").correction


def test_norm_typos_are_located(he):
    assert "omega^2: printed 631081440, exact 631081035" in v(he, "norm-S1").reason  # 42072096 vs 42072069
    assert "1: printed 72690, exact 72960" in v(he, "norm-S2").reason  # 4846 vs 4864


def test_symbol_misses_a_denominator_factor(he):
    ev = v(he, "symbol-3.1").evidence
    assert ev["printed_over_actual"] == "475*omega + 1152*mu3 - 400"
    assert ev["printed_a_at_1"] == "6*(475*omega + 1152*mu3 - 400)"


def test_lemma_2_3_witness(he):
    ev = v(he, "lemma-2.3").evidence
    assert ev["counterexample"] == {"scheme": "dd4", "k": 1, "tau": "0"}
    assert ev["value"]["printed_rhs"] == "-2" and ev["value"]["a_k_at_1"] == "0"


def test_effective_parameters_and_invariant(he):
    ev = v(he, "parameters-effective").evidence
    assert ev["effective_parameters"] == 1
    assert ev["invariant"] == "(64*mu3 - 75)/(64*(omega + 2))"


def test_examples_are_rounded_outward(he):
    ev = v(he, "example-3.3-C2").evidence
    assert ev["counterexample"] == {"mu3": "37331/100000", "omega": "3/1000"}
    assert v(he, "example-3.3-C2").correction.startswith("0.37334 < mu3 < 0.37345 ")  # 4 digits would be empty
    assert v(he, "example-3.3-C0").correction.startswith("0.3673 < mu3 < 0.3893 ")
    assert v(he, "example-3.3-C1").correction.startswith("0.3721 < mu3 < 0.3755 ")


def test_no_degree4_argument_is_wrong_but_conclusion_holds(he):
    assert v(he, "thm-3.2-no-degree4").verdict == "confirmed"
    ev = v(he, "thm-3.2-no-degree4-argument").evidence
    assert len(ev["real_solutions_t"]) == 2


def test_literature_claims_file_true_and_planted():
    rep = run_audit(LIT)
    got = {r.claim.id: r.verdict for r in rep.results}
    assert got["dlg-C1-L2"].verdict == "confirmed"
    assert got["dlg-tau"].verdict == "confirmed"
    assert got["dlg-interpolatory"].verdict == "confirmed"
    assert got["planted-C1-L2-too-wide"].verdict == "refuted"
    assert got["planted-C1-L2-too-wide"].evidence["counterexample"] == {"w": "1/5"}
    assert got["planted-C1-L2-too-wide"].evidence["value"] == "36/25"
    assert got["planted-cubic-reproduction"].verdict == "refuted"
    assert got["dd4-C1"].verdict == "confirmed" and got["dd4-C1"].evidence["holder"]["closed_form"] == "2"
    assert got["planted-C2-at-w-1/32"].verdict == "refuted"
    assert got["planted-C2-at-w-1/32"].evidence["holder"]["upper_float"] < 2


def test_regularity_decides_beyond_the_norm_criterion(he):
    """At the criterion's witnesses the Hölder engine says more: the printed C^1 and C^2 regions of
    Theorem 3.1 are false at their witnesses, while the Section 3.3 intervals are true at theirs."""
    for cid, n in (("thm-3.1-C1", 1), ("thm-3.1-C2", 2)):
        h = v(he, cid).evidence["holder_at_counterexample"]
        assert Fraction(h["upper"]) < n and "is false at this point" in v(he, cid).reason
    for cid, n in (("example-3.3-C0", 0), ("example-3.3-C1", 1), ("example-3.3-C2", 2)):
        h = v(he, cid).evidence["holder_at_counterexample"]
        assert Fraction(h["lower"]) > n and "the scheme is C^%d at this point" % n in v(he, cid).reason
    near, far = (v(he, "example-3.3-nearer-smoother").evidence[k]["holder"] for k in ("nearer", "farther"))
    assert Fraction(near["upper"]) < Fraction(far["lower"])
    assert 2 < Fraction(v(he, "example-3.3-best-C2").evidence["holder"]["lower"])


def test_audit_json_output(tmp_path, capsys):
    out = tmp_path / "a.json"
    assert main(["audit", LIT, "--json", str(out), "--quiet"]) == 0
    d = json.loads(out.read_text())
    assert set(d) >= {"paper", "claims"}
    for c in d["claims"]:
        assert {"id", "location", "kind", "statement", "verdict", "reason", "evidence"} <= set(c)


BAD_CLAIMS = {
    "unknown kind": ('[[claim]]\nid = "x"\nlocation = "l"\nstatement = "s"\nkind = "vibes"\n', "unknown claim kind"),
    "missing scheme": ('[[claim]]\nid = "x"\nlocation = "l"\nstatement = "s"\nkind = "value"\nscheme = "nope"\n'
                       'quantity = "tau"\nexpected = "0"\n', "missing scheme 'nope'"),
    "unsafe condition": ('[[claim]]\nid = "x"\nlocation = "l"\nstatement = "s"\nkind = "region"\nscheme = "dlg"\n'
                         'smoothness = 1\nL = 1\ncondition = ["__import__(\'os\').system(\'touch pwned\') < w"]\n',
                         "key 'claim[0].condition[0]'"),
    "duplicate id": ('[[claim]]\nid = "x"\nlocation = "l"\nstatement = "s"\nkind = "value"\nscheme = "dlg"\n'
                     'quantity = "tau"\nexpected = "0"\n[[claim]]\nid = "x"\nlocation = "l"\nstatement = "s"\n'
                     'kind = "value"\nscheme = "dlg"\nquantity = "tau"\nexpected = "0"\n', "used twice"),
    "escaping path": None,
}


@pytest.mark.parametrize("case", [k for k in BAD_CLAIMS if BAD_CLAIMS[k]])
def test_bad_claims_files(case, tmp_path, capsys, monkeypatch):
    body, needle = BAD_CLAIMS[case]
    pdir = tmp_path / "proofs" / "p"
    pdir.mkdir(parents=True)
    import shutil

    shutil.copy(os.path.join(PROOFS, "literature", "dyn-levin-gregory-4point-family.toml"), pdir / "dlg.toml")
    text = '[paper]\ntitle = "t"\nsource = "s"\n[[scheme]]\nid = "dlg"\nfile = "dlg.toml"\n' + body
    (pdir / "claims.toml").write_text(text)
    monkeypatch.chdir(tmp_path)
    code = main(["audit", str(pdir / "claims.toml"), "--quiet"])
    out, err = capsys.readouterr()
    assert code == 2 and needle in err and "Traceback" not in err, err
    assert not (tmp_path / "pwned").exists()


def test_scheme_path_may_not_escape_the_proofs_tree(tmp_path, capsys):
    pdir = tmp_path / "proofs" / "p"
    pdir.mkdir(parents=True)
    (pdir / "claims.toml").write_text('[paper]\ntitle = "t"\nsource = "s"\n[[scheme]]\nid = "a"\n'
                                      'file = "../../../etc/passwd"\n[[claim]]\nid = "x"\nlocation = "l"\n'
                                      'statement = "s"\nkind = "value"\nscheme = "a"\nquantity = "tau"\nexpected = "0"\n')
    assert main(["audit", str(pdir / "claims.toml"), "--quiet"]) == 2
    assert "inside the proofs tree" in capsys.readouterr().err


def test_families_are_repaired_by_the_engine(he):
    r = v(he, "families-3")
    fams = {f["family"]: f for f in r.evidence["families"]}
    assert fams["3"]["verdict"] == "solution"
    assert fams["1"]["correction"] == "omega = -2 (printed 2)"
    assert fams["2"]["correction"] == "omega = -2 (printed 2)"
    assert fams["4"]["correction"] == "add mu1 = (3*omega + 8*mu3 - 3)/16, mu2 = -(25*omega + 72*mu3 - 25)/48"
    for name in ("1", "2", "4"):
        assert "counterexample" in fams[name] and fams[name]["value"] != "0"


def test_prescribed_values_are_a_multiple_of_phi(he):
    r = v(he, "prescribed-values-3")
    assert set(r.evidence["prescribed_over_actual"].values()) == {"(omega + 2)/3"}


def test_lemma_2_4_lhs_prescribes_zeros_at_integers(he):
    assert "x = -2, -1, 1, 2" in v(he, "lhs-3").reason


def _claims_file(tmp_path, body):
    import shutil

    pdir = tmp_path / "proofs" / "p"
    pdir.mkdir(parents=True)
    shutil.copy(os.path.join(PROOFS, "literature", "dyn-levin-gregory-4point-family.toml"), pdir / "dlg.toml")
    path = pdir / "claims.toml"
    path.write_text('[paper]\ntitle = "t"\nsource = "s"\n[[scheme]]\nid = "dlg"\nfile = "dlg.toml"\n' + body)
    return str(path)


@pytest.mark.parametrize("cond", ['["w < 1/4"]', '["1/4 < w", "w < 1/8"]'])
def test_unbounded_or_empty_region_is_undetermined(tmp_path, cond):
    path = _claims_file(tmp_path, '[[claim]]\nid = "r"\nlocation = "l"\nstatement = "s"\nkind = "region"\n'
                        f'scheme = "dlg"\nsmoothness = 1\nL = 2\ncondition = {cond}\n')
    (r,) = run_audit(path).results
    assert r.verdict.verdict == "undetermined" and "unbounded or empty" in r.verdict.reason


def test_norm_value_at_a_point(tmp_path):
    path = _claims_file(tmp_path, '[[claim]]\nid = "good"\nlocation = "l"\nstatement = "s"\nkind = "value"\n'
                        'scheme = "dlg"\nquantity = "norm"\nn = 2\nL = 2\nat = { w = "1/16" }\nexpected = "3/4"\n'
                        '[[claim]]\nid = "bad"\nlocation = "l"\nstatement = "s"\nkind = "value"\n'
                        'scheme = "dlg"\nquantity = "norm"\nn = 2\nL = 2\nat = { w = "1/16" }\nexpected = "0.7"\n')
    got = {r.claim.id: r.verdict for r in run_audit(path).results}
    assert got["good"].verdict == "confirmed"
    assert got["bad"].verdict == "refuted" and got["bad"].evidence["value"] == "3/4"


def test_parameters_effective_entry_reports_at_top_level(he):
    d = he[0]["parameters-effective"].as_dict()
    assert d["effective_parameters"] == 1 and d["invariant"] == "(64*mu3 - 75)/(64*(omega + 2))"


def test_beyond_the_print_larger_L_certifies_more(he):
    """Not printed: the same criterion with L = 2, 3 certifies wider wedges around the printed L = 1 ones."""
    for cid in ("thm-3.1-C0", "thm-3.1-C1", "thm-3.1-C2"):
        ev = v(he, cid).evidence
        (l1,) = ev["certified_t_region"]
        (l3,) = ev["beyond_print"]["3"]
        assert l3["lower"]["float"] < l1["lower"]["float"] < l1["upper"]["float"] < l3["upper"]["float"]
        assert ev["beyond_print"]["3_width_ratio"] > ev["beyond_print"]["2_width_ratio"] > 1


def test_areas_on_the_window_measure_the_print_against_the_certified_region(he):
    """certified ⊆ printed, measured on [−10, 10]²: C^0's print is the exact region (nothing missing); the
    printed C^1 and C^2 sets over-claim a proven positive area and miss a proven positive area."""
    def bounds(cid, key):
        a = v(he, cid).evidence["area_on_window"][key]
        return Fraction(a["lower"]), Fraction(a["upper"])

    assert bounds("thm-3.1-C0", "certified_not_printed") == (0, 0)
    assert bounds("thm-3.1-C0", "printed_not_certified") == (0, 0)
    c0 = bounds("thm-3.1-C0", "certified")
    assert Fraction(1148, 1000) < c0[0] <= c0[1] < Fraction(1149, 1000)
    for cid in ("thm-3.1-C1", "thm-3.1-C2"):
        assert bounds(cid, "printed_not_certified")[0] > 0
        assert bounds(cid, "certified_not_printed")[0] > 0
        lo, hi = bounds(cid, "certified")
        assert 0 < lo <= hi and hi - lo < Fraction(1, 10**9)  # exact in t
    assert bounds("thm-3.1-C2", "printed_not_certified")[0] > 100  # a quarter of the window, wrongly
