"""Claim kinds a reviewer needs: `divides` at a point, `beyond_L` for one-parameter regions, region claims
with L = "auto". Each verdict is checked both ways (a true and a false claim), and each certificate is
re-checked by `subcert check` (a genuine one accepted, a tampered one rejected)."""

import glob
import hashlib
import json
import os
import tomllib
from fractions import Fraction as F

import pytest

from subcert.certify import assemble, kernel
from subcert.certify import writer as W
from subcert.certify.problem import claim_digest
from subcert.cli import main

DLG_SYMBOL = "-w*z^(-3) + (1/2 + w)*z^(-1) + 1 + (1/2 + w)*z - w*z^3"


def scheme_toml(symbol: str, params=("w",), name="dlg") -> str:
    names = ", ".join(f'"{p}"' for p in params)
    return f'name = "{name}"\narity = 2\nparameters = [{names}]\nsymbol = "{symbol}"\n'


def claims_toml(*claims: str, schemes=(("dlg", "dlg.toml"),)) -> str:
    head = '[paper]\ntitle = "t"\nsource = "s"\n'
    head += "".join(f'[[scheme]]\nid = "{i}"\nfile = "{f}"\n' for i, f in schemes)
    return head + "".join(f'[[claim]]\nlocation = "x"\nstatement = "x"\n{c}' for c in claims)


def make_root(tmp_path, claims: str, files=None):
    root = tmp_path / "root"
    (root / "proofs").mkdir(parents=True)
    (root / "pyproject.toml").write_text("")
    for name, text in (files or {"dlg.toml": scheme_toml(DLG_SYMBOL)}).items():
        (root / "proofs" / name).write_text(text)
    (root / "proofs" / "claims.toml").write_text(claims)
    return root


def audit(capsys, root, *extra):
    out_json = root / "audit.json"
    code = main(["audit", str(root / "proofs" / "claims.toml"), "--quiet", "--json", str(out_json), *extra])
    capsys.readouterr()
    data = json.loads(out_json.read_text())
    rows = data["claims"] if isinstance(data, dict) else data
    return code, {r["id"]: r for r in rows}


def check(capsys, root, *paths):
    code = main(["check", "--root", str(root), "--json", *map(str, paths)])
    out, _ = capsys.readouterr()
    return code, json.loads(out)


def certified(capsys, root):
    """Audit the claims of ``root`` writing certificates and check every one written: (audit rows, {claim id:
    certificate path}, {claim id: the checker's reason}); every certificate written must be accepted."""
    certs = root / "certs"
    _, rows = audit(capsys, root, "--certificates", str(certs))
    paths = {json.load(open(p))["subject"]["id"]: p for p in glob.glob(str(certs / "*.cert.json"))}
    if not paths:
        return rows, paths, {}
    code, res = check(capsys, root, *paths.values())
    assert code == 0 and all(r["ok"] for r in res), res
    return rows, paths, {r["claim"]: r["reason"] for r in res}


def check_object(capsys, tmp_path, root, cert):
    """check's (exit code, rows) for the certificate object ``cert``, written to a file under ``tmp_path``."""
    out = tmp_path / "bad.cert.json"
    out.write_text(json.dumps(cert))
    return check(capsys, root, out)


def with_verdict(path, verdict):
    """The certificate at ``path`` printing ``verdict`` instead of its own."""
    cert = json.load(open(path))
    cert["subject"]["verdict"] = verdict
    return cert


HE_NORMALISED = os.path.join(os.path.dirname(__file__), "..", "proofs", "he2025", "scheme-normalised.toml")


def he_root(tmp_path, *claims):
    """A root whose claims file holds ``claims`` about the he2025 family (scheme id "he")."""
    schemes, files = (("he", "he.toml"),), {"he.toml": open(HE_NORMALISED).read()}
    return make_root(tmp_path, claims_toml(*claims, schemes=schemes), files)


# ---------------------------------------------------------------------------------------- divides at
DIVIDES = (
    'id = "quartic-at-1/16"\nkind = "divides"\nscheme = "dlg"\nfactor = "(1+z)^4"\nat = { w = "1/16" }\n',
    'id = "quartic-at-0"\nkind = "divides"\nscheme = "dlg"\nfactor = "(1+z)^4"\nat = { w = "0" }\n',
    'id = "square-at-0"\nkind = "divides"\nscheme = "dlg"\nfactor = "(1+z)^2"\nat = { w = 0 }\n',
    'id = "quartic-identically"\nkind = "divides"\nscheme = "dlg"\nfactor = "(1+z)^4"\n',
)


def test_divides_at_a_point_both_ways(capsys, tmp_path):
    root = make_root(tmp_path, claims_toml(*DIVIDES))
    code, rows = audit(capsys, root)
    assert rows["quartic-at-1/16"]["verdict"] == "confirmed"
    assert "w = 1/16" in rows["quartic-at-1/16"]["reason"]
    assert rows["quartic-at-0"]["verdict"] == "refuted"
    assert rows["square-at-0"]["verdict"] == "confirmed"
    assert rows["quartic-identically"]["verdict"] == "refuted"  # (1+z)^4 divides only at w = 1/16


def test_divides_at_certificates_check_and_a_copy_to_another_point_fails(capsys, tmp_path):
    root = make_root(tmp_path, claims_toml(*DIVIDES))
    certs = root / "certs"
    audit(capsys, root, "--certificates", str(certs))
    paths = {os.path.basename(p)[: -len(".cert.json")]: p for p in glob.glob(str(certs / "*.cert.json"))}
    good = [p for k, p in paths.items() if "1_16" in k or "square" in k]
    assert len(good) == 2
    code, res = check(capsys, root, *good)
    assert code == 0 and all(r["ok"] for r in res), res
    assert any("w = 1/16" in r["reason"] for r in res)
    cert = json.loads(open([p for p in good if "square" not in p][0]).read())
    cert["subject"]["id"] = "quartic-at-0"  # the w = 1/16 proof presented for the claim at w = 0
    bad = tmp_path / "copied.cert.json"
    bad.write_text(json.dumps(cert))
    code, res = check(capsys, root, bad)
    assert code == 1 and not res[0]["ok"] and "subject.claim_sha256" in res[0]["reason"], res
    cert["subject"]["claim_sha256"] = W.claim_sha256(str(root / "proofs" / "claims.toml"), "quartic-at-0")
    bad.write_text(json.dumps(cert))  # bound to the other claim: then its obligation, a refutation, is derived
    code, res = check(capsys, root, bad)
    assert code == 1 and not res[0]["ok"] and "refuted" in res[0]["reason"], res


def test_divides_at_bad_input_exits_2(capsys, tmp_path):
    root = make_root(tmp_path, claims_toml('id = "c"\nkind = "divides"\nscheme = "dlg"\nfactor = "1+z"\n'
                                           'at = { v = "1" }\n'))
    code = main(["audit", str(root / "proofs" / "claims.toml"), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "claims.toml" in err and "at.v" in err


# ------------------------------------------------------------------------------- beyond_L in one parameter
def region(cid, cond, L, extra=""):
    return (f'id = "{cid}"\nkind = "region"\nscheme = "dlg"\nsmoothness = 1\nL = {L}\n'
            f'condition = ["{cond}"]\n{extra}')


# DLG, C^1: the exact criterion region is (0, (sqrt(5) - 1)/8) ~ (0, 0.1545) at L = 2, (0, 0.1639) at L = 3,
# (0, 0.1723) at L = 4
BEYOND = (region("l3-proves", "0 < w < 4/25", 2, "beyond_L = [3, 4]\n"),
          region("none-proves", "0 < w < 1/4", 2, "beyond_L = [3]\n"),
          region("plain", "0 < w < 4/25", 2),
          region("confirmed-beyond", "0 < w < 1/8", 2, "beyond_L = [3]\n"))


def test_beyond_L_one_parameter_regions_in_evidence_and_reason(capsys, tmp_path):
    root = make_root(tmp_path, claims_toml(*BEYOND))
    _, rows = audit(capsys, root)
    r = rows["l3-proves"]
    assert r["verdict"] == "refuted" and "with L = 3 (beyond_L)" in r["reason"]
    bp = r["evidence"]["beyond_print"]
    assert bp["3_covers_print"] is True and bp["4_covers_print"] is True
    assert 0.163 < bp["3"][0]["upper"]["float"] < 0.164 and 0.172 < bp["4"][0]["upper"]["float"] < 0.173
    r = rows["none-proves"]
    assert r["verdict"] == "refuted" and "nor does the exact criterion region at L = 3" in r["reason"]
    assert r["evidence"]["beyond_print"]["3_covers_print"] is False
    assert rows["plain"]["verdict"] == "refuted" and "beyond_print" not in rows["plain"]["evidence"]
    assert "beyond_L" not in rows["plain"]["reason"]
    r = rows["confirmed-beyond"]
    assert r["verdict"] == "confirmed" and r["evidence"]["beyond_print"]["3_covers_print"] is True


def test_beyond_L_certificates_still_check(capsys, tmp_path):
    root = make_root(tmp_path, claims_toml(*BEYOND))
    certs = root / "certs"
    audit(capsys, root, "--certificates", str(certs))
    paths = sorted(glob.glob(str(certs / "*.cert.json")))
    assert len(paths) == 4
    code, res = check(capsys, root, *paths)
    assert code == 0 and all(r["ok"] for r in res), res


# ----------------------------------------------------------------------------------------- L = "auto"
AUTO = (region("auto-l3", "0 < w < 4/25", '"auto"'),
        region("auto-l2", "0 < w < 1/8", '"auto"'),
        region("auto-none", "0 < w < 4/25", '"auto"', "max_L = 2\n"),
        region("auto-max4", "0 < w < 1/4", '"auto"', "max_L = 4\n"))


def test_L_auto_smallest_L_or_the_verdict_at_max_L(capsys, tmp_path):
    root = make_root(tmp_path, claims_toml(*AUTO))
    _, rows = audit(capsys, root)
    r = rows["auto-l3"]
    assert r["verdict"] == "confirmed" and r["reason"].startswith("with L = 3, the smallest L <= 8")
    assert r["evidence"]["L"] == 3 and r["evidence"]["criterion"] == "||(1/2 S_2)^3||_inf < 1"
    r = rows["auto-l2"]
    assert r["verdict"] == "confirmed" and r["evidence"]["L"] == 2 and "with L = 2," in r["reason"]
    r = rows["auto-none"]
    assert r["verdict"] == "refuted" and r["reason"].startswith("no L up to 2 proves the printed set; with L = 2:")
    assert r["evidence"]["L"] == 2 and "counterexample" in r["evidence"]
    assert r["evidence"]["verdicts_by_L"] == {"1": "refuted", "2": "refuted"}
    assert rows["auto-l3"]["evidence"]["verdicts_by_L"] == {"1": "refuted", "2": "refuted", "3": "confirmed"}
    r = rows["auto-max4"]
    assert r["verdict"] == "refuted" and r["evidence"]["L"] == 4 and "no L up to 4" in r["reason"]


def test_L_auto_certificates_check_and_a_tampered_L_fails(capsys, tmp_path):
    root = make_root(tmp_path, claims_toml(*AUTO))
    certs = root / "certs"
    audit(capsys, root, "--certificates", str(certs))
    paths = {os.path.basename(p)[: -len(".cert.json")]: p for p in glob.glob(str(certs / "*.cert.json"))}
    assert set(paths) == {"auto-l3", "auto-l2", "auto-none", "auto-max4"}
    code, res = check(capsys, root, *paths.values())
    assert code == 0 and all(r["ok"] for r in res), res
    by = {r["claim"]: r for r in res}
    assert "L = 3" in by["auto-l3"]["reason"] and "the verdict at L = 2" in by["auto-none"]["reason"]
    # the L = 3 proof presented for the claim with max_L = 2: no criterion step at L <= 2 covers the print
    cert = json.loads(open(paths["auto-l3"]).read())
    cert["subject"]["id"] = "auto-none"
    bad = tmp_path / "copied.cert.json"
    bad.write_text(json.dumps(cert))
    code, res = check(capsys, root, bad)
    assert code == 1 and not res[0]["ok"] and "subject.claim_sha256" in res[0]["reason"], res
    cert["subject"]["claim_sha256"] = W.claim_sha256(str(root / "proofs" / "claims.toml"), "auto-none")
    bad.write_text(json.dumps(cert))  # bound to the other claim: its obligation is not discharged
    code, res = check(capsys, root, bad)
    assert code == 1 and not res[0]["ok"] and "no criterion step (n = 2, L = 2)" in res[0]["reason"], res


@pytest.mark.parametrize("body, key, needle", [
    ('L = 2\nmax_L = 4\n', "max_L", 'only with L = "auto"'),
    ('L = "auto"\nmax_L = 9\n', "max_L", "1..8"),
    ('L = "automatic"\n', ".L", 'or "auto"'),
    ('L = "auto"\nbeyond_L = [3]\n', "beyond_L", "needs an integer L"),
    ('L = 13\n', ".L", "1..12"),
])
def test_L_auto_schema_errors_exit_2(capsys, tmp_path, body, key, needle):
    c = f'id = "c"\nkind = "region"\nscheme = "dlg"\nsmoothness = 1\n{body}condition = ["0 < w < 1/8"]\n'
    root = make_root(tmp_path, claims_toml(c))
    code = main(["audit", str(root / "proofs" / "claims.toml"), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "claims.toml" in err and key in err and needle in err, err


# ------------------------------------------------------------------ proofs/dfh2005: support, symmetry, order
DFH_DIR = os.path.join(os.path.dirname(__file__), "..", "proofs", "dfh2005")
DFH_NEW = ("dfh-w1/128-support", "dfh-dual", "dfh-w1/128-approximation-order")


def test_dfh2005_value_claims_confirmed_and_their_negations_refuted(capsys, tmp_path):
    import tomllib

    data = tomllib.loads(open(os.path.join(DFH_DIR, "claims.toml")).read())
    found = {c["id"]: c for c in data["claim"] if c["id"] in DFH_NEW}
    assert set(found) == set(DFH_NEW) and all(c.get("location") and c.get("statement") for c in found.values())

    def toml(c, cid, expected):
        at = f'at = {{ w = "{c["at"]["w"]}" }}\n' if "at" in c else ""
        return (f'id = "{cid}"\nkind = "value"\nscheme = "dfh"\nquantity = "{c["quantity"]}"\n{at}'
                f"expected = {expected}\n")

    # (the value in the proofs file, as TOML; a false value, as TOML)
    shown = {"dfh-w1/128-support": ([0, 7], "[0, 7]", "[0, 6]"), "dfh-dual": ("dual", '"dual"', '"primal"'),
             "dfh-w1/128-approximation-order": (4, "4", "3")}
    claims = []
    for cid, c in found.items():
        assert c["expected"] == shown[cid][0]
        claims += [toml(c, cid, shown[cid][1]), toml(c, cid + "-negated", shown[cid][2])]
    files = {"dfh.toml": open(os.path.join(DFH_DIR, "scheme.toml")).read()}
    root = make_root(tmp_path, claims_toml(*claims, schemes=(("dfh", "dfh.toml"),)), files)
    _, rows = audit(capsys, root)
    for cid in DFH_NEW:
        assert rows[cid]["verdict"] == "confirmed", rows[cid]
        assert rows[cid + "-negated"]["verdict"] == "refuted", rows[cid + "-negated"]


def test_L_auto_two_parameters_says_whether_every_L_was_refuted(capsys, tmp_path):
    two = open(os.path.join(os.path.dirname(__file__), "data", "dlg-4point-two-parameter.toml")).read()
    c = 'kind = "region"\nscheme = "dlg"\nsmoothness = 0\nL = "auto"\nmax_L = 2\n'
    root = make_root(tmp_path, claims_toml('id = "small"\n' + c + 'condition = ["0 < w < 1/20", "0 < v < 1/100"]\n',
                                           'id = "big"\n' + c + 'condition = ["0 < w < 1", "0 < v < 1"]\n'),
                     {"dlg.toml": two})
    _, rows = audit(capsys, root)
    r = rows["small"]  # not a pencil: no proof at any L, no witness either
    assert r["verdict"] == "undetermined" and r["reason"].startswith("no L up to 2 gave a proof here (undetermined at L = 1, 2)")
    r = rows["big"]  # an exact witness at each L
    assert r["verdict"] == "refuted" and r["reason"].startswith("no L up to 2 proves the printed set")
    assert r["evidence"]["verdicts_by_L"] == {"1": "refuted", "2": "refuted"} and "counterexample" in r["evidence"]


def test_divides_at_fixing_one_of_two_parameters(capsys, tmp_path):
    two = open(os.path.join(os.path.dirname(__file__), "data", "dlg-4point-two-parameter.toml")).read()
    c = 'kind = "divides"\nscheme = "dlg"\nat = { v = "0" }\n'
    root = make_root(tmp_path, claims_toml('id = "sq"\n' + c + 'factor = "(1+z)^2"\n',
                                           'id = "quartic"\n' + c + 'factor = "(1+z)^4"\n',
                                           'id = "quartic-both"\nkind = "divides"\nscheme = "dlg"\n'
                                           'at = { v = "0", w = "1/16" }\nfactor = "(1+z)^4"\n'),
                     {"dlg.toml": two})
    certs = root / "certs"
    _, rows = audit(capsys, root, "--certificates", str(certs))
    assert rows["sq"]["verdict"] == "confirmed" and "identically in w" in rows["sq"]["reason"]
    assert rows["quartic"]["verdict"] == "refuted" and rows["quartic-both"]["verdict"] == "confirmed"
    paths = sorted(glob.glob(str(certs / "*.cert.json")))
    assert len(paths) == 3  # a refuted divides has a certificate too
    code, res = check(capsys, root, *paths)
    assert code == 0 and all(r["ok"] for r in res), res
    assert any("at v = 0, identically in w" in r["reason"] for r in res)
    assert {r["claim"]: r["verdict"] for r in res} == {"sq": "confirmed", "quartic": "refuted",
                                                       "quartic-both": "confirmed"}


# --------------------------------------------- refuted sigma_multiplicity, support, symmetry: the true value stated
DD4_TOML = 'name = "dd4"\narity = 2\n[mask]\nfirst = -3\ncoefficients = ["-1/16", 0, "9/16", 1, "9/16", 0, "-1/16"]\n'
SKEW_TOML = 'name = "skew"\narity = 2\n[mask]\nfirst = 0\ncoefficients = ["1/4", "3/4", "3/4", "1/4"]\n'
SKEW2_TOML = 'name = "skew2"\narity = 2\nsymbol = "(1 + z)^2*(3 + z)/4"\n'


def value_claim(cid, scheme, q, expected):
    return f'id = "{cid}"\nkind = "value"\nscheme = "{scheme}"\nquantity = "{q}"\nexpected = {expected}\n'


STRUCTURE = (value_claim("sigma-wrong", "dd4", "sigma_multiplicity", 5),
             value_claim("sigma-low", "dd4", "sigma_multiplicity", 3),
             value_claim("support-wrong", "dd4", "support", "[-3, 4]"),
             value_claim("symmetry-wrong", "dd4", "symmetry", '"dual"'),
             value_claim("symmetry-none", "skew2", "symmetry", '"primal"'),
             value_claim("sigma-family", "dlg", "sigma_multiplicity", 4),
             value_claim("support-right", "skew", "support", "[0, 3]"))


def structure_root(tmp_path):
    files = {"dd4.toml": DD4_TOML, "skew.toml": SKEW_TOML, "skew2.toml": SKEW2_TOML, "dlg.toml": scheme_toml(DLG_SYMBOL)}
    return make_root(tmp_path, claims_toml(*STRUCTURE, schemes=(("dd4", "dd4.toml"), ("skew", "skew.toml"),
                                                                ("skew2", "skew2.toml"), ("dlg", "dlg.toml"))), files)


def test_refuted_structural_values_have_certificates_the_checker_decides_itself(capsys, tmp_path):
    """sigma_multiplicity, support and symmetry are computed by the checker from the scheme file: the certificates
    carry no steps, and the checker's own computation is what confirms or refutes. Both ways: the genuine ones are
    accepted; the verdict flipped, or the printed value made true (claim and inputs re-hashed), is rejected."""
    root = structure_root(tmp_path)
    rows, paths, reasons = certified(capsys, root)
    assert {k: r["verdict"] for k, r in rows.items()} == {
        "sigma-wrong": "refuted", "sigma-low": "refuted", "support-wrong": "refuted", "symmetry-wrong": "refuted",
        "symmetry-none": "refuted", "sigma-family": "refuted", "support-right": "confirmed"}
    assert sorted(paths) == sorted(rows)
    assert "sigma_multiplicity identically in the parameters is 4, not the printed 5" in reasons["sigma-wrong"]
    assert "support identically in the parameters is [-3, 3], not the printed [-3, 4]" in reasons["support-wrong"]
    assert "symmetry" in reasons["symmetry-none"] and "is none, not the printed primal" in reasons["symmetry-none"]
    claims = root / "proofs" / "claims.toml"
    text = claims.read_text()
    true = {"sigma-wrong": ("expected = 5", "expected = 4"), "support-wrong": ("expected = [-3, 4]",
                                                                              "expected = [-3, 3]"),
            "symmetry-wrong": ('expected = "dual"', 'expected = "primal"'),
            "symmetry-none": ('expected = "primal"', 'expected = "none"')}
    for cid in ("sigma-wrong", "support-wrong", "symmetry-wrong", "symmetry-none", "sigma-family"):
        cert = json.load(open(paths[cid]))
        assert cert["steps"] == [], cid
        code, res = check_object(capsys, tmp_path, root, with_verdict(paths[cid], "confirmed"))
        assert code == 1 and "not the printed verdict 'confirmed'" in res[0]["reason"], (cid, res)
        if cid not in true:
            continue
        start = text.index(f'id = "{cid}"')
        old, repl = true[cid]
        claims.write_text(text[:start] + text[start:].replace(old, repl, 1))
        made = json.loads(json.dumps(cert))
        table = next(c for c in tomllib.loads(claims.read_text())["claim"] if c["id"] == cid)
        made["subject"]["claim_sha256"] = claim_digest(table)
        for inp in made["inputs"]:
            inp["sha256"] = hashlib.sha256((root / inp["path"]).read_bytes()).hexdigest()
        code, res = check_object(capsys, tmp_path, root, made)
        claims.write_text(text)
        assert code == 1 and "the steps prove 'confirmed'" in res[0]["reason"], (cid, res)


STEPLESS_VALUES = (value_claim("gen-right", "dd4", "generation_degree", 3),
                   value_claim("gen-wrong", "dd4", "generation_degree", 2),
                   value_claim("rules-right", "dd4", "sum_rules", "true"),
                   value_claim("rules-wrong", "dd4", "sum_rules", "false"),
                   value_claim("order-none", "dd4", "approximation_order", 0),
                   value_claim("norm-at", "dlg", "norm", '"3/4"') + 'n = 2\nL = 2\nat = { w = "1/16" }\n',
                   value_claim("norm-at-wrong", "dlg", "norm", '"1/2"') + 'n = 2\nL = 2\nat = { w = "1/16" }\n')


def test_values_the_checker_computes_have_certificates(capsys, tmp_path):
    """generation_degree, sum_rules and a reproduction degree below 0 get certificates without steps (the checker
    computes them from the scheme file), a norm value at a point the member's norm step; every one is accepted,
    and with its verdict flipped rejected."""
    root = make_root(tmp_path, claims_toml(*STEPLESS_VALUES, schemes=(("dd4", "dd4.toml"), ("dlg", "dlg.toml"))),
                     {"dd4.toml": DD4_TOML, "dlg.toml": scheme_toml(DLG_SYMBOL)})
    rows, paths, _ = certified(capsys, root)
    want = {"gen-right": "confirmed", "gen-wrong": "refuted", "rules-right": "confirmed", "rules-wrong": "refuted",
            "order-none": "refuted", "norm-at": "confirmed", "norm-at-wrong": "refuted"}
    assert {k: r["verdict"] for k, r in rows.items()} == want
    assert sorted(paths) == sorted(want)
    for cid, path in paths.items():
        kinds = [st["kind"] for st in json.load(open(path))["steps"]]
        assert kinds == (["norm"] if cid.startswith("norm") else []), (cid, kinds)
        bad = with_verdict(path, "refuted" if want[cid] == "confirmed" else "confirmed")
        code, res = check_object(capsys, tmp_path, root, bad)
        assert code == 1 and "not the printed verdict" in res[0]["reason"], (cid, res)


def test_a_symbol_that_is_no_multiple_of_the_true_one_is_certified(capsys, tmp_path):
    """A printed symbol of another shape (the ratio to the true one depends on z): corrected, with a certificate
    (the witness identity, and the true symbol's a(1) = m as the correction); with its verdict flipped, rejected."""
    claim = value_claim("chaikin-for-dd4", "dd4", "symbol", '"(1 + z)^3 / (4*z)"')
    root = make_root(tmp_path, claims_toml(claim, schemes=(("dd4", "dd4.toml"),)), {"dd4.toml": DD4_TOML})
    rows, paths, reasons = certified(capsys, root)
    assert rows["chaikin-for-dd4"]["verdict"] == "corrected"
    assert reasons["chaikin-for-dd4"].startswith("corrected: the printed symbol differs")
    bad = with_verdict(paths["chaikin-for-dd4"], "confirmed")
    assert [st.get("role") for st in bad["steps"]] == ["witness", "correction"]
    code, res = check_object(capsys, tmp_path, root, bad)
    assert code == 1 and not res[0]["ok"], res


TERN_TOML = 'name = "tern"\narity = 3\nsymbol = "(1 + z + z^2)^2/(3*z^2)"\n'
POINT_SCHEMES = (value_claim("tau-right", "dd4", "tau", '"0"'), value_claim("tau-wrong", "tern", "tau", '"1/2"'),
                 value_claim("d2-wrong", "dd4", "derivative", '"1/8"') + "order = 2\n",
                 value_claim("symbol-sum-rule", "tern", "symbol", '"(1 + z)^2/(2*z)"'),
                 'id = "maxrep-right"\nkind = "max_reproduction"\nscheme = "dd4"\ndegree = 3\n',
                 'id = "maxrep-wrong"\nkind = "max_reproduction"\nscheme = "tern"\ndegree = 0\n')


def test_values_of_schemes_without_parameters_are_certified(capsys, tmp_path):
    """tau and a^(k)(1)/m of a scheme without parameters (value steps, no family), a printed symbol that breaks
    the sum rules without being a scheme file, and max_reproduction of one scheme: every verdict certified and
    accepted (they were rejected or had none); a confirmed one flipped to refuted and back, rejected."""
    root = make_root(tmp_path, claims_toml(*POINT_SCHEMES, schemes=(("dd4", "dd4.toml"), ("tern", "tern.toml"))),
                     {"dd4.toml": DD4_TOML, "tern.toml": TERN_TOML})
    rows, paths, _ = certified(capsys, root)
    want = {"tau-right": "confirmed", "tau-wrong": "corrected", "d2-wrong": "corrected",
            "symbol-sum-rule": "corrected", "maxrep-right": "confirmed", "maxrep-wrong": "refuted"}
    assert {k: r["verdict"] for k, r in rows.items()} == want
    assert sorted(paths) == sorted(want)
    for cid in ("tau-right", "maxrep-right", "maxrep-wrong"):
        bad = with_verdict(paths[cid], "refuted" if want[cid] == "confirmed" else "confirmed")
        code, res = check_object(capsys, tmp_path, root, bad)
        assert code == 1 and not res[0]["ok"], (cid, res)


def test_one_effective_parameter_of_a_pencil_is_certified_with_its_reparametrisation(capsys, tmp_path):
    """count = 1 for the two-parameter pencil family of proofs/he2025: confirmed by a nonzero derivative (at
    least one) and the reparametrisation through t (at most one); without the reparametrisation step the
    checker finds nothing bounding the count from above."""
    claim = 'id = "one"\nkind = "effective_parameters"\nscheme = "he"\ncount = 1\n'
    root = he_root(tmp_path, claim)
    rows, paths, reasons = certified(capsys, root)
    assert rows["one"]["verdict"] == "confirmed"
    assert "a reparametrisation through one combination" in reasons["one"], reasons
    bad = json.load(open(paths["one"]))
    assert [st["kind"] for st in bad["steps"]] == ["effective_parameters", "reparametrisation"]
    bad["steps"].pop()
    code, res = check_object(capsys, tmp_path, root, bad)
    assert code == 1 and "nothing bounds the count from above" in res[0]["reason"], res


FAR = ('id = "far-interval"\nkind = "example_interval"\nscheme = "he"\nat = { omega = "9.003" }\nparam = "mu3"\n'
       'interval = ["0.3672", "0.3893"]\nsmoothness = 0\nL = 1\n',
       'id = "far-smooth"\nkind = "smoothness"\nscheme = "he"\nat = { omega = "9.003" }\n'
       'condition = ["0.3733 < mu3 < 0.3735"]\nsmoothness = 2\nwindow = { mu3 = "0.3725:0.3745" }\n')


def test_a_print_far_from_the_true_region_is_refuted_at_a_point_of_it(capsys, tmp_path):
    """At omega = 9.003 the printed mu3-intervals of Example 3.3 meet no exact criterion interval and no C^2 piece:
    each is refuted by a witness inside the printed interval (an earlier witness lay outside it, and a
    correction to no interval had no certificate); both certificates accepted, flipped to confirmed rejected."""
    root = he_root(tmp_path, *FAR)
    rows, paths, _ = certified(capsys, root)
    assert {k: r["verdict"] for k, r in rows.items()} == {"far-interval": "refuted", "far-smooth": "refuted"}
    (mu,) = [F(rows["far-interval"]["evidence"]["counterexample"]["mu3"])]
    assert F("0.3672") < mu < F("0.3893")
    assert sorted(paths) == ["far-interval", "far-smooth"]
    for path in paths.values():
        code, res = check_object(capsys, tmp_path, root, with_verdict(path, "confirmed"))
        assert code == 1 and not res[0]["ok"], res


CLOSED = ('id = "closed-at-0"\nkind = "region"\nscheme = "dlg"\nsmoothness = 1\nL = 2\n'
          'condition = ["0 <= w", "w < 1/8"]\n',
          'id = "open-at-0"\nkind = "region"\nscheme = "dlg"\nsmoothness = 1\nL = 2\n'
          'condition = ["0 < w", "w < 1/8"]\n',
          'id = "closed-inside"\nkind = "region"\nscheme = "dlg"\nsmoothness = 1\nL = 2\n'
          'condition = ["1/100 <= w", "w <= 1/8"]\n')


def test_a_closed_printed_end_on_the_criterion_regions_end_is_refuted_there(capsys, tmp_path):
    """The DLG C^1 region of the L = 2 criterion is open at w = 0 (the norm is 1 there): printed 0 <= w is refuted
    at w = 0 (it was confirmed), 0 < w confirmed, and closed ends inside the region confirmed; the refutation's
    certificate is accepted, flipped to confirmed rejected."""
    root = make_root(tmp_path, claims_toml(*CLOSED))
    rows, paths, _ = certified(capsys, root)
    assert {k: r["verdict"] for k, r in rows.items()} == {"closed-at-0": "refuted", "open-at-0": "confirmed",
                                                          "closed-inside": "confirmed"}
    assert rows["closed-at-0"]["evidence"]["counterexample"] == {"w": "0"}
    code, res = check_object(capsys, tmp_path, root, with_verdict(paths["closed-at-0"], "confirmed"))
    assert code == 1 and not res[0]["ok"], res


def test_a_printed_symbol_against_another_scheme_breaking_the_sum_rules_is_certified(capsys, tmp_path):
    """DLG at w = 0 against the linear B-spline, printed with a(1) != 2: corrected, and the certificate has no
    a(1) witness about the printed symbol (it is no scheme file: its mask would be bound to nothing, and the
    checker rejected it); accepted."""
    lin = 'name = "lin"\narity = 2\nsymbol = "(1 + z)^2/(2*z)"\n'
    claim = ('id = "lin-at-0"\nkind = "value"\nquantity = "symbol"\nscheme = "dlg"\nat = { w = "0" }\n'
             'against = "lin"\nexpected = "(1 + z)^2/(3*z)"\n')
    root = make_root(tmp_path, claims_toml(claim, schemes=(("dlg", "dlg.toml"), ("lin", "lin.toml"))),
                     {"dlg.toml": scheme_toml(DLG_SYMBOL), "lin.toml": lin})
    rows, paths, _ = certified(capsys, root)
    assert rows["lin-at-0"]["verdict"] == "corrected" and sorted(paths) == ["lin-at-0"]


def test_a_certificate_above_the_checkers_size_limit_is_not_written():
    step = {**W.norm_step([F(1, 2), F(1), F(1, 2)], 2, 1, 1, "<=", 1), "note": "x" * kernel.MAX_BYTES}
    got = assemble._sized(W.certificate(W.subject("fact", "big", "s", "holds"), [], [step]))
    assert not got and "above the checker's limit MAX_BYTES" in got.reason
    small = W.certificate(W.subject("fact", "small", "s", "holds"), [], [{**step, "note": "x"}])
    assert assemble._sized(small) is small
    # a step the checker refuses for a limit (here a norm step whose m^L exceeds MAX_CLASSES): not written either
    over = W.certificate(W.subject("fact", "over", "s", "holds"), [], [{**step, "note": "x", "L": 13}])
    got = assemble._sized(over)
    assert not got and "the checker would refuse it" in got.reason and "exceeds the limit" in got.reason, got
    # nor one with a field the checker refuses (a defect of a kind's steps): a reason, not an internal error
    odd = W.certificate(W.subject("fact", "odd", "s", "holds"), [], [{**step, "note": "x", "m": 1}])
    got = assemble._sized(odd)
    assert not got and "the checker would refuse it" in got.reason and "steps[0].m" in got.reason, got


def test_a_wrong_constant_residue_class_is_corrected_not_a_crash(capsys, tmp_path):
    """A printed residue-class sum written as a constant that is none of the exact ones: corrected with the
    differences (the audit stopped with an internal error: constant classes had no terms to compare)."""
    claim = 'id = "classes"\nkind = "norm_classes"\nscheme = "dlg"\nn = 1\nL = 1\nclasses = [{ constant = "7" }]\n'
    root = make_root(tmp_path, claims_toml(claim))
    _, rows = audit(capsys, root)
    assert rows["classes"]["verdict"] == "corrected" and rows["classes"]["evidence"]["not_matching"] == [0]


def test_a_boundary_at_an_l_whose_region_ends_are_not_quadratic_is_decided(capsys, tmp_path):
    """Theorem 3.1's C^1 upper boundary printed for L = 2, where the exact region's ends in t have degree > 2: the
    printed lines are not on the boundary and no line of degree <= 2 is offered as the correction (the audit
    stopped with an internal error computing such a line); its certificate, if any, is accepted."""
    text = open(os.path.join(os.path.dirname(HE_NORMALISED), "claims.toml")).read()
    start = text.index('kind = "boundary"', text.index('id = "thm-3.1-C1-upper"'))
    block = 'id = "thm-3.1-C1-upper"\n' + text[start:text.index("[[claim]]", start)].replace(
        "L = 1", "L = 2").replace('"family4"', '"he"')
    root = he_root(tmp_path, block)
    rows, _, _ = certified(capsys, root)  # its certificate, if any, accepted
    assert rows["thm-3.1-C1-upper"]["verdict"] in ("refuted", "corrected", "undetermined"), rows


# ---------------------------------------------------------------------------------------- interpolatory, a point scheme
DD4_SYMBOL = "-1/16*z^(-3) + 9/16*z^(-1) + 1 + 9/16*z - 1/16*z^3"  # the 4-point scheme at w = 1/16 (C^1)
CUBIC_SYMBOL = "1/8*z^(-2) + 1/2*z^(-1) + 3/4 + 1/2*z + 1/8*z^2"  # the cubic B-spline: not interpolatory
INTERP = (
    'id = "dd4-primal"\nkind = "interpolatory"\nscheme = "dd4"\nexpected = "primal"\n',
    'id = "dd4-dual"\nkind = "interpolatory"\nscheme = "dd4"\nexpected = "dual"\n',
    'id = "cubic-primal"\nkind = "interpolatory"\nscheme = "cubic"\nexpected = "primal"\n',
)


def test_interpolatory_claims_on_point_schemes_are_decided(capsys, tmp_path):
    """A scheme without parameters is decided, not left undetermined: C^0 comes from Dyn's criterion at some
    L <= 3, then the lattice values of phi decide. The confirmed verdict's certificate checks."""
    files = {"dd4.toml": scheme_toml(DD4_SYMBOL, params=(), name="dd4").replace("parameters = []\n", ""),
             "cubic.toml": scheme_toml(CUBIC_SYMBOL, params=(), name="cubic").replace("parameters = []\n", "")}
    root = make_root(tmp_path, claims_toml(*INTERP, schemes=(("dd4", "dd4.toml"), ("cubic", "cubic.toml"))), files)
    code, rows = audit(capsys, root, "--certificates", str(root / "certs"))
    assert code == 0
    assert {k: r["verdict"] for k, r in rows.items()} == {"dd4-primal": "confirmed", "dd4-dual": "refuted",
                                                        "cubic-primal": "refuted"}
    assert rows["dd4-dual"]["reason"].startswith("the scheme is primal interpolatory: ")
    assert rows["cubic-primal"]["reason"].startswith("the scheme is not interpolatory: ")
    code, out = check(capsys, root, root / "certs" / "dd4-primal.cert.json")
    assert code == 0 and out[0]["ok"] and out[0]["verdict"] == "confirmed", out
