"""`value` claims of the quantities papers state (claims/quantities.py): support, symmetry, approximation order,
each confirmed and refuted on corpus schemes against values written out independently; integers as strings."""

from __future__ import annotations

import os
import shutil

import pytest

from subcert.claims.audit import run_audit
from subcert.cli import main

from .conftest import LITERATURE

SCHEMES = {"dd4": "dubuc-deslauriers-4point.toml", "chaikin": "chaikin.toml", "cubic": "bspline-binary-order4.toml",
           "dlg": "dyn-levin-gregory-4point-family.toml"}


def _claims(tmp_path, body: str) -> str:
    d = tmp_path / "paper"
    d.mkdir(exist_ok=True)
    head = '[paper]\ntitle = "t"\nsource = "s"\n'
    for sid, f in SCHEMES.items():
        shutil.copy(os.path.join(LITERATURE, f), d / f)
        head += f'[[scheme]]\nid = "{sid}"\nfile = "{f}"\n'
    (d / "claims.toml").write_text(head + body)
    return str(d / "claims.toml")


def _claim(cid, scheme, quantity, expected) -> str:
    return (f'[[claim]]\nid = "{cid}"\nlocation = "l"\nstatement = "s"\nkind = "value"\nscheme = "{scheme}"\n'
            f'quantity = "{quantity}"\nexpected = {expected}\n')


# Independent values: DD4 has the mask (-1, 0, 9, 16, 9, 0, -1)/16 on indices -3..3 (Dubuc 1986), symmetric
# about 0, and reproduces cubics (Deslauriers-Dubuc 1989): order 4. Chaikin's mask (1, 3, 3, 1)/4 on 0..3 is
# symmetric about 3/2 (dual) and reproduces linear polynomials only: order 2. The cubic B-spline
# (1, 4, 6, 4, 1)/8 reproduces linear polynomials only (Conti-Hormann 2011): order 2. The 4-point family has
# the mask (-w, 0, 1/2 + w, 1, 1/2 + w, 0, -w) on -3..3 for w != 0.
CASES = [
    ("dd4", "support", "[-3, 3]", "confirmed"), ("dd4", "support", "[-2, 3]", "refuted"),
    ("chaikin", "support", '["0", "3"]', "confirmed"),
    ("dd4", "symmetry", '"primal"', "confirmed"), ("dd4", "symmetry", '"dual"', "refuted"),
    ("chaikin", "symmetry", '"dual"', "confirmed"), ("chaikin", "symmetry", '"none"', "refuted"),
    ("dd4", "approximation_order", "4", "confirmed"), ("dd4", "approximation_order", '"4"', "confirmed"),
    ("dd4", "approximation_order", "3", "refuted"),
    ("chaikin", "approximation_order", "2", "confirmed"), ("cubic", "approximation_order", "2", "confirmed"),
    ("cubic", "approximation_order", "4", "refuted"),
    ("dlg", "support", "[-3, 3]", "confirmed"), ("dlg", "symmetry", '"primal"', "confirmed"),
    ("dlg", "approximation_order", "2", "confirmed"),
]


def test_new_quantities_both_ways(tmp_path):
    body = "".join(_claim(f"c{i}", s, q, e) for i, (s, q, e, _) in enumerate(CASES))
    rep = run_audit(_claims(tmp_path, body))
    got = [r.verdict.verdict for r in rep.results]
    assert got == [v for *_, v in CASES], [(c, r.verdict.reason) for c, r in zip(CASES, rep.results)]


def test_a_refuted_family_value_has_an_exact_member_witness(tmp_path):
    rep = run_audit(_claims(tmp_path, _claim("x", "dlg", "support", "[-1, 1]")))
    v = rep.results[0].verdict
    assert v.verdict == "refuted" and "(generically)" in v.reason
    assert v.evidence["value"] == [-3, 3] and set(v.evidence["counterexample"]) == {"w"}


@pytest.mark.parametrize("quantity, expected, needle", [
    ("approximation_order", '"4.0"', "must be an integer >= 0 (got '4.0')"),
    ("approximation_order", "true", "must be an integer >= 0 (got true)"),
    ("support", "[3]", "[first, last]"),
    ("support", "[3, -3]", "the support is empty or reversed (3 > -3)"),
    ("symmetry", '"even"', "must be one of primal, dual, none (got 'even')"),
    ("smoothness_order", "2", "approximation_order, symbol (got 'smoothness_order')"),
])
def test_bad_values_exit_2_with_the_allowed_ones(tmp_path, capsys, quantity, expected, needle):
    path = _claims(tmp_path, _claim("x", "dd4", quantity, expected))
    assert main(["audit", path, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err and "Traceback" not in err, err
