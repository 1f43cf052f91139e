"""The plain-SymPy peer of `subcert region` (bench/sympy_region_peer.py): its exact comparison reads every shape
of subcert's exact ends as the number it is, finds the literature regions, and says DIFFERENT when they differ."""

import copy
import json
import os
import sys

import pytest
import sympy as sp
from flint import fmpz_poly

from subcert.cli import main
from subcert.exact.algebraic import real_roots

from .conftest import LITERATURE, ROOT

sys.path.insert(0, os.path.join(ROOT, "bench"))
import sympy_region_peer as peer  # noqa: E402

HIDS = os.path.join(LITERATURE, "hassan-ivrissimtzis-dodgson-sabin-ternary-4point-family.toml")
X = sp.Symbol("x")


@pytest.mark.parametrize("coeffs", [
    [-2, 0, 1],            # ±sqrt(2)
    [-8, 0, 1],            # ±2*sqrt(2)
    [-1, 4, 16],           # (-1 ± sqrt(5))/8
    [1, -7, 3],            # (7 ± sqrt(37))/6
    [-5, 0, 4],            # (±sqrt(5))/2
    [-7, 2, 1],            # -1 ± 2*sqrt(2)
    [-1, -1, 0, 1],        # a cubic: root of ... in [lo, hi]
    [1, 0, -4, 0, 1],      # four real roots of a quartic
    [-3, 8],               # a rational
])
def test_every_exact_end_subcert_prints_is_read_as_that_number(coeffs):
    mine = real_roots(fmpz_poly(coeffs))
    theirs = sp.Poly(list(reversed(coeffs)), X).real_roots(radicals=False)
    assert len(mine) == len(theirs) > 0
    for r, s in zip(mine, theirs):
        assert peer.subcert_key(str(r)) == peer._key(s), (str(r), s)
    for i, r in enumerate(mine):  # the index really is the order among the roots: a wrong sign is caught
        others = [peer._key(s) for j, s in enumerate(theirs) if j != i]
        assert peer.subcert_key(str(r)) not in others


def test_unreadable_end_is_refused():
    with pytest.raises(ValueError):
        peer.subcert_key("1.5")
    with pytest.raises(ValueError):
        peer.subcert_key("(1 + sqrt(2)")


def test_peer_finds_subcert_regions_and_says_when_they_differ(capsys, tmp_path):
    assert main(["region", HIDS, "--smoothness", "0,1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    expr, z, mu, m = peer.read_symbol(HIDS, {})
    D, classes = peer.residue_classes(expr, z, mu, m, (1, 2))
    regions = {n: peer.region_split(mu, D, classes[n]) for n in (1, 2)}
    good = tmp_path / "subcert.json"
    good.write_text(json.dumps(data))
    assert peer.check(regions, str(good)) == 0
    assert "the same exact ends as subcert" in capsys.readouterr().out
    bad = copy.deepcopy(data)
    bad[1]["intervals"][0]["upper"]["exact"] = "1/4"  # C^1 is (0, 1/3) exactly
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps(bad))
    assert peer.check(regions, str(wrong)) == 1
    assert "C^1" in (out := capsys.readouterr().out) and "DIFFERENT" in out
