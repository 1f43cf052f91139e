"""The checker's rule for one step of kind "holder_interval": C^n decided on a whole parameter interval.

Standard library only. ``check_holder_interval(step)`` returns None when the step holds and raises
HolderIntervalError otherwise; every size is bounded before any arithmetic. The step and why it proves its
verdict: docs/certificates.md, "holder_interval".
"""

from __future__ import annotations

from fractions import Fraction
from functools import partial, reduce

from .kernel import (Fails, Malformed, add, divide_sigma, echelon, evaluate, integer, lst, lstrip0, matmul, matvec, num,
                     scale, tail, taylor, transition, upoly)

# size bounds, checked before any arithmetic
MAX_DIGITS = 2000  # digits of a numerator or a denominator
MAX_ARITY = 16
MAX_K = 64
MAX_MASK = 400  # mask coefficients
MAX_DEGREE = 24  # degree in p of a mask numerator or the denominator
MAX_N = 40  # dimension of the transition matrices
MAX_VERTICES = 5000
MAX_WORD = 48
MAX_COMBINATION = 5000  # terms of one combination
MAX_POLY = 20000  # coefficients of one G_i
MAX_ABOVE_WORK = 3_000_000  # exact operations of an "above" step: (D + 1) evaluations of ((l - 1) N^3 + 2 dim^3)


class HolderIntervalError(ValueError):
    """The step does not hold (or is malformed); the message says which check failed."""


_q = partial(num, digits=MAX_DIGITS, ints=True)  # a number of the step: _q(x, key)
_poly = partial(upoly, digits=MAX_DIGITS, ints=True)  # a polynomial: _poly(x, key, max_degree)


def _compound2(A):
    pairs = [(i, j) for i in range(len(A)) for j in range(i + 1, len(A))]
    return [[A[i1][j1] * A[i2][j2] - A[i1][j2] * A[i2][j1] for (j1, j2) in pairs] for (i1, i2) in pairs]


def _family(fam) -> tuple[int, int, list[list[Fraction]], list[Fraction]]:
    """(m, k, [D_t], q) after the exact checks of the family (sum, division by σ_m^k)."""
    if not isinstance(fam, dict):
        raise Fails("family: expected a table")
    m = integer(fam.get("m"), "family.m", 2, MAX_ARITY)
    k = integer(fam.get("k"), "family.k", 1, MAX_K)
    nums = lst(fam.get("mask_numerators"), "family.mask_numerators", 1, MAX_MASK)
    A = [_poly(a, f"family.mask_numerators[{i}]", MAX_DEGREE) for i, a in enumerate(nums)]
    q = _poly(fam.get("mask_denominator"), "family.mask_denominator", MAX_DEGREE)
    if not q:
        raise Fails("family: the denominator is zero")
    if reduce(add, A, []) != scale(q, Fraction(m)):
        raise Fails("family: the mask does not sum to m for every parameter (a(1) != m)")
    d = [scale(x, Fraction(m) ** (k - 1)) for x in divide_sigma(A, m, k)]
    return m, k, lstrip0(d), q  # identically zero low coefficients removed (a(1) = m q != 0: d != 0)


def _combination(x, nv: int, where: str) -> list[tuple[int, Fraction]]:
    out = []
    for t, pair in enumerate(lst(x, where, 0, MAX_COMBINATION)):
        pair = lst(pair, f"{where}[{t}]", 2, 2)
        out.append((integer(pair[0], f"{where}[{t}][0]", 0, nv - 1), _q(pair[1], f"{where}[{t}][1]")))
    return out


def _residual(u, comb, V, f=1) -> tuple:
    """(u − f Σ c_k v_k, Σ |c_k|) for the combination [(k, c_k)] of the vertices V."""
    for kk, ck in comb:
        u = [x - f * ck * y for x, y in zip(u, V[kk])]
    return u, sum((abs(ck) for _, ck in comb), Fraction(0))


def check_holder_interval(step: dict) -> None:
    """None if the step holds; HolderIntervalError (a ValueError) naming the failed check otherwise."""
    try:
        _check(step)
    except (Fails, Malformed) as exc:
        raise HolderIntervalError(str(exc)) from None


def _check(step: dict) -> None:
    if not isinstance(step, dict) or step.get("kind") != "holder_interval":
        raise Fails("not a holder_interval step")
    m, k, D, q = _family(step.get("family"))
    n = integer(step.get("smoothness"), "smoothness", 0, k - 1)
    theta = Fraction(m) ** (k - 1 - n)
    N = max(1, -(-(len(D) - 1) // (m - 1)))
    if N > MAX_N:
        raise Fails(f"the transition matrices have dimension {N} > {MAX_N}")
    c, delta, lower, upper = (_q(step.get(f), f) for f in ("centre", "radius", "lower", "upper"))
    if delta < 0 or not (c - delta <= lower < upper <= c + delta):
        raise Fails("the piece [lower, upper] is not a nonempty part of [centre - radius, centre + radius]")
    qs = taylor(q, c)
    q0 = evaluate(qs, 0)
    if not abs(q0) > tail(qs, delta):
        raise Fails("the denominator of the family may vanish on the interval")
    Ds = [taylor(x, c) for x in D]
    verdict = step.get("verdict")
    if verdict == "below":
        _check_below(step.get("polytope"), m, N, Ds, qs, q0, delta, theta)
    elif verdict == "above":
        deg = max([len(x) - 1 for x in D] + [len(q) - 1, 0])
        _check_above(step.get("product"), m, N, Ds, qs, delta, theta, deg)
    else:
        raise Fails("verdict must be 'below' or 'above'")


def _check_below(poly, m, N, Ds, qs, q0, delta, theta) -> None:
    if not isinstance(poly, dict):
        raise Fails("polytope: expected a table")
    rho = _q(poly.get("rho"), "polytope.rho")
    if rho <= 0:
        raise Fails("polytope.rho must be positive")
    raw = lst(poly.get("vertices"), "polytope.vertices", 1, MAX_VERTICES)
    V = [[_q(x, f"polytope.vertices[{j}][{i}]") for i, x in enumerate(lst(v, f"polytope.vertices[{j}]", N, N))]
         for j, v in enumerate(raw)]
    nv = len(V)
    basis = [integer(b, "polytope.basis", 0, nv - 1) for b in lst(poly.get("basis"), "polytope.basis", N, N)]
    beta = [[_q(x, "polytope.beta") for x in lst(row, "polytope.beta", N, N)]
            for row in lst(poly.get("beta"), "polytope.beta", N, N)]
    if matmul(beta, [V[t] for t in basis]) != [[int(r == i) for r in range(N)] for i in range(N)]:
        raise Fails("polytope.beta: the basis vectors are not expressed exactly")  # e_i = Σ_k beta[i][k] v_basis[k]
    b = [sum((abs(x) for x in row), Fraction(0)) for row in beta]
    B = max(b)
    T = transition([evaluate(x, 0) / q0 for x in Ds], m, N)
    seen: dict[tuple[int, int], Fraction] = {}
    for t, item in enumerate(lst(poly.get("combinations"), "polytope.combinations", 0, m * nv)):
        item = lst(item, f"polytope.combinations[{t}]", 3, 3)
        e, j = integer(item[0], "combination e", 0, m - 1), integer(item[1], "combination j", 0, nv - 1)
        r, c1 = _residual(matvec(T[e], V[j]), _combination(item[2], nv, f"polytope.combinations[{t}][2]"), V, rho)
        seen[(e, j)] = rho * c1 + B * sum((abs(x) for x in r), Fraction(0))
    if len(seen) != m * nv:
        raise Fails("polytope.combinations: not one combination for every (e, vertex)")
    base = max(seen.values())
    # the Taylor coefficients of the numerator of d_t(c + h) − d_t(c) over q(c + h) q(c)
    nums = [add(scale(x, q0), scale(qs, -evaluate(x, 0))) for x in Ds]  # no constant term
    R = max([len(x) - 1 for x in nums] + [0])
    given: dict[tuple[int, int, int], list[tuple[int, Fraction]]] = {}
    for t, item in enumerate(lst(poly.get("perturbation", []), "polytope.perturbation", 0, m * nv * max(R, 1))):
        item = lst(item, f"polytope.perturbation[{t}]", 4, 5)
        e, j = integer(item[0], "perturbation e", 0, m - 1), integer(item[1], "perturbation j", 0, nv - 1)
        r = integer(item[2], "perturbation r", 1, max(R, 1))
        given[(e, j, r)] = _combination(item[3], nv, f"polytope.perturbation[{t}][3]")
    Nr = [transition([x[r] if r < len(x) else Fraction(0) for x in nums], m, N) for r in range(R + 1)]

    def w(e, j, r) -> Fraction:  # w_ejr δ^r
        u, c1 = _residual(matvec(Nr[r][e], V[j]), given.get((e, j, r), []), V)
        return (c1 + sum((bi * abs(x) for bi, x in zip(b, u)), Fraction(0))) * delta**r
    worst = max(sum((w(e, j, r) for r in range(1, R + 1)), Fraction(0)) for e in range(m) for j in range(nv))
    bound = base + worst / ((abs(q0) - tail(qs, delta)) * abs(q0))
    if not bound < theta:
        raise Fails(f"the polytope bound {bound} is not below the threshold {theta}")


def _check_above(prod, m, N, Ds, qs, delta, theta, deg) -> None:
    if not isinstance(prod, dict):
        raise Fails("product: expected a table")
    word = [integer(x, "product.word", 0, m - 1) for x in lst(prod.get("word"), "product.word", 1, MAX_WORD)]
    kind = prod.get("matrix")
    if kind not in ("product", "compound2"):
        raise Fails("product.matrix must be 'product' or 'compound2'")
    if kind == "compound2" and N < 2:
        raise Fails("product.matrix: no second compound of a 1x1 matrix")
    e = len(word) * (1 if kind == "product" else 2)
    dim = N if kind == "product" else N * (N - 1) // 2
    x0, x1 = (_q(x, f"product.bracket[{i}]") for i, x in enumerate(lst(prod.get("bracket"), "product.bracket", 2, 2)))
    if x0 * x1 <= 0 or not min(abs(x0), abs(x1)) > theta**e:
        raise Fails("product.bracket: not of one sign beyond theta^e")
    D = dim * e * deg
    if D + 1 > MAX_POLY:
        raise Fails("product: the degree bound is too large")
    work = (D + 1) * ((len(word) - 1) * N**3 + 2 * dim**3)
    if work > MAX_ABOVE_WORK:  # before the evaluations: a matrix product and two determinants at each h
        raise Fails(f"product: the work (D + 1)((l - 1) N^3 + 2 dim^3) = {work} exceeds the limit MAX_ABOVE_WORK = "
                    f"{MAX_ABOVE_WORK}")
    G = [_poly(g, f"product.polynomials[{i}]", D)
         for i, g in enumerate(lst(prod.get("polynomials"), "product.polynomials", 2, 2))]
    for h in range(D + 1):
        Tt = transition([evaluate(x, Fraction(h)) for x in Ds], m, N)
        P = reduce(matmul, [Tt[letter] for letter in word])
        M = _compound2(P) if kind == "compound2" else P
        qe = evaluate(qs, Fraction(h)) ** e
        for x, g in zip((x0, x1), G):
            A = [[(x * qe if i == j else Fraction(0)) - M[i][j] for j in range(dim)] for i in range(dim)]
            if echelon(A)[1] != evaluate(g, Fraction(h)):
                raise Fails(f"product.polynomials: G differs from the determinant at h = {h}")
    g0 = [evaluate(g, 0) for g in G]
    if not g0[0] * g0[1] < 0:
        raise Fails("product.polynomials: no sign change at the centre")
    for g, v in zip(G, g0):
        if not abs(v) > tail(g, delta):
            raise Fails("product.polynomials: the sign is not constant on the interval")
