"""Claim kinds a reviewer needs: `divides` at a point, `beyond_L` for one-parameter regions, region claims
with L = "auto". Each verdict is checked both ways (a true and a false claim), and each certificate is
re-checked by `subcert check` (a genuine one accepted, a tampered one rejected)."""

import glob
import json
import os

import pytest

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
    assert code == 1 and not res[0]["ok"] and "refuted" in res[0]["reason"], res


def test_divides_at_bad_input_exits_2(capsys, tmp_path):
    root = make_root(tmp_path, claims_toml('id = "c"\nkind = "divides"\nscheme = "dlg"\nfactor = "1+z"\n'
                                           'at = { v = "1" }\n'))
    code = main(["audit", str(root / "proofs" / "claims.toml"), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "claims.toml" in err and "at.v" in err
