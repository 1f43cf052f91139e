"""`subcert region`: the JSON contract, the exact literature regions, bad input."""

import json
import os

import pytest

from subcert.cli import main

from .conftest import LITERATURE, PROOFS

DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
HIDS = os.path.join(LITERATURE, "hassan-ivrissimtzis-dodgson-sabin-ternary-4point-family.toml")
HE = os.path.join(PROOFS, "he2025", "scheme-normalised.toml")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_contract_and_literature_region(capsys):
    code, out, _ = run(capsys, "region", DLG, "--smoothness", "1", "--L", "2", "--json", "--window=-1:1")
    d = json.loads(out)
    assert code == 0 and {"param", "smoothness", "L", "window", "intervals"} <= set(d)
    assert d["param"] == "w" and d["smoothness"] == 1 and d["L"] == 2 and d["window"] == ["-1", "1"]
    (iv,) = d["intervals"]
    assert iv["lower"]["exact"] == "0" and iv["upper"]["exact"] == "(-1 + sqrt(5))/8"


def test_window_edge_is_marked(capsys):
    code, out, _ = run(capsys, "region", HIDS, "--smoothness", "2", "--json", "--window", "1/10:1/2")
    (iv,) = json.loads(out)["intervals"]
    assert iv["lower"] == {"exact": "1/10", "float": 0.1, "window_edge": True}
    assert iv["upper"]["exact"] == "1/9"


def test_paper_line_omega_3_over_1000(capsys):
    code, out, _ = run(capsys, "region", HE, "--smoothness", "2", "--at", "omega=3/1000", "--json")
    d = json.loads(out)
    (iv,) = d["intervals"]
    assert 0.37333 < iv["lower"]["float"] < 0.37334 and 0.37345 < iv["upper"]["float"] < 0.37346
    assert len(d["poles"]) == 2


def test_plot_writes_pdf_and_png(tmp_path, capsys):
    stem = tmp_path / "fig"
    code, out, _ = run(capsys, "region", DLG, "--smoothness", "1", "--L", "2", "--window=-1:1", "--plot", str(stem))
    assert code == 0
    assert (tmp_path / "fig.pdf").stat().st_size > 1000 and (tmp_path / "fig.png").stat().st_size > 1000


def test_two_parameter_boxes(capsys):
    code, out, _ = run(capsys, "region", HE, "--smoothness", "0", "--box", "omega=0:1", "--box", "mu3=0:1",
                       "--json", "--max-seconds", "30")
    d = json.loads(out)
    assert code == 0 and d["areas"]["total"]["exact"] == "1"
    a = d["areas"]
    assert float(a["undecided_area"]["exact"].split("/")[0]) / float(a["undecided_area"]["exact"].split("/")[1]) < 0.01


@pytest.mark.parametrize("argv,needle", [
    (["--smoothness", "3"], "C^3 needs sigma_2(z)^4 | a(z)"),
    (["--smoothness", "1", "--window", "1:1"], "empty window"),
    (["--smoothness", "1", "--window", "1"], "expected LO:HI"),
    (["--smoothness", "1", "--param", "q"], "unknown or fixed parameter 'q'"),
    (["--smoothness", "1", "--box", "w=0:1"], "two free parameters"),
])
def test_bad_region_requests(argv, needle, capsys):
    code, out, err = run(capsys, "region", DLG, *argv)
    assert code == 2 and needle in err and out == "", err


def test_two_free_parameters_need_boxes_or_at(capsys):
    code, _, err = run(capsys, "region", HE, "--smoothness", "0")
    assert code == 2 and "exactly one free parameter" in err


@pytest.mark.parametrize("n", [0, 2])
def test_two_parameter_exact_and_boxes_agree_on_the_paper_family(capsys, n):
    """The exact decomposition and the independent box search report the same region."""
    code, out, _ = run(capsys, "region", HE, "--smoothness", str(n), "--box", "omega=-10:10", "--box", "mu3=-10:10",
                       "--method", "both", "--json", "--max-seconds", "60")
    d = json.loads(out)
    assert code == 0 and d["agreement"]["agree"] and d["agreement"]["points_checked"] > 2000
    assert d["exact"]["method"].startswith("cylindrical") and d["exact"]["counts"]["inside_sectors"] > 0
    assert d["boxes"]["areas"]["undecided_area"]["float"] / 400 <= 0.001 + 1e-12


def test_agreement_finds_a_disagreement():
    """agreement() both ways: boxes that match the region agree; a wrong box, or a point that an inside and an
    outside box share, is a disagreement."""
    from fractions import Fraction as F
    from types import SimpleNamespace

    from subcert.analysis.region import agreement

    asked = []
    exact = SimpleNamespace(contains=lambda p: asked.append(p) or p[0] < 1)  # the region x < 1
    left, right = ((F(0), F(1, 2)), (F(0), F(1))), ((F(1, 2), F(9, 10)), (F(0), F(1)))
    far = ((F(2), F(3)), (F(0), F(1)))
    good = agreement(exact, SimpleNamespace(inside=[left, right], outside=[far]))
    assert good["agree"] and good["points_checked"] == len(asked) == 15  # corners and centre of each box
    bad = agreement(exact, SimpleNamespace(inside=[left, far], outside=[]))
    assert not bad["agree"] and F(bad["first_disagreement"][0]) >= 1
    touching = ((F(1, 2), F(1)), (F(0), F(1)))  # "outside", but it shares the corners (1/2, 0), (1/2, 1) with left
    both = agreement(SimpleNamespace(contains=lambda p: True), SimpleNamespace(inside=[left], outside=[touching]))
    assert not both["agree"]
