"""`subcert regularity`: the JSON contract, literature values, the paper's family, bad input."""

import json
import os

import pytest

from subcert.cli import main

from .conftest import LITERATURE, PROOFS

DD6 = os.path.join(LITERATURE, "dubuc-deslauriers-6point.toml")
DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
HE = os.path.join(PROOFS, "he2025", "scheme-normalised.toml")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_contract_on_dubuc_deslauriers_6point(capsys):
    code, out, _ = run(capsys, "regularity", DD6, "--json")
    d = json.loads(out)
    assert code == 0 and {"holder", "smoothness_proved", "smoothness_refuted", "method", "product"} <= set(d)
    assert d["holder"]["closed_form"] == "log_2(64/9)" and d["method"] == "exact"
    assert d["holder"]["lower"]["float"] <= 2.830075 <= d["holder"]["upper"]["float"]
    assert d["holder"]["upper"]["float"] - d["holder"]["lower"]["float"] <= 1e-6
    assert d["smoothness_proved"] == 2 and d["smoothness_refuted"] == 3


def test_the_papers_point_of_section_3_3_is_c2_not_c3(capsys):
    code, out, _ = run(capsys, "regularity", HE, "--at", "omega=3/1000", "--at", "mu3=0.3734", "--json")
    d = json.loads(out)
    assert code == 0 and d["smoothness_proved"] == 2 and d["smoothness_refuted"] == 3
    assert 2.2062 < d["holder"]["lower"]["float"] <= d["holder"]["upper"]["float"] < 2.2063


def test_curve_refines_towards_the_best_grid_point(capsys, tmp_path):
    code, out, _ = run(capsys, "regularity", DLG, "--curve", "w=0:1/8", "--points", "5", "--refine", "1", "--json",
                       "--plot", str(tmp_path / "curve"))
    d = json.loads(out)
    assert code == 0 and d["param"] == "w" and d["final_grid_step"] == "1/64"
    assert d["best"]["value"] == "1/16" and d["best"]["certified_best_of_grid"]  # Dubuc-Deslauriers: alpha = 2
    assert "Nothing is claimed between grid points" in d["best"]["statement"]
    assert (tmp_path / "curve.pdf").exists() and (tmp_path / "curve.png").exists()


def test_not_convergent_mask_says_so(capsys, tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('name = "no sum rules"\narity = 2\nsource = "test"\n[mask]\nfirst = 0\ncoefficients = ["1", "1/2"]\n')
    code, out, _ = run(capsys, "regularity", str(f))
    assert code == 0 and "not convergent" in out


@pytest.mark.parametrize("argv,needle", [
    ([HE], "omega"),  # parameters left unset: named
    ([DLG, "--curve", "x=0:1"], "--curve"),
    ([DLG, "--curve", "w=0:"], "--curve"),
    ([DD6, "--max-length", "0"], "--max-length"),
    ([DLG, "--curve", "w=0:1", "--points", "1"], "--points"),
])
def test_bad_input(capsys, argv, needle):
    code, out, err = run(capsys, "regularity", *argv)
    assert code == 2 and needle in err and "Traceback" not in err and out == ""
