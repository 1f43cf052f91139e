"""True smoothness regions (analysis/smoothness.py): C^n proved or refuted on whole parameter intervals.

Independent checks: the literature's exact C^1 range of the four-point scheme (Hechler, Mößner, Reif 2009:
C^1 exactly for 0 < w < w*, w* the real root of 32 w^3 + 4 w − 1), and the point engine's certified
Hölder bounds (analysis/regularity) at rational points on both sides of every crossing.
"""

from __future__ import annotations

import os
from fractions import Fraction as F

import pytest
from flint import fmpq, fmpq_mat, fmpq_poly
from hypothesis import given, settings
from hypothesis import strategies as st

from subcert.analysis.regularity import holder_exponent, simplest_between
from subcert.analysis.smoothness import _pdet, line_family, smoothness_region
from subcert.errors import InputError
from subcert.scheme import load_scheme

from .conftest import DLG_C1_GROUP, DLG_C1_TOL, DLG_C1_WINDOW, LITERATURE, PROOFS, dlg_c1_region

DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
SEED = os.path.join(PROOFS, "he2025", "scheme-normalised.toml")
pytestmark = DLG_C1_GROUP  # the worker of test_smoothness_certificate: dlg_c1_region is made once


def _hmr_root():
    """w* = the real root of 32 w^3 + 4 w − 1, as an arb ball (Hechler–Mößner–Reif 2009)."""
    roots = [r for r, _ in fmpq_poly([-1, 4, 0, 32]).complex_roots() if r.imag == 0]
    assert len(roots) == 1
    return roots[0].real


@pytest.fixture(scope="module")
def dlg_near_crossing():
    """The C^1 region of the four-point family on DLG_C1_WINDOW = [19/100, 39/200] (tolerance 1/10^4, the warm
    start: the default): conftest's dlg_c1_region, the region the warm-start and certificate tests read, made once
    per process. The window holds w* ~ 0.19273 with room on both sides, so both verdicts and the one crossing
    occur in it, as in the wider [9/50, 1/5] these tests searched before (a second search of the same family at
    the same tolerance, about 2 CPU-s, for no other check)."""
    return dlg_c1_region()[0]


def test_dlg_c1_crossing_is_the_literature_value(dlg_near_crossing):
    r = dlg_near_crossing
    assert not r.partial
    lo, hi = DLG_C1_WINDOW
    assert r.proved and r.refuted and r.proved[0][0] == lo and r.refuted[-1][1] == hi
    # one crossing: proved below, refuted above, and the undecided gap between them holds w*
    assert len(r.proved) == 1 and len(r.refuted) == 1 and len(r.undecided) == 1
    (a, b), = r.undecided
    assert r.proved[0][1] == a and r.refuted[0][0] == b and b - a <= r.tol
    w = _hmr_root()
    assert float(a) <= float(w.lower()) and float(w.upper()) <= float(b)
    # the whole window is covered, in order, by the three lists
    assert sum((y - x for x, y in r.proved + r.refuted + r.undecided), F(0)) == hi - lo


def test_dlg_c1_independent_point_checks(dlg_near_crossing):
    """The point engine (its own products and polytopes) agrees on both sides of the crossing."""
    r = dlg_near_crossing
    s = load_scheme(DLG)
    (a, b), = r.undecided
    below = simplest_between(a - F(3, 1000), a - F(2, 1000))
    above = simplest_between(b + F(2, 1000), b + F(3, 1000))
    hb = holder_exponent(s.at({"w": below}), max_seconds=10)
    ha = holder_exponent(s.at({"w": above}), max_seconds=10)
    assert hb.lower > 1  # C^1 proved at the point: α > 1
    assert ha.upper is not None and ha.upper < 1  # α < 1: not C^1


def test_pieces_are_consistent(dlg_near_crossing):
    r = dlg_near_crossing
    for p in r.pieces:
        assert p.centre - p.radius <= p.lower < p.upper <= p.centre + p.radius
        assert p.verdict in ("proved", "refuted")
        if p.verdict == "proved":
            assert F(p.data["bound"]) < r.threshold
        else:
            x0, x1 = (F(x) for x in p.data["bracket"])
            assert (x0 > 0) == (x1 > 0) and min(abs(x0), abs(x1)) > r.threshold ** p.data["power"]


def test_line_family_dlg_difference_mask():
    fam = line_family(load_scheme(DLG))
    assert fam.m == 2 and fam.k == 2 and fam.param == "w" and fam.N == 4
    # (1/2) S_2 has mask (−2w, 4w, 1 − 4w, 4w, −2w) (the scheme file's note)
    w = fmpq(1, 10)
    assert [p(w) for p in fam.num] == [-2 * w, 4 * w, 1 - 4 * w, 4 * w, -2 * w]
    assert fam.den == fmpq_poly([1])


def test_bad_input_is_one_located_line():
    dlg = load_scheme(DLG)
    seed = load_scheme(SEED)
    cases = [
        (lambda: smoothness_region(dlg, 1, (F(1, 4), F(1, 4))), "is empty"),
        (lambda: smoothness_region(dlg, 2, (F(0), F(1, 4))), "needs sigma_2^3"),
        (lambda: smoothness_region(dlg, 1, (F(0), F(1, 4)), param="t"), "not a parameter"),
        (lambda: smoothness_region(seed, 1, (F(0), F(1, 4))), "fix all but one"),
        (lambda: smoothness_region(seed, 1, (F(-1), F(0)), at={"omega": F(3, 1000)}), "pole"),
        (lambda: smoothness_region(dlg, 1, (F(0), F(1, 4)), at={"mu": 1}), "not a parameter"),
    ]
    for call, text in cases:
        with pytest.raises(InputError) as e:
            call()
        msg = e.value.message()
        assert text in msg and "\n" not in msg


@settings(max_examples=25)
@given(st.integers(1, 4), st.lists(st.integers(-5, 5), min_size=48, max_size=48), st.integers(-3, 3))
def test_polynomial_determinant_matches_flint(n, ent, h):
    """_pdet on matrices of polynomials in h, against FLINT's rational determinant at a point."""
    M = [[fmpq_poly([ent[3 * (i * n + j)], ent[3 * (i * n + j) + 1], ent[3 * (i * n + j) + 2]])
          for j in range(n)] for i in range(n)]
    D = _pdet(M)
    at = fmpq_mat(n, n, [M[i][j](fmpq(h)) for i in range(n) for j in range(n)])
    assert D(fmpq(h)) == at.det()


DFH = os.path.join(PROOFS, "dfh2005", "scheme.toml")


def test_dfh_mask_members():
    """The derived DFH mask: w = 1/128 is (−5, −7, 35, 105, 105, 35, −7, −5)/128 and w = 0 is Chaikin."""
    s = load_scheme(DFH)
    assert [c.constant_value() for c in s.at({"w": F(1, 128)}).mask()] == [
        fmpq(x, 128) for x in (-5, -7, 35, 105, 105, 35, -7, -5)]
    assert [c.constant_value() for c in s.at({"w": F(0)}).mask()] == [fmpq(1, 4), fmpq(3, 4), fmpq(3, 4), fmpq(1, 4)]
    fam = line_family(s)
    assert fam.k == 3 and fam.N == 4


def test_dfh_c2_crossing_with_point_checks():
    s = load_scheme(DFH)
    r = smoothness_region(s, 2, (F(21, 1000), F(22, 1000)), tol=F(1, 10**6), max_seconds=60)
    assert not r.partial and len(r.undecided) == 1
    (a, b), = r.undecided
    assert b - a <= F(1, 10**6) and r.proved[0] == (F(21, 1000), a) and r.refuted[0] == (b, F(22, 1000))
    # the printed end 1/48 lies below the crossing: the print is conservative there
    assert F(1, 48) < F(21, 1000) < a
    below = simplest_between(a - F(2, 10**4), a - F(1, 10**4))
    above = simplest_between(b + F(1, 10**4), b + F(2, 10**4))
    assert holder_exponent(s.at({"w": below}), max_seconds=10).lower > 2
    ha = holder_exponent(s.at({"w": above}), max_seconds=10)
    assert ha.upper is not None and ha.upper < 2


@pytest.mark.parametrize("which", ["dlg", "seed"])
def test_warm_start_keeps_the_region_and_saves_the_scans(which, monkeypatch):
    """The warm start of the bisection (words of the nearby centre first) against a float scan at every centre:
    the same crossings bracketed (the same number of proved, refuted and undecided intervals, each undecided
    gap meeting the other's, both within the tolerance), every warm piece accepted by the trusted checker, and
    at most a third of the scans."""
    from subcert.analysis import smoothness as S
    from subcert.certify.holder_interval import check_holder_interval

    if which == "dlg":  # across the C^1 crossing w* ~ 0.19273
        args, kw = (load_scheme(DLG), 1, DLG_C1_WINDOW), {"tol": DLG_C1_TOL}
    else:  # the seed at omega = 3/1000 across its lower C^2 crossing mu3 ~ 0.3732576
        args, kw = (load_scheme(SEED), 2, (F(3725, 10000), F(3735, 10000))), {"at": {"omega": F(3, 1000)}}
    real, calls = S.propose_products, []

    def counted(*a, **k):
        calls.append(1)
        return real(*a, **k)

    monkeypatch.setattr(S, "propose_products", counted)
    regions, scans = {}, {}
    for warm in (False, True):
        if which == "dlg" and warm:  # the same call, its scans counted the same way: made once (conftest)
            regions[warm], scans[warm] = dlg_c1_region()
            continue
        calls.clear()
        regions[warm] = smoothness_region(*args, **kw, max_seconds=60, warm=warm)
        scans[warm] = len(calls)
    cold, hot = regions[False], regions[True]
    assert not cold.partial and not hot.partial
    for name in ("proved", "refuted", "undecided"):
        assert len(getattr(cold, name)) == len(getattr(hot, name)) >= 1, name
    for (a, b), (c, d) in zip(cold.undecided, hot.undecided):
        assert a < d and c < b and d - c <= hot.tol
    steps = S.certificate_steps(hot)
    assert {s["verdict"] for s in steps} == {"below", "above"}
    for s in steps:
        check_holder_interval(s)
    assert 3 * scans[True] <= scans[False], scans
