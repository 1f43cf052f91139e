"""The certified Hölder-regularity engine (analysis/regularity/).

Every certificate the engine returns is re-verified here by ``check_certificate``, written with the
standard library only (fractions): it recomputes d from the mask by division, rebuilds T_e, re-evaluates
characteristic polynomials as determinants, re-checks every polytope combination and the integer-power
Hölder inequalities. Literature facts are checked against the corpus files.
"""

from __future__ import annotations

import itertools
import math
import os
from fractions import Fraction as F

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from subcert.analysis.regularity import (
    best_on_grid,
    best_below,
    difference_mask,
    holder_curve,
    holder_exponent,
    simplest_between,
    subdivision_norm,
    transition_matrices,
)
from subcert.errors import InputError
from subcert.scheme import load_scheme

from .conftest import LITERATURE, PROOFS, masks, scheme_files, scheme_from_mask

FAST = dict(max_length=6, max_seconds=5.0)


# ------------------------------------------------------------------------------------------------
# an independent checker: fractions only
# ------------------------------------------------------------------------------------------------
def _polydivmod(a, b):
    """(q, r) with a = q b + r, coefficient lists in ascending order of powers."""
    a = list(a)
    q = [F(0)] * max(1, len(a) - len(b) + 1)
    while len(a) >= len(b) and any(a):
        shift = len(a) - len(b)
        c = a[-1] / b[-1]
        q[shift] = c
        for i, x in enumerate(b):
            a[i + shift] -= c * x
        a.pop()
    return q, a


def _det(M):
    M = [row[:] for row in M]
    n = len(M)
    det = F(1)
    for c in range(n):
        p = next((r for r in range(c, n) if M[r][c] != 0), None)
        if p is None:
            return F(0)
        if p != c:
            M[c], M[p] = M[p], M[c]
            det = -det
        det *= M[c][c]
        for r in range(c + 1, n):
            f = M[r][c] / M[c][c]
            if f:
                for j in range(c, n):
                    M[r][j] -= f * M[c][j]
    return det


def _matmul(A, B):
    return [[sum(A[i][t] * B[t][j] for t in range(len(B))) for j in range(len(B[0]))] for i in range(len(A))]


def _charpoly_at(M, x):
    n = len(M)
    return _det([[(x if i == j else F(0)) - M[i][j] for j in range(n)] for i in range(n)])


def _compound2(P):
    n = len(P)
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    return [[P[a][c] * P[b][d] - P[a][d] * P[b][c] for (c, d) in pairs] for (a, b) in pairs]


def _norm_from_symbol(d, m, L):
    c = list(d)
    for l in range(1, L):
        step = m**l
        infl = [F(0)] * (step * (len(d) - 1) + 1)
        for i, x in enumerate(d):
            infl[step * i] = x
        out = [F(0)] * (len(c) + len(infl) - 1)
        for i, x in enumerate(c):
            if x:
                for j, y in enumerate(infl):
                    if y:
                        out[i + j] += x * y
        c = out
    M = m**L
    sums = [F(0)] * M
    for i, x in enumerate(c):
        sums[i % M] += abs(x)
    return max(sums)


def _pow_le(base, n, m, t):
    p, q = base.numerator, base.denominator
    return p**n <= q**n * m**t if t >= 0 else p**n * m ** (-t) <= q**n


def check_certificate(cert: dict, result=None) -> None:
    """Re-verify every exact claim of a certificate with fractions only (AssertionError if one fails)."""
    m, k = cert["m"], cert["k"]
    a = [F(x) for x in cert["mask"]]
    q = a
    for _ in range(k):
        q, r = _polydivmod(q, [F(1)] * m)
        assert not any(r), "sigma_m^k does not divide a"
    _, r = _polydivmod(q, [F(1)] * m)
    assert any(r), "k is not the exact multiplicity"
    if cert.get("difference_mask") is None:
        assert k == 0 or sum(a) != m
        return
    d = [F(m) ** (k - 1) * x for x in q]
    while d and d[0] == 0:
        d.pop(0)
    while d and d[-1] == 0:
        d.pop()
    assert [str(x) for x in d] == cert["difference_mask"]
    s = len(d) - 1
    N = max(1, -(-s // (m - 1)))
    dd = lambda t: d[t] if 0 <= t <= s else F(0)  # noqa: E731
    T = [[[dd(m * i - j + e) for j in range(N)] for i in range(N)] for e in range(m)]
    assert [[[str(x) for x in row] for row in t] for t in T] == cert["matrices"]

    # lower bound of rho
    low = cert["lower"]
    rho_lo = F(0)
    if low is not None:
        word, ell = low["product"], low["power"]
        assert len(word) == ell
        P = T[word[0]]
        for e in word[1:]:
            P = _matmul(P, T[e])
        rho_lo = F(low["rho"])
        assert rho_lo > 0
        if low["kind"] in ("real", "complex"):
            x0, x1 = (F(x) for x in low["bracket"])
            assert x0 <= x1 and (x0 > 0) == (x1 > 0) and x0 != 0 and x1 != 0
            M = P if low["kind"] == "real" else _compound2(P)
            expo = ell if low["kind"] == "real" else 2 * ell
            assert _charpoly_at(M, x0) * _charpoly_at(M, x1) <= 0, "no sign change"
            assert rho_lo**expo <= min(abs(x0), abs(x1))
        else:
            assert low["kind"] == "arb"

    # upper bound of rho
    up = cert["upper"]
    rho_hi = F(up["rho"])
    if up["kind"] == "polytope":
        V = [[F(x) for x in v] for v in up["vertices"]]
        basis = up["basis"]
        beta = [[F(x) for x in row] for row in up["beta"]]
        assert len(basis) == N and len(beta) == N
        for i in range(N):
            e_i = [sum(beta[i][t] * V[basis[t]][r] for t in range(N)) for r in range(N)]
            assert e_i == [F(1) if r == i else F(0) for r in range(N)]
        B = max(sum(abs(x) for x in row) for row in beta)
        assert F(up["B"]) == B
        seen = set()
        for e, j, cs in up["combinations"]:
            seen.add((e, j))
            Tv = [sum(T[e][i][t] * V[j][t] for t in range(N)) for i in range(N)]
            comb = [F(0)] * N
            total = F(0)
            for kk, c in cs:
                c = F(c)
                total += abs(c)
                for i in range(N):
                    comb[i] += c * V[kk][i]
            res = sum(abs(Tv[i] - rho_hi * comb[i]) for i in range(N))
            assert rho_hi * total + B * res <= rho_hi, (e, j)
        assert seen == {(e, j) for e in range(m) for j in range(len(V))}, "a vertex image is not covered"
    else:
        assert up["kind"] == "norms"
        L = up["length"]
        nrm = _norm_from_symbol(d, m, L)
        assert F(up["norm"]) == nrm
        assert nrm <= rho_hi**L
    assert rho_lo <= rho_hi

    # Hölder rationals
    h = cert["holder"]
    lo = F(h["lower"])
    b, t = lo.denominator, (k - 1) * lo.denominator - lo.numerator
    assert _pow_le(rho_hi, b, m, t)
    if h["upper"] is not None:
        hi = F(h["upper"])
        b, t = hi.denominator, (k - 1) * hi.denominator - hi.numerator
        p, qq = rho_lo.numerator, rho_lo.denominator
        assert (p**b >= qq**b * m**t) if t >= 0 else (p**b * m ** (-t) >= qq**b)
    if result is not None:
        assert result.lower == lo
        assert result.rho_upper == rho_hi and result.rho_lower == rho_lo
        assert result.upper == (None if h["upper"] is None else F(h["upper"]))


def holder(x, **kw):
    r = holder_exponent(x, **{**FAST, **kw})
    check_certificate(r.certificate, r)
    return r


def lit(name):
    return load_scheme(os.path.join(LITERATURE, name))


# ------------------------------------------------------------------------------------------------
# the index range: products of T_e against the norm of the iterated difference scheme
# ------------------------------------------------------------------------------------------------
def _max_product_colnorm(T, L):
    N = len(T[0])
    best = F(0)
    for word in itertools.product(range(len(T)), repeat=L):
        P = T[word[0]]
        for e in word[1:]:
            P = _matmul(P, T[e])
        best = max(best, max(sum(abs(P[i][j]) for i in range(N)) for j in range(N)))
    return best


def _rows(t):
    N = t.nrows()
    return [[F(int(t[i, j].p), int(t[i, j].q)) for j in range(N)] for i in range(N)]


@pytest.mark.parametrize("m", [2, 3, 4])
def test_products_column_norm_equals_norm_of_the_iterated_difference_scheme(m):
    """max over words of length L of ‖T_w‖_1 = ‖((1/m) S)^L‖∞ computed from the iterated symbol."""
    import random

    rnd = random.Random(m)
    for trial in range(4):
        d = [F(rnd.randint(-5, 5), rnd.randint(1, 4)) for _ in range(rnd.randint(1, 6))]
        d[0] = d[0] or F(1)
        d[-1] = d[-1] or F(1)
        T = [_rows(t) for t in transition_matrices(d, m)]
        for L in (1, 2, 3):
            direct = _norm_from_symbol(d, m, L)
            assert _max_product_colnorm(T, L) == direct
            assert F(str(subdivision_norm(d, m, L))) == direct


def test_dd6_difference_mask_and_matrices():
    """(1/2)S_6 of DD6 has mask (3/8, −9/4, 19/4, −9/4, 3/8); 4×4 matrices, ρ(T_0) = ρ(T_1) = 9/2."""
    s = lit("dubuc-deslauriers-6point.toml")
    coeffs = [c.constant_value() for c in s.mask()]
    k, d = difference_mask(coeffs, 2)
    assert k == 6
    assert [F(str(x)) for x in d] == [F(3, 8), F(-9, 4), F(19, 4), F(-9, 4), F(3, 8)]
    T = transition_matrices(d, 2)
    assert T[0].nrows() == 4
    for t in T:
        rows = _rows(t)
        assert _charpoly_at(rows, F(9, 2)) == 0


# ------------------------------------------------------------------------------------------------
# literature facts
# ------------------------------------------------------------------------------------------------
BSPLINES = [
    ("bspline-binary-order2.toml", 2, 2),
    ("bspline-binary-order4.toml", 2, 4),
    ("bspline-binary-order5.toml", 2, 5),
    ("chaikin.toml", 2, 3),
    ("bspline-ternary-order3.toml", 3, 3),
    ("bspline-ternary-order4.toml", 3, 4),
    ("bspline-quaternary-order3.toml", 4, 3),
    ("bspline-six-ary-order4.toml", 6, 4),
]


@pytest.mark.parametrize("name,m,r", BSPLINES)
def test_bspline_holder_is_order_minus_one_exactly(name, m, r):
    """B-spline of order r, arity m: α = r − 1 exactly (de Boor), C^(r−2) proved, C^r refuted."""
    s = lit(name)
    assert s.arity == m
    res = holder(s)
    assert res.lower == res.upper == r - 1
    assert res.exact == str(r - 1)
    assert res.k == r
    assert res.smoothness_proved == r - 2
    assert res.smoothness_refuted == r


@pytest.mark.parametrize("m", [2, 3, 4])
@pytest.mark.parametrize("r", [1, 2, 3, 5])
def test_bspline_from_plain_mask(m, r):
    """a(z) = σ_m(z)^r / m^(r−1) given as a plain coefficient list: α = r − 1 exactly."""
    a = [F(1)]
    for _ in range(r):
        out = [F(0)] * (len(a) + m - 1)
        for i, x in enumerate(a):
            for j in range(m):
                out[i + j] += x
        a = out
    a = [x / m ** (r - 1) for x in a]
    res = holder((a, m))
    assert res.lower == res.upper == r - 1 and res.method == "exact"


def test_dd4_holder_is_two():
    """Dubuc–Deslauriers 4-point: α = 2 exactly (a = [−1, 0, 9, 16, 9, 0, −1]/16)."""
    a = [F(-1, 16), 0, F(9, 16), 1, F(9, 16), 0, F(-1, 16)]
    res = holder(([F(x) for x in a], 2))
    assert res.lower == res.upper == 2
    assert res.exact == "2"
    assert res.smoothness_proved == 1 and res.smoothness_refuted == 3
    res2 = holder(lit("dubuc-deslauriers-4point.toml"))
    assert res2.lower == res2.upper == 2


def test_dd6_holder_is_log2_64_over_9():
    """Dubuc–Deslauriers 6-point: α = log2(64/9) = 2.830075 (Rioul 1992; Daubechies–Lagarias 1992);
    the engine proves it exactly (ρ = 9/2 by an exact invariant polytope) within a 1e−6 interval."""
    res = holder(lit("dubuc-deslauriers-6point.toml"))
    assert res.exact == "log_2(64/9)"
    assert res.method == "exact"
    assert res.rho_lower == res.rho_upper == F(9, 2)
    assert res.lower <= F(2830075, 10**6) <= res.upper
    assert res.upper - res.lower <= F(1, 10**6)
    assert abs(res.lower_float - math.log2(64 / 9)) < 1e-7
    assert res.smoothness_proved == 2 and res.smoothness_refuted == 3
    a = [F(x, 256) for x in [3, 0, -25, 0, 150, 256, 150, 0, -25, 0, 3]]
    assert holder((a, 2)).exact == "log_2(64/9)"


def test_dd6_fact_in_the_corpus_file_holds():
    """The file's holder fact (2.830 ± 0.001) is inside the certified interval."""
    s = lit("dubuc-deslauriers-6point.toml")
    fact = next(f for f in s.facts if f.quantity == "holder")
    v, tolf = F(fact.value), F(fact.fields["tolerance"])
    res = holder(s)
    assert v - tolf <= res.lower and res.upper <= v + tolf


@pytest.mark.parametrize("path", scheme_files(), ids=os.path.basename)
def test_every_corpus_scheme(path):
    """Every parameter-free corpus scheme gets a verified certificate; its holder fact (if any) holds."""
    s = load_scheme(path)
    if s.params:
        with pytest.raises(InputError):
            holder_exponent(s)
        return
    res = holder(s)
    assert res.convergent and res.lower <= res.upper
    assert res.upper - res.lower <= F(1, 10**6)
    for f in s.facts:
        if f.quantity == "holder":
            v, tolf = F(f.value), F(f.fields["tolerance"])
            assert v - tolf <= res.lower and res.upper <= v + tolf
        if f.quantity == "continuity_proved":
            assert res.smoothness_proved >= f.value


def test_ternary_family_c2_interval():
    """Hassan–Ivrissimtzis–Dodgson–Sabin ternary 4-point: C^2 for 1/15 < μ < 1/9 (α > 2 inside, = 2 at the
    ends); at μ = 1/11, α = log_3 11 exactly."""
    fam = lit("hassan-ivrissimtzis-dodgson-sabin-ternary-4point-family.toml")
    assert holder(fam.at({"mu": F(1, 11)})).exact == "log_3(11)"
    for mu in (F(1, 14), F(1, 12), F(1, 10)):
        assert holder(fam.at({"mu": mu})).smoothness_proved == 2
    for mu in (F(1, 15), F(1, 9)):
        r = holder(fam.at({"mu": mu}))
        assert r.lower == r.upper == 2


def test_dlg_family_margin_polytope():
    """The 4-point family at w = 1/32 (irrational ρ): an invariant polytope with a margin, interval ≤ 1e−7,
    C^1 (the L = 2 criterion range 0 < w < (√5−1)/8); w = 1/16 is DD4 (α = 2)."""
    fam = lit("dyn-levin-gregory-4point-family.toml")
    r = holder(fam.at({"w": F(1, 32)}))
    assert r.method == "invariant-polytope" and r.exact is None
    assert r.upper - r.lower <= F(1, 10**7)
    assert r.smoothness_proved == 1 and 1 < r.lower < r.upper < 2
    assert holder(fam.at({"w": F(1, 16)})).exact == "2"


def test_he2025_point():
    """The paper's six-ary family at ω = 3/1000, μ3 = 3734/10000 (the paper: C^2 there): α ≈ 2.2062,
    proved exactly (ρ is the rational eigenvalue of T_1)."""
    fam = load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml"))
    res = holder(fam.at({"omega": F(3, 1000), "mu3": F(3734, 10000)}), max_seconds=10.0)
    assert res.k == 4 and res.m == 6
    assert res.smoothness_proved == 2
    assert res.upper - res.lower <= F(1, 10**6)
    assert res.exact is not None and res.exact.startswith("log_6(")
    assert 2.2062 < res.lower_float < 2.2063


def test_not_convergent_without_sum_rules():
    """A mask without sum rules: no exponent, C^0 refuted, a clear reason."""
    res = holder(([F(1, 2), F(1), F(1, 4)], 2))
    assert not res.convergent and res.k == 0
    assert res.lower is None and res.upper is None and res.upper_float == -math.inf
    assert res.smoothness_proved == -1 and res.smoothness_refuted == 0
    assert "sum rules" in res.reason and res.method == "not-convergent"
    res2 = holder(([F(1), F(2), F(1)], 2))  # (1+z)^2 | a but a(1) = 4 != 2
    assert not res2.convergent and "a(1)" in res2.reason


def test_unset_parameters_are_named():
    fam = load_scheme(os.path.join(PROOFS, "he2025", "scheme-normalised.toml"))
    with pytest.raises(InputError) as e:
        holder_exponent(fam)
    assert "omega" in str(e.value) and "mu3" in str(e.value)
    with pytest.raises(InputError) as e:
        holder_exponent(fam.at({"omega": F(3, 1000)}))
    assert "mu3" in str(e.value) and "omega" not in str(e.value).split("unset:")[1]


def test_budget_exhausted_is_labelled_and_still_valid():
    """With no time at all the engine falls back to norms, labels the result partial, and is still right."""
    fam = lit("dyn-levin-gregory-4point-family.toml")
    r = holder(fam.at({"w": F(1, 32)}), max_seconds=0.0)
    good = holder(fam.at({"w": F(1, 32)}))
    assert r.method == "norms" and r.partial and r.reason
    assert r.lower <= good.lower and good.upper <= (r.upper if r.upper is not None else good.upper)


def test_progress_is_reported():
    calls = []
    holder(lit("dubuc-deslauriers-6point.toml"), progress=lambda d, t: calls.append((d, t)))
    assert calls and calls[-1][0] == calls[-1][1]
    assert all(a[0] <= b[0] for a, b in zip(calls, calls[1:]))


def test_as_dict_is_json_ready():
    import json

    r = holder(lit("dubuc-deslauriers-6point.toml"))
    d = json.loads(json.dumps(r.as_dict()))
    assert d["exact"] == "log_2(64/9)" and F(d["lower"]) == r.lower
    assert d["certificate"]["upper"]["kind"] == "polytope"
    json.dumps(holder(([F(1, 2), F(1), F(1, 4)], 2)).as_dict())


def test_curve_and_best_on_grid():
    """On the grid 1/15, 1/13, 1/11, 1/10, 1/9 of the ternary family, μ = 1/11 is certified best."""
    fam = lit("hassan-ivrissimtzis-dodgson-sabin-ternary-4point-family.toml")
    grid = [F(1, 15), F(1, 13), F(1, 11), F(1, 10), F(1, 9)]
    curve = holder_curve(fam, "mu", grid, {}, **FAST)
    assert [v for v, _ in curve] == grid
    for _, r in curve:
        check_certificate(r.certificate, r)
    best = best_on_grid(fam, "mu", grid, {}, **FAST)
    assert best.value == F(1, 11) and best.is_certified_best and not best.not_excluded
    assert "Nothing is claimed between grid points" in best.statement
    with pytest.raises(InputError):
        holder_curve(fam, "nu", grid, {})


# ------------------------------------------------------------------------------------------------
# properties
# ------------------------------------------------------------------------------------------------
# derandomized: a drawn mask whose search runs out of its budget costs 2 x 2 s, so a random draw cost from 0.4 to
# 5 CPU seconds a run; the fixed draw costs about 1 s, and every example of it is checked bit for bit (no budget ran out)
@settings(max_examples=25, deadline=None, derandomize=True)
@given(masks(arities=(2, 3), min_k=1, max_k=3), st.integers(-5, 5))
def test_random_masks_certificates_and_shift_invariance(mk, shift):
    """lower ≤ upper; the certificate re-verifies with fractions; shifting the mask changes nothing."""
    m, first, a, k = mk
    assume(sum(a) == m)
    s = scheme_from_mask(m, first, a)
    r = holder(s, max_length=5, max_seconds=2.0)
    assert r.convergent
    assert r.upper is None or r.lower <= r.upper
    r2 = holder(s.shifted(shift), max_length=5, max_seconds=2.0)
    assert r2.certificate["difference_mask"] == r.certificate["difference_mask"] and r2.k == r.k
    if r.reason is None and r2.reason is None:  # no budget ran out: the computation is deterministic
        assert (r2.lower, r2.upper, r2.method) == (r.lower, r.upper, r.method)
    else:  # two valid intervals for the same α
        assert r2.lower <= (r.upper if r.upper is not None else r2.lower)
        assert r.lower <= (r2.upper if r2.upper is not None else r.lower)


@given(st.fractions(min_value=-10, max_value=10, max_denominator=10**6),
       st.fractions(min_value=F(0), max_value=F(1, 100), max_denominator=10**6))
def test_simplest_between(x, w):
    q = simplest_between(x - w, x)
    assert x - w <= q <= x
    # no rational with a smaller denominator lies in the interval
    for b in range(1, min(q.denominator, 200)):
        lo = math.ceil((x - w) * b)
        assert F(lo, b) > x


@given(st.fractions(min_value=-10, max_value=10, max_denominator=10**6), st.integers(1, 300))
def test_best_below(x, Q):
    b = best_below(x, Q)
    assert b <= x and b.denominator <= Q
    assert b == max(F(math.floor(x * q), q) for q in range(1, Q + 1))


def test_complex_dominant_eigenvalue_certificate():
    """a = (1+z)(−6 + 6z − 3z² + 4z³ − 6z⁴)·2/(−10): the s.m.p. T_0 has a complex dominant pair; the lower
    certificate brackets |λ|² as a real root of the second compound's characteristic polynomial."""
    q = [F(x) for x in (-6, 6, -3, 4, -6)]
    a = [F(0)] * (len(q) + 1)
    for i, x in enumerate(q):
        a[i] += x
        a[i + 1] += x
    a = [x * 2 / sum(a) for x in a]
    # the search runs to its budget (CPU seconds); both certificates are found within the first 0.05 s
    r = holder((a, 2), max_seconds=0.5)
    assert r.certificate["lower"]["kind"] == "complex"
    assert r.certificate["lower"]["matrix"] == "compound2"
    assert r.lower <= r.upper < 0  # not even continuous: C^0 refuted
    assert r.smoothness_refuted == 0 and r.smoothness_proved == -1


@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.fractions(min_value=F(1, 10**6), max_value=10**6), st.integers(1, 9),
       st.sampled_from([F(1, 10), F(1, 1000), F(1, 10**6)]))
def test_rational_roots_bracket_the_real_root(x, n, rel):
    """The rational n-th roots of the Hölder bounds: lo^n <= x <= hi^n exactly, and each within about the
    factor 1 -/+ rel of x^(1/n) (one more factor of slack: arb's enclosure of the root is not exact)."""
    from subcert.analysis.regularity.numbers import _rational_root_above, _rational_root_below

    lo, hi = _rational_root_below(x, n, rel), _rational_root_above(x, n, rel)
    assert 0 < lo and lo**n <= x <= hi**n
    assert x * (1 - rel) ** (n + 1) <= lo**n and hi**n <= x * (1 + rel) ** (n + 1)
