"""`subcert smoothness`: the JSON contract, the certificate and figure files, and bad input (exit 2, one line)."""

from __future__ import annotations

import json
import os
from fractions import Fraction as F

import pytest

from subcert.cli import main

from .conftest import LITERATURE, PROOFS

DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
SEED = os.path.join(PROOFS, "he2025", "scheme-normalised.toml")


def test_json_contract_cert_and_plot(tmp_path, capsys):
    cert, plot = tmp_path / "dlg.cert.json", tmp_path / "fig" / "dlg"
    rc = main(["smoothness", DLG, "--smoothness", "1", "--window", "1/20:1/4", "--json",
               "--cert", str(cert), "--plot", str(plot)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert out["smoothness"] == 1 and out["param"] == "w" and out["window"] == ["1/20", "1/4"]
    for key in ("proved", "refuted", "undecided"):
        for iv in out[key]:
            assert set(iv) == {"lower", "upper"} and set(iv["lower"]) == {"exact", "float"}
            assert F(iv["lower"]["exact"]) < F(iv["upper"]["exact"])
    assert out["proved"][0]["lower"]["exact"] == "1/20" and out["refuted"][-1]["upper"]["exact"] == "1/4"
    assert not out["partial"] and out["undecided_length"] <= 1e-4 * 0.2
    c = json.loads(cert.read_text())
    assert c["format"] == "subcert-certificate/1" and c["steps"]
    assert {s["kind"] for s in c["steps"]} == {"holder_interval"}
    assert {s["verdict"] for s in c["steps"]} == {"below", "above"}
    assert os.path.exists(str(plot) + ".pdf") and os.path.exists(str(plot) + ".png")


@pytest.mark.parametrize("argv, text", [
    ([DLG, "--smoothness", "1", "--window", "1/4:1/4"], "is empty"),
    ([DLG, "--smoothness", "2", "--window", "0:1/4"], "needs sigma_2^3"),
    ([DLG, "--smoothness", "1", "--window", "0:1/4", "--at", "x=1"], "not a parameter"),
    ([DLG, "--smoothness", "1", "--window", "0:1/4", "--param", "t"], "not a parameter"),
    ([DLG, "--smoothness", "1", "--window", "1/20:1/4", "--tol", "0"], "must be positive"),
    ([DLG, "--smoothness", "1", "--window", "__import__('os'):1"], "--window"),
    ([SEED, "--smoothness", "1", "--window", "0:1"], "fix all but one"),
    ([SEED, "--smoothness", "1", "--window=-1:0", "--at", "omega=3/1000"], "pole"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, argv, text):
    cert = tmp_path / "x.cert.json"
    assert main(["smoothness", *argv, "--cert", str(cert)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("subcert: error: ") and "\n" not in err and text in err
    assert not cert.exists()
