"""The claims-file schema: every field of every kind typed, ranged and cross-referenced before any computation.

Each bad case is a regression of the fuzzing: exit 2, one line naming the file and the key, no verdict, nothing
written. String integers are read as integers; booleans and floats never are. The committed document's field
tables are the schema's."""

import copy
import json
import os
import pathlib
import shutil
import tomllib
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from subcert.claims import schema as S
from subcert.claims.checks import KINDS as CHECK_KINDS
from subcert.claims.io import load_claims
from subcert.atomic import read_input
from subcert.claims.paths import confined, proofs_root
from subcert.cli import main
from subcert.errors import InputError
from subcert.scheme import load_scheme

from .conftest import PROOFS

ROOT = os.path.dirname(PROOFS)
HE = os.path.join(PROOFS, "he2025", "claims.toml")
LIT = os.path.join(PROOFS, "literature", "claims.toml")
HEAD = '[paper]\ntitle = "t"\nsource = "s"\n'
SCHEMES = ('[[scheme]]\nid = "dlg"\nfile = "dlg.toml"\n[[scheme]]\nid = "he"\nfile = "he.toml"\n'
           '[[scheme]]\nid = "dd4"\nfile = "dd4.toml"\n')
DESIGN = ('[[design]]\nid = "d"\narity = 2\ntau = "0"\nT = 1\nparameters = ["w"]\nunknowns = ["b0"]\n'
          'ansatz = "(1+z)^2*(b0 + b0*z)/z^2"\nvalues = { "0" = "1" }\n')


def claim(kind, body, scheme="dlg", cid="x"):
    s = f'scheme = "{scheme}"\n' if scheme else ""
    return f'[[claim]]\nid = "{cid}"\nlocation = "l"\nstatement = "s"\nkind = "{kind}"\n{s}{body}\n'


def folder(tmp_path):
    pdir = tmp_path / "proofs" / "p"
    pdir.mkdir(parents=True, exist_ok=True)
    lit = os.path.join(PROOFS, "literature")
    shutil.copy(os.path.join(lit, "dyn-levin-gregory-4point-family.toml"), pdir / "dlg.toml")
    shutil.copy(os.path.join(lit, "dubuc-deslauriers-4point.toml"), pdir / "dd4.toml")
    shutil.copy(os.path.join(PROOFS, "he2025", "scheme-normalised.toml"), pdir / "he.toml")
    return pdir


def write(tmp_path, body, schemes=SCHEMES, head=HEAD):
    pdir = folder(tmp_path)
    path = pdir / "claims.toml"
    path.write_text(head + schemes + body)
    return str(path)


def audit(path, tmp_path, capsys):
    out = tmp_path / "out.json"
    code = main(["audit", path, "--quiet", "--json", str(out)])
    o, err = capsys.readouterr()
    return code, o, err, out


def assert_refused(path, key, tmp_path, capsys, needle=None):
    code, out, err, js = audit(path, tmp_path, capsys)
    lines = err.strip().splitlines()
    assert code == 2, (code, out, err)
    assert len(lines) == 1 and lines[0].startswith("subcert: error: ") and "claims.toml" in lines[0], err
    assert f"key '{key}'" in lines[0], err
    assert "Traceback" not in err and "internal error" not in err
    for v in ("confirmed", "refuted", "corrected", "undetermined"):
        assert v not in out
    assert not js.exists()
    if needle:
        assert needle in lines[0], err
    return lines[0]


REGION = 'smoothness = 1\nL = 2\ncondition = ["0 < w", "w < 1/8"]\n'
EXAMPLE = ('at = { omega = "0.003" }\nparam = "mu3"\ninterval = ["0.3672", "0.3893"]\nsmoothness = 0\nL = 1\n')

# name -> (claims after the schemes, the key the one-line error names, a phrase of the reason or None)
BAD = {
    "condition is an integer": (claim("region", "smoothness = 1\nL = 2\ncondition = 5"), "claim[0].condition",
                                "non-empty list"),
    "condition item is an integer": (claim("region", "smoothness = 1\nL = 2\ncondition = [5]"),
                                     "claim[0].condition[0]", None),
    "scheme is a table": (claim("value", 'quantity = "tau"\nexpected = "0"', scheme=None) + "scheme = {}\n",
                          "claim[0].scheme", "missing scheme"),
    "witness is not a scheme id": (claim("reproduction_rule", 'factor = "tau - 1"\nwitnesses = ["1"]', scheme=None),
                                   "claim[0].witnesses[0]", "missing scheme '1'"),
    "point_in_regions smoothness empty": (claim("point_in_regions", 'at = { w = "1/16" }\nsmoothness = []\nL = 1'),
                                          "claim[0].smoothness", "non-empty"),
    "effective count true": (claim("effective_parameters", "count = true"), "claim[0].count", "got true"),
    "effective count 1.5": (claim("effective_parameters", "count = 1.5"), "claim[0].count", "got 1.5"),
    "region L 1.5": (claim("region", REGION.replace("L = 2", "L = 1.5")), "claim[0].L",
                     "must be an integer 1..12 (got 1.5)"),
    "region L true": (claim("region", REGION.replace("L = 2", "L = true")), "claim[0].L", "got true"),
    "region L 0": (claim("region", REGION.replace("L = 2", "L = 0")), "claim[0].L", "1..12"),
    "region L -3": (claim("region", REGION.replace("L = 2", "L = -3")), "claim[0].L", "1..12"),
    "region L 13": (claim("region", REGION.replace("L = 2", "L = 13")), "claim[0].L", "1..12"),
    "region smoothness -1": (claim("region", REGION.replace("smoothness = 1", "smoothness = -1")),
                             "claim[0].smoothness", None),
    "region smoothness 99": (claim("region", REGION.replace("smoothness = 1", "smoothness = 99")),
                             "claim[0].smoothness", "0..63"),
    "region smoothness 10^6": (claim("region", REGION.replace("smoothness = 1", "smoothness = 1000000")),
                               "claim[0].smoothness", None),
    "region smoothness beyond the difference schemes": (
        claim("region", REGION.replace("smoothness = 1", "smoothness = 2")), "claim[0].smoothness", "at most 1"),
    "regularity smoothness 1.5": (claim("regularity", 'at = { w = "1/16" }\nsmoothness = 1.5'),
                                  "claim[0].smoothness", None),
    "regularity smoothness true": (claim("regularity", 'at = { w = "1/16" }\nsmoothness = true'),
                                   "claim[0].smoothness", None),
    "regularity smoothness -1": (claim("regularity", 'at = { w = "1/16" }\nsmoothness = -1'),
                                 "claim[0].smoothness", None),
    "regularity smoothness one-and-a-half text": (claim("regularity", 'at = { w = "1/16" }\nsmoothness = "1.5"'),
                                                  "claim[0].smoothness", None),
    "regularity without a claim": (claim("regularity", 'at = { w = "1/16" }'), "claim[0].smoothness",
                                   "exactly one of smoothness, holder_at_least"),
    "regularity with both": (claim("regularity", 'at = { w = "1/16" }\nsmoothness = 1\nholder_at_least = "1"'),
                             "claim[0].holder_at_least", "exactly one"),
    "regularity point leaves a parameter free": (claim("regularity", "at = {}\nsmoothness = 1"), "claim[0].at",
                                                 "unset: w"),
    "interpolatory expected true": (claim("interpolatory", "expected = true"), "claim[0].expected",
                                    "primal, dual, no"),
    "max_reproduction degree -1": (claim("max_reproduction", "degree = -1"), "claim[0].degree", ">= 0"),
    "reversed example interval": (claim("example_interval", EXAMPLE.replace('["0.3672", "0.3893"]',
                                                                            '["0.3893", "0.3672"]'), scheme="he"),
                                  "claim[0].interval", "reversed"),
    "empty example interval": (claim("example_interval", EXAMPLE.replace('"0.3893"]', '"0.3672"]'), scheme="he"),
                               "claim[0].interval", "empty"),
    "example param fixed twice": (claim("example_interval", EXAMPLE.replace('param = "mu3"', 'param = "omega"'),
                                        scheme="he"), "claim[0].param", None),
    "example param not a parameter": (claim("example_interval", EXAMPLE.replace('param = "mu3"', 'param = "mu4"'),
                                            scheme="he"), "claim[0].param", "omega, mu3"),
    "beyond_L zero": (claim("region", REGION + "beyond_L = [0]"), "claim[0].beyond_L[0]", None),
    "beyond_L not above L": (claim("region", REGION + "beyond_L = [2]"), "claim[0].beyond_L[0]", "larger than L"),
    "region window reversed": (claim("region", REGION + 'window = { w = "1:0" }'), "claim[0].window.w", "reversed"),
    "region window unknown name": (claim("region", REGION + 'window = { v = "0:1" }'), "claim[0].window.v", None),
    "region with both condition and any_of": (claim("region", REGION + 'any_of = [["0 < w"]]'), "claim[0].any_of",
                                              "exactly one"),
    "unknown relation name": (DESIGN + claim("prescribed_values", 'design = "d"\nrelations = { omega = "1" }'),
                              "claim[0].relations.omega", "parameters and unknowns: w, b0"),
    "unknown family relation name": (DESIGN + claim("design_families", 'design = "d"\nfamilies = [{ name = "1", '
                                                    'relations = { mu9 = "1" } }]', scheme=None),
                                     "claim[0].families[0].relations.mu9", None),
    "missing design": (claim("lemma24_lhs", 'design = "nope"\nexpected = "1"', scheme=None), "claim[0].design",
                       "missing design"),
    "duplicate design id": (DESIGN + DESIGN + claim("value", 'quantity = "tau"\nexpected = "0"'), "design[1].id",
                            "used twice"),
    "design value off the lattice": (DESIGN.replace('"0" = "1"', '"1/2" = "1"') + claim("value",
                                     'quantity = "tau"\nexpected = "0"'), "design[0].values.1/2", "lattice"),
    "field the kind does not use": (claim("value", 'quantity = "tau"\nexpected = "0"\norder = 2'), "claim[0].order",
                                    "unknown field"),
    "typo of a field": (claim("region", REGION + "smothness = 2"), "claim[0].smothness", "unknown field"),
    "scheme on a kind without one": (claim("reproduction_rule", 'factor = "tau - 1"\nwitnesses = ["dd4"]'),
                                     "claim[0].scheme", "names no scheme"),
    "unknown kind": (claim("vibes", ""), "claim[0].kind", "known: boundary, derivatives"),
    "unknown quantity": (claim("value", 'quantity = "tao"\nexpected = "0"'), "claim[0].quantity",
                         "tau, a_at_1, derivative"),
    "missing field": (claim("region", 'smoothness = 1\ncondition = ["0 < w"]'), "claim[0].L", "missing"),
    "expected degree 1.5": (claim("value", 'quantity = "reproduction_degree"\nexpected = 1.5'), "claim[0].expected",
                            None),
    "expected degree text": (claim("value", 'quantity = "reproduction_degree"\nexpected = "three"'),
                             "claim[0].expected", None),
    "derivative order twice": (claim("derivatives", 'values = [[0, "1"], [0, "1"]]'), "claim[0].values[1][0]",
                               "twice"),
    "derivative not a pair": (claim("derivatives", 'values = [[0, "1", 2]]'), "claim[0].values[0]", None),
    "equation without =": (claim("no_solution", 'equation = "d4 < 1"'), "claim[0].equation", "LHS = RHS"),
    "norm order beyond the difference schemes": (claim("value", 'quantity = "norm"\nn = 3\nL = 1\n'
                                                       'at = { w = "1/32" }\nexpected = "1"'), "claim[0].n",
                                                 "at most 2"),
    "point names an unknown parameter": (claim("point_in_regions", 'at = { v = "1" }\nsmoothness = [0]\nL = 1'),
                                         "claim[0].at.v", None),
    "boundary branch without curve": (claim("boundary", 'branches = [{ where = ["omega < -2"] }]\nsmoothness = 0\n'
                                            'L = 1', scheme="he"), "claim[0].branches[0].curve", "missing"),
    "norm class of no known shape": (claim("norm_classes", 'n = 1\nL = 1\nclasses = [{ weight = 1 }]', scheme="he"),
                                     "claim[0].classes[0]", "terms, constant, illegible"),
    "rules residue beyond the arity": (claim("rules", 'support = [0, 1]\nrules = [{ residue = 2, terms = [[0, 0]] }]'),
                                       "claim[0].rules[0].residue", "0..1"),
    "rules support reversed": (claim("rules", 'support = [1, 0]\nrules = [{ residue = 0, terms = [[0, 0]] }]'),
                               "claim[0].support", "reversed"),
    "condition names an unknown parameter": (claim("region", 'smoothness = 1\nL = 2\ncondition = ["0 < v"]'),
                                             "claim[0].condition[0]", "'v'"),
    "condition calls Python": (claim("region", "smoothness = 1\nL = 2\ncondition = [\"__import__('os') < w\"]"),
                               "claim[0].condition[0]", None),
    "any_of condition is not a relation": (claim("region", 'smoothness = 1\nL = 2\nany_of = [["0 < w"], ["w"]]'),
                                           "claim[0].any_of[1][0]", None),
    "expected names an unknown parameter": (claim("value", 'quantity = "tau"\nexpected = "mu3/2"'),
                                            "claim[0].expected", "'mu3'"),
    "symbol expected unparsable": (claim("value", 'quantity = "symbol"\nexpected = "(1+z"'), "claim[0].expected",
                                   None),
    "boundary curve of no parameter": (claim("boundary", 'branches = [{ curve = "nu = 1" }]\nsmoothness = 0\nL = 1',
                                             scheme="he"), "claim[0].branches[0].curve", "omega, mu3"),
    "boundary curve names an unknown parameter": (claim("boundary", 'branches = [{ curve = "mu3 = nu" }]\n'
                                                        'smoothness = 0\nL = 1', scheme="he"),
                                                  "claim[0].branches[0].curve", "'nu'"),
    "equation names an unknown parameter": (claim("no_solution", 'equation = "d4 = v"'), "claim[0].equation", "'v'"),
    "reproduction factor names a parameter": (claim("reproduction_rule", 'factor = "w - 1"\nwitnesses = ["dd4"]',
                                                    scheme=None), "claim[0].factor", "'w'"),
    "relation value names an unknown": (DESIGN + claim("prescribed_values", 'design = "d"\nrelations = { w = "q" }'),
                                        "claim[0].relations.w", "'q'"),
    "design ansatz names an unknown": (DESIGN.replace("b0 + b0*z", "b0 + b1*z") + claim(
        "value", 'quantity = "tau"\nexpected = "0"'), "design[0].ansatz", "'b1'"),
    "norm class numerator names an unknown": (claim("norm_classes", 'n = 1\nL = 1\nclasses = [{ terms = [[1, "q"]] }]',
                                                    scheme="he"), "claim[0].classes[0].terms[0][1]", "'q'"),
    "unknown field with a newline in its name": (claim("value", 'quantity = "tau"\nexpected = "0"\n"a\\nb" = 1'),
                                                 "claim[0].'a\\nb'", "unknown field"),
    "point name with a newline": (claim("regularity", 'at = { "w\\n" = "1" }\nsmoothness = 1'),
                                  "claim[0].at.'w\\n'", "unknown parameter"),
    "expression with a control character": (claim("value", 'quantity = "tau"\nexpected = "1\\u0007 + w"'),
                                            "claim[0].expected", None),
    "statement missing": ('[[claim]]\nid = "x"\nlocation = "l"\nkind = "divides"\nscheme = "dlg"\nfactor = "1+z"\n',
                          "claim[0].statement", "missing"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_claim_exits_2_with_one_line_naming_the_key(case, tmp_path, capsys):
    body, key, needle = BAD[case]
    assert_refused(write(tmp_path, body), key, tmp_path, capsys, needle)


TAU = claim("value", 'quantity = "tau"\nexpected = "0"')
BAD_FILES = {  # name -> (whole file, key)
    "no paper": (SCHEMES + TAU, "paper"),
    "paper is a string": ('paper = "p"\n' + SCHEMES + TAU, "paper"),
    "paper without a title": ('[paper]\nsource = "s"\n' + SCHEMES + TAU, "paper.title"),
    "unknown top-level table": (HEAD + SCHEMES + TAU + "[[claims]]\nid = 1\n", "claims"),
    "no claim": (HEAD + SCHEMES, "claim"),
    "claim is a string": ('claim = "x"\n' + HEAD + SCHEMES, "claim"),
    "claim entry is not a table": ('claim = [1]\n' + HEAD + SCHEMES, "claim[0]"),
    "scheme is a list of strings": ('scheme = ["dlg"]\n' + HEAD + TAU, "scheme[0]"),
    "scheme without a file": (HEAD + '[[scheme]]\nid = "dlg"\n' + TAU, "scheme[0].file"),
    "scheme id twice": (HEAD + SCHEMES + '[[scheme]]\nid = "dlg"\nfile = "dlg.toml"\n' + TAU, "scheme[3].id"),
    "claim id twice": (HEAD + SCHEMES + TAU + TAU, "claim[1].id"),
    "design is a string": ('design = "d"\n' + HEAD + SCHEMES + TAU, "design"),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_file_shapes_exit_2(case, tmp_path, capsys):
    text, key = BAD_FILES[case]
    assert_refused(write(tmp_path, text, schemes="", head=""), key, tmp_path, capsys)


def test_a_bad_claim_after_good_ones_stops_the_audit_before_any_computation(tmp_path, capsys):
    body = claim("value", 'quantity = "tau"\nexpected = "0"', cid="good") + claim("region", "smoothness = 1\nL = 0\n"
                                                                                   'condition = ["0 < w"]', cid="bad")
    assert_refused(write(tmp_path, body), "claim[1].L", tmp_path, capsys)


def test_unknown_kind_lists_every_kind(tmp_path, capsys):
    line = assert_refused(write(tmp_path, claim("vibes", "")), "claim[0].kind", tmp_path, capsys)
    assert all(k in line for k in S.KINDS)


# ------------------------------------------------------------------------------------ string integers
@pytest.mark.parametrize("expected,verdict", [("3", "refuted"), ("1", "confirmed"), (" 1", "confirmed"),
                                              (1, "confirmed"), (3, "refuted")])
def test_integer_fields_accept_strings_holding_integers(expected, verdict, tmp_path, capsys):
    """The reproduction degree of the 4-point family is 1: "3" is refuted as 3 is, "1" confirmed as 1 is."""
    path = write(tmp_path, claim("value", f'quantity = "reproduction_degree"\nexpected = {json.dumps(expected)}'))
    code, _, err, out = audit(path, tmp_path, capsys)
    assert code == 0, err
    (c,) = json.loads(out.read_text())["claims"]
    assert c["verdict"] == verdict and c["reason"].endswith("(generically)" if verdict == "confirmed" else ", not 3")


def test_string_integers_give_the_verdicts_of_the_integers(tmp_path):
    body = (claim("region", 'smoothness = "1"\nL = "2"\ncondition = ["0 < w", "w < 1/8"]\nbeyond_L = ["3"]', cid="r")
            + claim("point_in_regions", 'at = { w = "1/16" }\nsmoothness = ["0", 1]\nL = "1"', cid="p")
            + claim("regularity", 'at = { w = "1/16" }\nsmoothness = "1"', cid="g"))
    cf = load_claims(write(tmp_path, body), CHECK_KINDS)
    r, p, g = (c.fields for c in cf.claims)
    assert (r["smoothness"], r["L"], r["beyond_L"]) == (1, 2, [3])
    assert (p["smoothness"], p["L"], g["smoothness"]) == ([0, 1], 1, 1)
    assert all(type(x) is int for x in (r["smoothness"], r["L"], *p["smoothness"], g["smoothness"]))


def test_expression_fields_accept_integers(tmp_path):
    cf = load_claims(write(tmp_path, claim("value", 'quantity = "tau"\nexpected = 0')), CHECK_KINDS)
    assert cf.claims[0].fields["expected"] == 0


# ------------------------------------------------------------------------------------------------ paths
def test_a_symlink_out_of_the_proofs_tree_is_refused(tmp_path, capsys):
    pdir = folder(tmp_path)
    outside = tmp_path / "secret.toml"
    outside.write_text('name = "x"\narity = 2\nsymbol = "(1+z)^2/(2*z)"\n')
    os.symlink(outside, pdir / "link.toml")
    path = write(tmp_path, claim("value", 'quantity = "tau"\nexpected = "0"', scheme="s"),
                 schemes='[[scheme]]\nid = "s"\nfile = "link.toml"\n')
    code, _, err, _ = audit(path, tmp_path, capsys)
    assert code == 2 and "key 'scheme[0].file'" in err and "resolves outside" in err and len(err.splitlines()) == 1


def test_a_symlink_to_etc_passwd_is_never_opened(tmp_path, capsys, monkeypatch):
    pdir = folder(tmp_path)
    os.symlink("/etc/passwd", pdir / "passwd.toml")
    opened = []
    real_open = os.open
    monkeypatch.setattr(os, "open", lambda p, *a, **k: (opened.append(str(p)), real_open(p, *a, **k))[1])
    path = write(tmp_path, claim("value", 'quantity = "tau"\nexpected = "0"', scheme="s"),
                 schemes='[[scheme]]\nid = "s"\nfile = "passwd.toml"\n')
    code, _, err, _ = audit(path, tmp_path, capsys)
    assert code == 2 and "resolves outside" in err
    assert opened and not any(p.endswith(("/etc/passwd", "passwd.toml")) for p in opened)


def test_a_symlink_inside_the_tree_is_followed(tmp_path, capsys):
    pdir = folder(tmp_path)
    os.symlink(pdir / "dlg.toml", pdir / "alias.toml")
    path = write(tmp_path, claim("value", 'quantity = "tau"\nexpected = "0"', scheme="s"),
                 schemes='[[scheme]]\nid = "s"\nfile = "alias.toml"\n')
    code, _, err, out = audit(path, tmp_path, capsys)
    assert code == 0, err
    assert json.loads(out.read_text())["claims"][0]["verdict"] == "confirmed"


def test_a_sibling_folder_of_the_proofs_tree_is_reachable_but_not_beyond(tmp_path, capsys):
    folder(tmp_path)
    lit = tmp_path / "proofs" / "lit"
    lit.mkdir()
    shutil.copy(os.path.join(PROOFS, "literature", "dyn-levin-gregory-4point-family.toml"), lit / "dlg.toml")
    body = claim("value", 'quantity = "tau"\nexpected = "0"', scheme="s")
    ok = write(tmp_path, body, schemes='[[scheme]]\nid = "s"\nfile = "../lit/dlg.toml"\n')
    assert load_claims(ok, CHECK_KINDS).claims[0].scheme == "s"
    (tmp_path / "dlg.toml").write_text((lit / "dlg.toml").read_text())
    bad = write(tmp_path, body, schemes='[[scheme]]\nid = "s"\nfile = "../../dlg.toml"\n')
    code, _, err, _ = audit(bad, tmp_path, capsys)
    assert code == 2 and "inside the proofs tree" in err


@pytest.mark.parametrize("name,needle", [("/etc/passwd", "relative path"), ("dlg\x00.toml", "relative path"),
                                         (".", "is a directory")])
def test_unsafe_file_names_are_refused(name, needle, tmp_path, capsys):
    path = write(tmp_path, claim("value", 'quantity = "tau"\nexpected = "0"', scheme="s"),
                 schemes=f'[[scheme]]\nid = "s"\nfile = {json.dumps(name)}\n')
    code, _, err, _ = audit(path, tmp_path, capsys)
    assert code == 2 and needle in err and len(err.splitlines()) == 1, err


def test_a_fifo_is_refused_without_blocking(tmp_path, capsys):
    pdir = folder(tmp_path)
    os.mkfifo(pdir / "fifo.toml")
    path = write(tmp_path, claim("value", 'quantity = "tau"\nexpected = "0"', scheme="s"),
                 schemes='[[scheme]]\nid = "s"\nfile = "fifo.toml"\n')
    code, _, err, _ = audit(path, tmp_path, capsys)
    assert code == 2 and "not a regular file" in err


def test_reading_is_capped(tmp_path):
    f = tmp_path / "big"
    f.write_bytes(b"x" * 101)
    assert read_input(str(f), cap=101) == b"x" * 101
    with pytest.raises(InputError, match="larger than 100 bytes"):
        read_input(str(f), cap=100)
    with pytest.raises(InputError, match="is a directory"):
        read_input(str(tmp_path), cap=100)
    os.mkfifo(tmp_path / "fifo")
    with pytest.raises(InputError, match="not a regular file"):  # and returns at once: no writer is awaited
        read_input(str(tmp_path / "fifo"), cap=100)


def test_the_proofs_tree_is_never_the_file_system_root():
    assert proofs_root("/tmp/claims.toml") == os.path.realpath("/tmp")
    with pytest.raises(InputError, match="outside"):
        confined("../etc/passwd", "/tmp/claims.toml", file=None, key="k")


def test_confined_resolves_real_paths(tmp_path):
    pdir = folder(tmp_path)
    claims = str(pdir / "claims.toml")
    assert confined("dlg.toml", claims, file=None, key="k") == os.path.realpath(pdir / "dlg.toml")
    with pytest.raises(InputError, match="outside"):
        confined("../../x.toml", claims, file=None, key="k")


# ------------------------------------------------------------------------------ shipped files, documents
@pytest.mark.parametrize("path", [HE, LIT])
def test_shipped_claims_files_load_unchanged(path):
    """Every field as written (integers stay integers), every kind known, nothing dropped."""
    with open(path, "rb") as fh:
        raw = tomllib.load(fh)["claim"]
    cf = load_claims(path, CHECK_KINDS)
    assert [c.id for c in cf.claims] == [c["id"] for c in raw]
    for c, r in zip(cf.claims, raw):
        assert c.fields == {k: v for k, v in r.items() if k not in S.GENERAL}


def test_the_checks_registry_is_the_schema():
    assert set(CHECK_KINDS) == set(S.KINDS)
    for k in S.KINDS:
        assert CHECK_KINDS[k] == S.fields_of(k), k


def test_the_document_field_tables_are_the_schema():
    with open(os.path.join(ROOT, "docs", "claims-format.md"), encoding="utf-8") as fh:
        doc = fh.read()
    assert S.updated_doc(doc) == doc, "regenerate: python -m subcert.claims.schema docs/claims-format.md"
    for k in S.KINDS:
        assert f"### `{k}`" in doc
        for f in S.fields_of(k)[0] | S.fields_of(k)[1]:
            assert f"`{f}`" in doc


def test_the_document_check_fails_on_a_stale_document():
    doc = "intro\n" + S.markdown().replace("integer 1..12", "integer 1..99") + "\n"
    assert S.updated_doc(doc) != doc
    with pytest.raises(ValueError):
        S.updated_doc("no markers")


# ------------------------------------------------------------------------------------- property test
@pytest.fixture(scope="module")
def env():
    schemes = {"printed": load_scheme(os.path.join(PROOFS, "he2025", "scheme.toml")),
               "family4": load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml")),
               "dd4": load_scheme(os.path.join(PROOFS, "literature", "dubuc-deslauriers-4point.toml")),
               "dlg": load_scheme(os.path.join(PROOFS, "literature", "dyn-levin-gregory-4point-family.toml"))}
    with open(HE, "rb") as fh:
        he = tomllib.load(fh)
    with open(LIT, "rb") as fh:
        lit = tomllib.load(fh)
    designs = {d["id"]: d for d in he["design"]}
    extra = [  # kinds and quantities the shipped files do not use
        {"id": "n", "location": "l", "statement": "s", "kind": "value", "scheme": "dlg", "quantity": "norm",
         "n": 2, "L": 2, "at": {"w": "1/16"}, "expected": "3/4"},
        {"id": "s", "location": "l", "statement": "s", "kind": "value", "scheme": "dlg", "quantity": "sum_rules",
         "expected": True},
        {"id": "h", "location": "l", "statement": "s", "kind": "regularity", "scheme": "dlg", "at": {"w": "1/16"},
         "holder_at_least": "1"},
        {"id": "w", "location": "l", "statement": "s", "kind": "region", "scheme": "dlg", "smoothness": 1, "L": 2,
         "any_of": [["0 < w", "w < 1/8"]], "window": {"w": "-1:1"}},
    ]
    claims = he["claim"] + lit["claim"] + extra
    assert {c["kind"] for c in claims} == set(S.KINDS)  # every kind is mutated
    assert {c["quantity"] for c in claims if c["kind"] == "value"} >= {"tau", "symbol", "derivative", "norm",
                                                                       "reproduction_degree", "sum_rules"}
    return S.Env("claims.toml", schemes, designs), claims


VALUES = st.one_of(st.integers(-10**7, 10**7), st.floats(allow_nan=True), st.booleans(), st.text(max_size=6),
                   st.sampled_from(["3", "-1", "0", "1/2", "0:1", "1:0", "w", "dlg", "family4", "sec3", "primal"]),
                   st.lists(st.integers(-3, 20), max_size=3), st.dictionaries(st.sampled_from(["w", "mu3", "x"]),
                                                                              st.sampled_from(["1", 2, "a", [1]]),
                                                                              max_size=2),
                   st.none())


def _paths(v, prefix=()):
    """Every (path, value) inside a claim's fields, lists and tables included."""
    yield prefix, v
    if isinstance(v, dict):
        for k, x in v.items():
            yield from _paths(x, prefix + (k,))
    elif isinstance(v, list):
        for i, x in enumerate(v):
            yield from _paths(x, prefix + (i,))


def _set(c, path, value):
    target = c
    for p in path[:-1]:
        target = target[p]
    if value is None:
        del target[path[-1]]
    else:
        target[path[-1]] = value


def _integer_fields_are_ints(spec, value):
    if isinstance(spec, S.Integer):
        assert type(value) is int and (spec.lo is None or value >= spec.lo) and (spec.hi is None or value <= spec.hi)
    elif isinstance(spec, S.ListOf):
        for x in value:
            _integer_fields_are_ints(spec.item, x)
    elif isinstance(spec, S.Pair):
        _integer_fields_are_ints(spec.first, value[0])
        _integer_fields_are_ints(spec.second, value[1])
    elif isinstance(spec, S.Record):
        for k, s in {**spec.required, **spec.optional}.items():
            if k in value:
                _integer_fields_are_ints(s, value[k])


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_mutated_claims_are_refused_or_typed(env, data):
    """Any field of any claim of any kind replaced (or removed): an InputError at a key of that claim, or a claim
    whose every integer field is an int in range -- never another exception."""
    e, claims = env
    i = data.draw(st.integers(0, len(claims) - 1))
    c = copy.deepcopy(claims[i])
    paths = [p for p, _ in _paths(c) if p]
    path = data.draw(st.sampled_from(paths))
    _set(c, path, data.draw(VALUES))
    try:
        fields = S.read_claim(c, i, e)
    except InputError as err:
        assert err.key and err.key.startswith(f"claim[{i}]") and "\n" not in err.message()
        return
    k = S.KINDS[c["kind"]]
    specs = {**k.required, **k.optional}
    if k.variants:
        specs.update(k.variants[fields["quantity"]].required)
        specs.update(k.variants[fields["quantity"]].optional)
    for name, value in fields.items():
        _integer_fields_are_ints(specs[name], value)


def toml_value(v) -> str:
    """A TOML inline value (the tests write mutated claims back to files)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if v != v else ("inf" if v > 0 else "-inf") if v in (float("inf"), float("-inf")) else repr(v)
    if isinstance(v, (int, str)):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return "{ " + ", ".join(f"{json.dumps(k)} = {toml_value(x)}" for k, x in v.items()) + " }"


CHEAP = [  # claims of the literature file and a few more on the 4-point family: each checked in well under a second
    *tomllib.loads(pathlib.Path(LIT).read_text(encoding="utf-8"))["claim"],
    {"id": "n", "location": "l", "statement": "s", "kind": "value", "scheme": "dlg", "quantity": "norm",
     "n": 2, "L": 2, "at": {"w": "1/16"}, "expected": "3/4"},
    {"id": "d", "location": "l", "statement": "s", "kind": "derivatives", "scheme": "dlg",
     "values": [[0, "1"], [1, "0"]]},
    {"id": "p", "location": "l", "statement": "s", "kind": "point_in_regions", "scheme": "dlg",
     "at": {"w": "1/16"}, "smoothness": [0, 1], "L": 1},
    {"id": "f", "location": "l", "statement": "s", "kind": "divides", "scheme": "dlg", "factor": "(1+z)^2"},
    {"id": "e", "location": "l", "statement": "s", "kind": "effective_parameters", "scheme": "dlg", "count": 1},
]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_mutated_designs_are_refused_or_typed(env, data):
    e, _ = env
    d = copy.deepcopy(next(iter(e.designs.values())))
    path = data.draw(st.sampled_from([p for p, _ in _paths(d) if p]))
    _set(d, path, data.draw(VALUES))
    try:
        out = S.read_design(d, 0, e)
    except InputError as err:
        assert err.key and err.key.startswith("design[0]") and "\n" not in err.message()
        return
    assert type(out["arity"]) is int and type(out["T"]) is int and set(out["parameters"]).isdisjoint(out["unknowns"])


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_mutated_claims_exit_2_or_run(data, tmp_path_factory, capsys):
    """Through the command line: exit 0 with one verdict, or exit 2 with one line; never an internal error."""
    tmp = tmp_path_factory.mktemp("m")
    c = copy.deepcopy(data.draw(st.sampled_from(CHEAP)))
    path = data.draw(st.sampled_from([p for p, _ in _paths(c) if p]))
    _set(c, path, data.draw(VALUES))
    body = "[[claim]]\n" + "".join(f"{json.dumps(k)} = {toml_value(v)}\n" for k, v in c.items())
    code, out, err, js = audit(write(tmp, body), tmp, capsys)
    assert "internal error" not in err and "Traceback" not in err
    if code == 0:
        (r,) = json.loads(js.read_text())["claims"]
        assert r["verdict"] in ("confirmed", "refuted", "corrected", "undetermined")
    else:
        assert code == 2 and len(err.strip().splitlines()) == 1 and not js.exists(), (code, err)


@pytest.mark.parametrize("change,key", [({"claim": "{}"}, "figure[0].claim"),
                                        ({"claim": '"nope"'}, "figure[0].claim"),
                                        ({"scheme": '"nope"'}, "figure[0].scheme"),
                                        ({"at": "{}", "curve": '{ w = "0.1:0.05" }'}, "figure[0].curve.w"),
                                        ({"at": "{}", "curve": '{ w = "0.1:" }'}, "figure[0].curve.w"),
                                        ({"steps": "true"}, "figure[0].steps"),
                                        ({"colour": '"red"'}, "figure[0].colour"),
                                        ({"points": "3"}, "figure[0].points"),
                                        ({"at": "{}", "curve": '{ w = "0:1" }', "points": "1"}, "figure[0].points")])
def test_bad_figures_exit_2(change, key, tmp_path, capsys):
    fig = {"id": '"f"', "scheme": '"dlg"', "at": '{ w = "1/16" }', **change}
    body = claim("value", 'quantity = "tau"\nexpected = "0"') + "[[figure]]\n" + "".join(
        f"{k} = {v}\n" for k, v in fig.items())
    assert_refused(write(tmp_path, body), key, tmp_path, capsys)


def test_a_good_figure_curve_loads(tmp_path):
    body = claim("value", 'quantity = "tau"\nexpected = "0"') + '[[figure]]\nid = "f"\nscheme = "dlg"\n' \
        'curve = { w = "0:1/8" }\npoints = "3"\nsteps = "2"\n'
    (f,) = load_claims(write(tmp_path, body), CHECK_KINDS).figures
    assert f["curve"]["lo"] == 0 and f["curve"]["hi"] == Fraction(1, 8) and f["curve"]["points"] == 3
    assert f["steps"] == 2 and type(f["steps"]) is int
