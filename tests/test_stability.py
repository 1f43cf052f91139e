"""Stable integer shifts of phi: the checker's exact test (certify/stability.py, standard library) and the
engine's (analysis/stability.py, python-flint), on known masks both ways, against each other on random masks,
on one-parameter families over intervals, and as the hypothesis of refutations in the obligation layer."""

from fractions import Fraction as F
from math import comb

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subcert.analysis import stability as E
from subcert.certify import stability as C
from subcert.certify.obligations import NotDischarged
from subcert.certify.obligations_kinds import derive
from subcert.certify.problem import Scheme

BOTH = (C.stable_shifts, E.stable_shifts)


def mul(p, q):
    return [sum(p[i] * q[j - i] for i in range(len(p)) if 0 <= j - i < len(q)) for j in range(len(p) + len(q) - 1)]


def normalized(p, m):
    s = sum(p)
    return [F(m) * c / s for c in p]


def bspline(k):
    return [F(comb(k, i), 2 ** (k - 1)) for i in range(k + 1)]


DD4 = [F(-1, 16), 0, F(9, 16), 1, F(9, 16), 0, F(-1, 16)]
DD6 = [F(3, 256), 0, F(-25, 256), 0, F(150, 256), 1, F(150, 256), 0, F(-25, 256), 0, F(3, 256)]
PHI12 = [1, 0, -1, 0, 1]

STABLE = [(bspline(k), 2) for k in range(1, 9)] + [(DD4, 2), (DD6, 2), ([0, 0] + DD4, 2),
                                                  (normalized(mul([1, 1, 1], [1, 1, 1]), 3), 3), ([1, 1, 1], 3)]
UNSTABLE = [
    ([1, 0, 0, 1], 2),                                   # phi = chi_[0,3)/3: the cycle {1/3, 2/3}, no symmetric zeros
    ([F(1, 2)] * 4, 2),                                  # (1+z)(1+z^2)/2: the full fibre z = +-i of w = -1
    (normalized(mul([1, 2, 1], [1, 0, F(-6, 5), 0, 1]), 2), 2),  # a full fibre on the circle off the roots of unity
    ([1, 0, 1, 0, 1], 3),                                # Phi_3(z) Phi_6(z): the ternary cycle {1/2}
    (mul([1, 1, 1], PHI12), 3),                          # sigma_3 Phi_12: the ternary cycle {1/4, 3/4}
]


@pytest.mark.parametrize("test", BOTH)
@pytest.mark.parametrize("mask,m", STABLE)
def test_stable_masks(test, mask, m):
    assert test(mask, m) is True


@pytest.mark.parametrize("test", BOTH)
@pytest.mark.parametrize("mask,m", UNSTABLE)
def test_unstable_masks(test, mask, m):
    assert test(mask, m) is False


@pytest.mark.parametrize("test", BOTH)
def test_bad_masks_are_refused(test):
    for mask, m in [([1, 1], 3), ([0, 0], 2), ([1] * 70, 70), ([1] * 80, 2)]:
        with pytest.raises(ValueError):
            test(mask, m)


# random masks: products of factors that make (or do not make) unstable shifts, both tests on each
FACTORS = [[1, 1], [1, 0, 1], [1, -1, 1], [1, 1, 1], [1, 0, 0, 1], [1, 0, -1, 0, 1], [2, 1], [1, 3, 1],
           [3, 0, 1], [1, 0, F(-6, 5), 0, 1], [1, 1, 1, 1, 1], [1, 0, 1, 0, 1]]


@settings(max_examples=150, deadline=None)
@given(st.sampled_from([2, 3]), st.lists(st.sampled_from(range(len(FACTORS))), min_size=0, max_size=4),
       st.integers(0, 2), st.lists(st.integers(-3, 3), min_size=1, max_size=4))
def test_checker_and_engine_agree(m, picks, k, extra):
    p = [1] * m
    for _ in range(k):
        p = mul(p, [1] * m)
    for i in picks:
        p = mul(p, FACTORS[i])
    if sum(extra):
        p = mul(p, extra)
    if sum(p) == 0:
        return
    mask = normalized(p, m)
    assert C.stable_shifts(mask, m) == E.stable_shifts(mask, m)


# ---- one-parameter families over intervals --------------------------------------------------------------------

DLG = [[0, -1], [0], [F(1, 2), 1], [1], [F(1, 2), 1], [0], [0, -1]]  # the four-point family in w (z^-3 .. z^3)
HALF = [[1, -1], [1, -1], [0, 1], [0, 1]]  # (1+z)((1-t) + t z^2): unstable exactly at t = 1/2


def Q(x, v=0, r=0):
    return (F(x), F(v), F(r))


def test_interval_version_on_the_four_point_family():
    assert C.stable_on(DLG, [1], 2, Q(F(1, 32)), Q(F(1, 8)))
    assert C.stable_on(DLG, [1], 2, Q(F(-1, 3)), Q(F(-1, 4)))
    assert not C.stable_on(DLG, [1], 2, Q(-1), Q(F(-1, 4)))   # w = -1/2 has unstable shifts
    assert not C.stable_shifts([F(1, 2), 0, 0, 1, 0, 0, F(1, 2)], 2)  # the mask at w = -1/2: (1 + z^3)^2 / 2
    assert C.stable_on(DLG, [1], 2, Q(F(1, 32)), Q(F(1, 10), F(1, 10), 2))  # an end (1 + sqrt 2)/10


def test_interval_version_one_bad_value_inside_or_outside():
    assert not C.stable_shifts([F(1, 2)] * 4, 2) and not E.stable_shifts([F(1, 2)] * 4, 2)  # HALF at t = 1/2
    assert C.stable_on(HALF, [1], 2, Q(F(1, 8)), Q(F(3, 8)))
    assert C.stable_on(HALF, [1], 2, Q(F(5, 8)), Q(F(7, 8)))
    assert not C.stable_on(HALF, [1], 2, Q(F(3, 8)), Q(F(5, 8)))
    assert not C.stable_on(HALF, [1], 2, Q(F(1, 2)), Q(F(1, 2)))
    # an irrational end just below or above 1/2: (sqrt 2)/3 = 0.4714.. excludes it, (sqrt 3)/3 = 0.577.. holds it
    assert C.stable_on(HALF, [1], 2, Q(F(1, 8)), Q(0, F(1, 3), 2))
    assert not C.stable_on(HALF, [1], 2, Q(F(1, 8)), Q(0, F(1, 3), 3))
    for t in (F(1, 8), F(3, 8), F(5, 8)):
        a = [sum(c * t ** i for i, c in enumerate(q)) for q in HALF]
        assert C.stable_shifts(a, 2) and E.stable_shifts(a, 2)
    # a denominator vanishing in the interval, or a(1) != m, is not proved stable
    assert not C.stable_on(HALF, [F(-1, 2), 1], 2, Q(F(1, 8)), Q(F(5, 8)))
    assert not C.stable_on([[1], [2]], [1], 2, Q(0), Q(1))


def test_interval_version_checks_its_caps_first():
    with pytest.raises(ValueError):
        C.stable_on([[0] * 80 + [1]], [1], 2, Q(0), Q(1))
    with pytest.raises(ValueError):
        C.stable_on([[1]] * 70, [1], 2, Q(0), Q(1))


# ---- the obligation layer: a refutation by an upper bound of alpha needs stable shifts ------------------------

def scheme(symbol, params=()):
    return Scheme({"name": "s", "arity": 2, "parameters": list(params), "symbol": symbol}, "s.toml")


def regularity(n, at=None):
    claim = {"kind": "regularity", "id": "c", "smoothness": n}
    if at:
        claim["at"] = {k: str(v) for k, v in at.items()}
    return claim


def test_refutation_needs_stable_shifts():
    step = {"kind": "holder_claim", "claim": "C^n", "bound": "1", "expect": "fails"}
    with pytest.raises(NotDischarged, match="not proved stable"):
        derive(regularity(1), None, [scheme("1 + z^3")], [step], "refuted")
    verdict, statement = derive(regularity(1), None, [scheme("(1 + z)^2 / 2")], [step], "refuted")
    assert verdict == "refuted" and "stable: exact test on the symbol" in statement and "assuming" not in statement
    # at a point of a family: the four-point scheme at w = -1/2 (unstable) and w = 1/16 (stable)
    dlg = scheme("-w*z^(-3) + (1/2 + w)*z^(-1) + 1 + (1/2 + w)*z - w*z^3", ["w"])
    with pytest.raises(NotDischarged):
        derive(regularity(1, {"w": "-1/2"}), {"w": F(-1, 2)}, [dlg], [step], "refuted")
    assert derive(regularity(1, {"w": "1/16"}), {"w": F(1, 16)}, [dlg], [step], "refuted")[0] == "refuted"


def test_holder_order_refutation_needs_stable_shifts_at_nearer():
    dlg = scheme("-w*z^(-3) + (1/2 + w)*z^(-1) + 1 + (1/2 + w)*z - w*z^3", ["w"])

    def claim(near):
        return {"kind": "holder_order", "id": "c", "nearer": {"w": near}, "farther": {"w": "1/16"}}

    def step(near):
        return {"kind": "holder_order", "relation": ">=", "expect": "fails", "first": {"point": {"w": near}},
                "second": {"point": {"w": "1/16"}}}
    with pytest.raises(NotDischarged, match="nearer"):
        derive(claim("-1/2"), None, [dlg], [step("-1/2")], "refuted")
    verdict, statement = derive(claim("1/8"), None, [dlg], [step("1/8")], "refuted")
    assert verdict == "refuted" and "exact test on the symbol" in statement


def test_smoothness_refutation_says_phi_only_with_stable_shifts_on_the_piece():
    half = scheme("(1 + z) * ((1 - t) + t * z^2)", ["t"])

    def steps(lo, hi):
        return [{"kind": "holder_interval", "smoothness": 1, "verdict": "above", "lower": lo, "upper": hi,
                 "family": {"param": "t"}}]
    claim = {"kind": "smoothness", "id": "c", "smoothness": 1, "condition": ["0 < t < 1"]}
    # "above" is the scheme's (no hypothesis): refuted either way; the statement says phi's only with stable shifts
    verdict, statement = derive(claim, None, [half], steps("1/8", "3/8"), "refuted")
    assert verdict == "refuted" and "phi itself is not C^n either" in statement
    verdict, statement = derive(claim, None, [half], steps("3/8", "5/8"), "refuted")
    assert verdict == "refuted" and "phi itself" not in statement and "about the scheme" in statement


def test_engine_result_reports_stable_shifts():
    from subcert.analysis.regularity import holder_exponent

    h = holder_exponent((DD4, 2), max_seconds=20)
    assert h.stable_shifts is True
    h = holder_exponent(([1, 0, 0, 1], 2), max_seconds=20)
    assert h.stable_shifts is False


# ---- end to end: the audit's certificate of a refutation, re-checked by `subcert check` ---------------------

DLG_TOML = 'name = "dlg"\narity = 2\nparameters = ["w"]\nsymbol = "-w*z^(-3) + (1/2 + w)*z^(-1) + 1 + (1/2 + w)*z - w*z^3"\n'


def test_check_refuses_a_refutation_when_the_shifts_are_unstable(tmp_path, capsys, monkeypatch):
    """The audit does not refute by an upper bound where the shifts are unstable; an engine that wrongly took them
    for stable (simulated) writes a refutation certificate, and the checker, testing the scheme file's mask
    itself, refuses it, while it accepts a genuine refutation."""
    import json

    from subcert.analysis.regularity import engine
    from subcert.analysis.regularity.results import HolderResult
    from subcert.cli import main

    root = tmp_path / "root"
    (root / "proofs").mkdir(parents=True)
    (root / "pyproject.toml").write_text("")
    (root / "proofs" / "dlg.toml").write_text(DLG_TOML)
    claims = '[paper]\ntitle = "t"\nsource = "s"\n[[scheme]]\nid = "dlg"\nfile = "dlg.toml"\n'
    # w = -1/2: the mask (1 + z^3)^2 / 2, phi the hat function on [0, 6] (alpha = 1) whose shifts are unstable, while
    # the difference scheme's exponent is about 0: its upper bound says nothing about phi. w = 1/16: DD4, alpha = 2.
    for cid, w, what in [("unstable", "-1/2", 'holder_at_least = "1/2"'), ("dd4", "1/16", "smoothness = 3")]:
        claims += (f'[[claim]]\nid = "{cid}"\nlocation = "x"\nstatement = "x"\nkind = "regularity"\nscheme = "dlg"\n'
                   f'at = {{ w = "{w}" }}\n{what}\n')
    (root / "proofs" / "claims.toml").write_text(claims)
    # the Hölder bounds of the first audit answer the second (the engine's memo, as verify uses it): the second
    # audit differs only in the stability the (patched) results report, which is read from the class
    prev = engine.use_memo(True)
    try:
        main(["audit", str(root / "proofs" / "claims.toml"), "--quiet", "--json", str(root / "audit.json")])
        capsys.readouterr()
        rows = {r["id"]: r for r in json.loads((root / "audit.json").read_text())["claims"]}
        assert rows["unstable"]["verdict"] == "undetermined" and "not proved stable" in rows["unstable"]["reason"]
        assert rows["dd4"]["verdict"] == "refuted"
        assert len(engine.memo_entries()) == 2
        monkeypatch.setattr(HolderResult, "stable_shifts", True)
        certs = root / "certs"
        main(["audit", str(root / "proofs" / "claims.toml"), "--quiet", "--json", str(root / "audit.json"),
              "--certificates", str(certs)])
        capsys.readouterr()
    finally:
        engine.use_memo(prev)
    code = main(["check", "--root", str(root), "--json", str(certs / "unstable.cert.json"), str(certs / "dd4.cert.json")])
    rows = {r["claim"]: r for r in json.loads(capsys.readouterr()[0])}
    assert code == 1
    assert rows["unstable"]["verdict"] == "refuted" and not rows["unstable"]["ok"]
    assert "not proved stable" in rows["unstable"]["reason"]
    assert rows["dd4"]["verdict"] == "refuted" and rows["dd4"]["ok"], rows["dd4"]
    assert "stable: exact test on the symbol" in rows["dd4"]["reason"]


@settings(max_examples=120, deadline=None)
@given(st.sampled_from([2, 3]), st.integers(0, 2),
       st.lists(st.tuples(st.integers(-2, 2), st.integers(-2, 2)), min_size=1, max_size=4),
       st.fractions(-2, 2, max_denominator=8), st.fractions(0, 1, max_denominator=8))
def test_interval_version_implies_the_point_version(m, k, factor, lo, width):
    """Where the interval test proves stability, the exact point test agrees at rational points of the interval
    (and where a rational point of it is unstable, the interval test does not prove stability)."""
    base = [1] * m
    for _ in range(k):
        base = mul(base, [1] * m)
    # a_t = sigma_m^(k+1)(z) (c_0 + d_0 t + (c_1 + d_1 t) z + ...): coefficients linear in t
    nums = [[sum(base[i - j] * factor[j][0] for j in range(len(factor)) if 0 <= i - j < len(base)),
             sum(base[i - j] * factor[j][1] for j in range(len(factor)) if 0 <= i - j < len(base))]
            for i in range(len(base) + len(factor) - 1)]
    den = [F(sum(q[0] for q in nums), m), F(sum(q[1] for q in nums), m)]  # a(1) = m identically
    hi = lo + width
    try:
        proved = C.stable_on(nums, den, m, Q(lo), Q(hi))
    except ValueError:
        return
    for t in {lo, hi, (lo + hi) / 2, lo + width / 3}:
        d = den[0] + den[1] * t
        if d == 0:
            assert not proved
            continue
        a = [(q[0] + q[1] * t) / d for q in nums]
        if not any(a):
            continue
        point = C.stable_shifts(a, m)
        assert point == E.stable_shifts(a, m)
        assert point or not proved, (t, a)
