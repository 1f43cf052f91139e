"""True smoothness regions of one-parameter families: C^n proved or refuted on whole parameter intervals.

Conventions are those of :mod:`subcert.analysis.regularity` (its package docstring), applied to a family
a(z; p) whose coefficients are rational functions of one parameter p (the others fixed by ``at``):

* k is the *generic* multiplicity of σ_m in a(z; p) (division in Q(p)[z]); at isolated p it may be larger,
  which changes nothing below (with k' ≤ k, ρ_{k'} = max(m^{k−k'} ρ_k, m^{−1}) and every threshold used
  here is ≥ 1 > 1/m). d_t(p) = m^(k−1) Q_t(p) / q(p), with q the common denominator of the mask and Q_t
  the coefficients of q(p) a(z; p) / σ_m(z)^k (identically zero end coefficients removed), and
  (T_e(p))_ij = d_{m i − j + e}(p), 0 ≤ i, j < N = max(1, ceil(s/(m − 1))).
* ρ(p) is the joint spectral radius of {T_e(p)} and α(p) = k − 1 − log_m ρ(p); θ = m^(k−1−n), so
  α(p) > n ⇔ ρ(p) < θ. The scheme converges to C^n limits for all initial data if and only if ρ(p) < θ
  (docs/smoothness.md: the sufficient side is Dyn–Levin's contractivity of (1/m) S_{n+1}; the necessary
  side holds for the scheme, i.e. for convergence of the iterates, with no stability assumption).

What a result proves (every inequality decided with exact rationals; floats only propose)
-----------------------------------------------------------------------------------------
* A *proved* piece [c − δ, c + δ]: an invariant polytope P = absconv{±v_j} of {T_e(c)} at the exact
  rational ρ* (T_e(c) v_j = ρ* Σ c_k v_k + r with ρ* Σ|c_k| + B‖r‖_1 ≤ ρ*, B as in the regularity
  certificate), and exact bounds ε_t ≥ |d_t(p) − d_t(c)| for |p − c| ≤ δ (Taylor coefficients of the
  numerator of d_t(c + h) − d_t(c), and a lower bound of |q(c + h)|). Then for every such p
      ‖T_e(p)‖_P ≤ max_j ‖T_e(c) v_j‖_P + B max_j ‖(T_e(p) − T_e(c)) v_j‖_1
                 ≤ ρ* + B max_{e,j} Σ_i Σ_l ε_{m i − l + e} |v_{j,l}|  <  θ,
  so ρ(p) < θ: C^n at every p of the piece.
* A *refuted* piece: a word w (length ℓ) and rationals x0, x1 of one sign with min(|x0|, |x1|) > θ^e,
  where M = T_w (e = ℓ) or M = C_2(T_w), the second compound (e = 2ℓ). With T̃_e = q T_e (polynomial
  entries), G_i(h) = det(x_i q(c + h)^e I − M̃(c + h)) = q^(e·dim) det(x_i I − M) is a polynomial in h whose
  exact coefficients are listed; |G_i(0)| > Σ_{r≥1} |g_{i,r}| δ^r and G_0(0) G_1(0) < 0 give opposite
  strict signs of det(x_i I − M(p)) for every |p − c| ≤ δ (and q(c + h) ≠ 0 the same way). So M(p) has a
  real eigenvalue x between x0 and x1, ρ(T_w(p))^e ≥ |x| > θ^e and ρ(p) ≥ ρ(T_w(p))^(1/ℓ) > θ: not C^n.
* Between proved and refuted pieces lie *undecided* intervals (narrower than the tolerance unless the
  time budget ran out: ``partial``). Nothing is claimed on them.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any, Callable, Mapping

import numpy as np
from flint import fmpq, fmpq_mat, fmpq_poly

from ..errors import InputError
from .differences import divide_sigma
from .memo import Memo
from .regularity import (
    Facets,
    clock,
    compound2,
    dominant_eigenvectors,
    invariant_polytope,
    is_complex_dominant,
    l1_combination,
    product,
    propose_products,
    simplest_between,
    to_float,
    word_rates,
)

__all__ = ["LineFamily", "Piece", "SmoothnessRegion", "line_family", "smoothness_region", "memo_entries",
           "install_memo", "use_memo"]

Progress = Callable[[float, float], None]

SCAN_LENGTH = 8  # longest product the float scan tries exhaustively (a beam goes further) ...
SCAN_PRODUCTS = 50_000  # ... while there are at most this many of that length (six matrices: length 6, not 7)
POLYTOPE_SECONDS = 3.0  # most seconds of one invariant-polytope attempt
POLYTOPE_VERTICES = 300  # vertex budget of one attempt
WARM_WORDS = 8  # proposals a centre hands to the intervals it leaves (their warm start)
WARM_SHORT = 64  # at most this many short words are rated beside them
WARM_SECONDS = 0.25  # most seconds of one polytope attempt from warm words (a failed one ends the attempt)
WARM_VERTICES = 100  # vertex budget of such an attempt
MAX_POLYGON = 16
HALVINGS = 40
SPREADS = (Fraction(1, 2), Fraction(1), None)  # unit-vector starting vertices tried  # radius search: δ halved at most this often


def _F(x) -> Fraction:
    if isinstance(x, Fraction):
        return x
    if isinstance(x, fmpq):
        return Fraction(int(x.p), int(x.q))
    return Fraction(x)


def _Q(x) -> fmpq:
    x = _F(x)
    return fmpq(x.numerator, x.denominator)


def _coeffs(p: fmpq_poly) -> list[str]:
    return [str(_F(c)) for c in p.coeffs()]


# ------------------------------------------------------------------------------------------------
# the family on a line
# ------------------------------------------------------------------------------------------------
@dataclass
class LineFamily:
    """A one-parameter family: mask a_i(p) = mask_num[i](p) / mask_den(p) and d_t(p) = num[t](p) / den(p)
    exactly (den = mask_den), with k the generic σ_m multiplicity."""

    name: str
    m: int
    k: int
    param: str
    fixed: dict
    mask_num: list[fmpq_poly]
    mask_den: fmpq_poly
    num: list[fmpq_poly]
    den: fmpq_poly
    path: str | None = None

    @property
    def s(self) -> int:
        return len(self.num) - 1

    @property
    def N(self) -> int:
        return max(1, -(-self.s // (self.m - 1)))

    @property
    def degree(self) -> int:
        """The largest degree in p of the d_t numerators and of the denominator."""
        return max([max(0, p.degree()) for p in self.num] + [max(0, self.den.degree())])

    def d_at(self, c) -> list[fmpq]:
        c = _Q(c)
        q = self.den(c)
        if q == 0:
            raise InputError(f"{self.param} = {c} is a pole of the family", file=self.path)
        return [p(c) / q for p in self.num]

    def matrices_at(self, c) -> list[fmpq_mat]:
        d = self.d_at(c)
        return _matrices(d, self.m, self.N)

    def entry_index(self, i: int, j: int, e: int) -> int:
        return self.m * i - j + e


def _matrices(d: list, m: int, N: int) -> list[fmpq_mat]:
    zero = d[0] * 0
    s = len(d) - 1

    def dd(t):
        return d[t] if 0 <= t <= s else zero

    return [fmpq_mat(N, N, [dd(m * i - j + e) for i in range(N) for j in range(N)]) for e in range(m)]


def _univariate(poly, ring, index: int, file) -> fmpq_poly:
    """The fmpq_mpoly ``poly`` (free of z and of every variable but ``index``) as an fmpq_poly."""
    coeffs: dict[int, fmpq] = {}
    for exps, c in poly.to_dict().items():
        if any(e for v, e in enumerate(exps) if v != index):
            raise InputError("a mask coefficient depends on z or on a fixed parameter", file=file)
        coeffs[exps[index]] = fmpq(c)
    if not coeffs:
        return fmpq_poly([])
    return fmpq_poly([coeffs.get(i, fmpq(0)) for i in range(max(coeffs) + 1)])


def _lcm(a: fmpq_poly, b: fmpq_poly) -> fmpq_poly:
    g = a.gcd(b)
    return (a * b) // g


def line_family(scheme, param: str | None = None, at: Mapping[str, Any] | None = None) -> LineFamily:
    """The family restricted to one free parameter: ``at`` fixes the others (exact rationals), ``param``
    names the free one (default: the only one left). InputError (one line, naming what to fix) for a
    parameter not in the family, none or more than one left free, no sum rules or a(1) ≠ m generically."""
    at = dict(at or {})
    file = scheme.path
    for name in at:
        if name not in scheme.params:
            raise InputError(f"{name!r} is not a parameter of the family (parameters: "
                             f"{', '.join(scheme.params) or 'none'})", file=file)
    if param is not None and param not in scheme.params:
        raise InputError(f"{param!r} is not a parameter of the family (parameters: "
                         f"{', '.join(scheme.params) or 'none'})", file=file)
    if param is not None and param in at:
        raise InputError(f"{param!r} is both the free parameter and fixed by --at", file=file)
    member = scheme.at(at) if at else scheme
    free = list(member.params)
    if param is None:
        if len(free) != 1:
            if not free:
                raise InputError("the scheme has no free parameter: a smoothness region needs a family", file=file)
            raise InputError(f"the family has {len(free)} free parameters ({', '.join(free)}): fix all but one "
                             f"with --at NAME=V (e.g. --at {free[0]}=...) or name one with --param", file=file)
        param = free[0]
    others = [p for p in free if p != param]
    if others:
        raise InputError(f"parameters {', '.join(others)} are not fixed: use --at NAME=V for each", file=file)
    ring = member.ring
    index = ring.ctx.variable_to_index(param)
    coeffs = member.mask()
    nums = [_univariate(c.num, ring, index, file) for c in coeffs]
    dens = [_univariate(c.den, ring, index, file) for c in coeffs]
    q = fmpq_poly([1])
    for dn in dens:
        q = _lcm(q, dn)
    q = q / q.leading_coefficient()
    A = [n * (q // dn) for n, dn in zip(nums, dens)]
    while A and A[0].is_zero():
        A.pop(0)
    while A and A[-1].is_zero():
        A.pop()
    m = scheme.arity
    total = fmpq_poly([])
    for a in A:
        total = total + a
    if total != q * m:
        raise InputError(f"a(1) is not {m} for every {param}: the family does not preserve constants", file=file)
    cur, k = divide_sigma(A, m)
    if k == 0:
        raise InputError(f"sigma_{m}(z) does not divide a(z) for generic {param}: no sum rules", file=file)
    d = [x * fmpq(m) ** (k - 1) for x in cur]
    while d and d[0].is_zero():
        d.pop(0)
    while d and d[-1].is_zero():
        d.pop()
    fixed = {kk: Fraction(str(v)) for kk, v in at.items()}
    return LineFamily(scheme.name, m, k, param, fixed, A, q, d, q, file)


# ------------------------------------------------------------------------------------------------
# exact bounds over an interval |h| ≤ δ
# ------------------------------------------------------------------------------------------------
def _shift(p: fmpq_poly, c: fmpq) -> fmpq_poly:
    """p(c + h) as a polynomial in h, exactly."""
    return p(fmpq_poly([c, 1])) if p.degree() > 0 else p


def _tail(p: fmpq_poly, delta: Fraction) -> Fraction:
    """Σ_{r ≥ 1} |p_r| δ^r ≥ |p(h) − p(0)| for |h| ≤ δ, exactly."""
    return _tail_at(_abs_tail(p), delta)


def _abs_tail(p: fmpq_poly) -> fmpq_poly:
    """Σ_{r ≥ 1} |p_r| h^r: the polynomial whose value at δ is _tail(p, δ) (computed once per polynomial)."""
    cs = p.coeffs()
    return fmpq_poly([0] + [abs(x) for x in cs[1:]]) if len(cs) > 1 else fmpq_poly([])


def _tail_at(tail: fmpq_poly, delta: Fraction) -> Fraction:
    """_tail(p, δ) from tail = _abs_tail(p), exactly (FLINT evaluates the polynomial)."""
    return _F(tail(_Q(delta))) if tail.degree() > 0 else Fraction(0)


def _const(p: fmpq_poly) -> Fraction:
    cs = p.coeffs()
    return _F(cs[0]) if cs else Fraction(0)


class _Perturbation:
    """T_e(c + h) − T_e(c) = (1 / (q(c + h) q(c))) Σ_{r ≥ 1} h^r N_{e,r}, exactly: ``coeff(e, r)`` is
    N_{e,r} and ``scale(δ)`` ≥ 1 / |q(c + h) q(c)| for |h| ≤ δ (None where q may vanish)."""

    def __init__(self, fam: LineFamily, c: Fraction):
        cq = _Q(c)
        self.fam = fam
        self.qs = _shift(fam.den, cq)
        self.q0 = _const(self.qs)
        self.qs_tail = _abs_tail(self.qs)
        self.nums = []
        for p in fam.num:
            ps = _shift(p, cq)
            # numerator of d_t(c + h) − d_t(c) over the denominator q(c + h) q(c): no constant term
            self.nums.append([_F(x) for x in (ps * _Q(self.q0) - self.qs * _Q(_const(ps))).coeffs()])
        self.degree = max([len(n) - 1 for n in self.nums] + [0])

    def coeff(self, e: int, r: int) -> fmpq_mat:
        m, N, s = self.fam.m, self.fam.N, self.fam.s

        def ent(t):
            if 0 <= t <= s and r < len(self.nums[t]):
                return _Q(self.nums[t][r])
            return fmpq(0)

        return fmpq_mat(N, N, [ent(m * i - j + e) for i in range(N) for j in range(N)])

    def scale(self, delta: Fraction) -> Fraction | None:
        qlow = abs(self.q0) - _tail_at(self.qs_tail, delta)
        if qlow <= 0:
            return None
        return 1 / (qlow * abs(self.q0))


def _largest_radius(ok: Callable[[Fraction], bool], need: Fraction) -> Fraction:
    """The largest δ ≤ need found with ok(δ) (0 if none) by halving then bisection; simple rationals."""
    if ok(need):
        return need
    lo, hi = Fraction(0), need
    for _ in range(HALVINGS):
        hi = hi / 2
        if ok(hi):
            lo, hi = hi, hi * 2
            break
    else:
        return Fraction(0)
    for _ in range(6):
        mid = simplest_between((lo + hi) / 2 - (hi - lo) / 8, (lo + hi) / 2 + (hi - lo) / 8)
        if ok(mid):
            lo = mid
        else:
            hi = mid
    return lo


# ------------------------------------------------------------------------------------------------
# pieces
# ------------------------------------------------------------------------------------------------
@dataclass
class Piece:
    """One decided interval [lower, upper] ⊂ [centre − radius, centre + radius] with its proof data.

    ``verdict`` "proved": ρ(p) < θ (C^n) at every p of the piece; "refuted": ρ(p) > θ (not C^n).
    ``alpha_bound`` (float, for figures only): α > alpha_bound on a proved piece, α < alpha_bound on a
    refuted one (from the certified ρ bounds).
    """

    lower: Fraction
    upper: Fraction
    verdict: str
    centre: Fraction
    radius: Fraction
    data: dict
    alpha_bound: float


def _alpha(rho: float, k: int, m: int) -> float:
    return k - 1 - math.log(rho) / math.log(m) if rho > 0 else math.inf


def _prove(fam: LineFamily, c: Fraction, T: list[fmpq_mat], cands, theta: Fraction, need: Fraction,
           deadline: float, seconds: float = POLYTOPE_SECONDS, vertices: int = POLYTOPE_VERTICES,
           warm: bool = False) -> Piece | None:
    """The best of a few proposals (spreads of unit vectors among the starting vertices); see _prove_one.
    ``seconds`` and ``vertices``: the budget of each polytope attempt. ``warm`` (proposals from a nearby
    centre): no further spread is tried once one finds no invariant polytope at all (the words then
    underestimate the spectral radius here, and the other spreads share its ρ*)."""
    best = None
    for spread in SPREADS:
        built: list = []
        pc = _prove_one(fam, c, T, cands, theta, need, deadline, spread, seconds, vertices, built)
        if warm and not built:
            break
        if pc is not None and (best is None or pc.radius > best.radius):
            best = pc
            if pc.radius >= need:
                break
    return best


def _prove_one(fam: LineFamily, c: Fraction, T: list[fmpq_mat], cands, theta: Fraction, need: Fraction,
               deadline: float, spread, seconds: float = POLYTOPE_SECONDS,
               vertices: int = POLYTOPE_VERTICES, built: list | None = None) -> Piece | None:
    """An invariant polytope at c with ρ* between the proposed ρ(c) and θ, and the largest radius ≤ need
    on which the perturbation keeps every ‖T_e(p)‖_P below θ (exact). ``built`` (a list) gets an entry
    when the polytope was found, whatever the radius."""
    rate = cands[0][0]
    r_f = Fraction(rate)
    rho = simplest_between(r_f + (theta - r_f) / 4, r_f + (theta - r_f) / 3)
    if rho <= 0:
        return None
    marg = float(rho / r_f - 1) if r_f > 0 else 1.0
    smp = [w for r, w in cands if r >= rate * (1 - 1e-9)][:4]
    prods = [product(T, w) for w in smp]
    n_poly = 1
    if any(is_complex_dominant(P) for P in prods):
        n_poly = math.ceil(math.pi / math.sqrt(max(marg, 1e-30) / 2))
        n_poly = n_poly if n_poly <= MAX_POLYGON else 2
    starts = []
    for P in prods:
        starts += dominant_eigenvectors(P, n_poly)
    if spread:
        # small multiples of the unit vectors: P is then not flat in the strongly contracted directions,
        # where the perturbation would otherwise have a large P-norm
        N0 = T[0].nrows()
        starts += [fmpq_mat(N0, 1, [_Q(spread) if t == i else 0 for t in range(N0)]) for i in range(N0)]
    poly, _why = invariant_polytope(T, rho, starts, min(deadline, clock() + seconds), max_vertices=vertices)
    if poly is None:
        return None
    if built is not None:
        built.append(True)
    m, N = fam.m, fam.N
    rq = _Q(rho)
    B = _F(poly.B)
    verts = poly.vertices
    # exact sums in fmpq (FLINT), converted once: the same values as with Fraction, several times faster
    base_q = fmpq(0)
    for e, j, cs in poly.combos:
        u = T[e] * verts[j]
        for kk, t in cs:
            u = u - verts[kk] * (rq * t)
        r1 = sum((abs(x) for x in u.entries()), fmpq(0))
        val = rq * sum((abs(t) for _, t in cs), fmpq(0)) + poly.B * r1
        if val > base_q:
            base_q = val
    base = _F(base_q)
    pert = _Perturbation(fam, c)
    vf = [np.array([float(_F(x)) for x in v.entries()]) for v in verts]
    brow = [sum((abs(poly.beta[i, kk]) for kk in range(N)), fmpq(0)) for i in range(N)]
    facets = Facets()  # the LP optima met so far on this polytope
    V = np.column_stack(vf)  # the vertices as columns, for every LP below
    weights: dict[tuple[int, int], list[fmpq]] = {}  # (e, j) -> [bound of ‖N_{e,r} v_j‖_P for r = 1..]
    pdata = []
    for e in range(m):
        for r in range(1, pert.degree + 1):
            Ner = pert.coeff(e, r)
            for j, v in enumerate(verts):
                u = Ner * v
                if all(x == 0 for x in u.entries()):
                    weights.setdefault((e, j), []).append(fmpq(0))
                    continue
                comb = l1_combination(u, verts, vf, facets, V) or []
                res = u
                for kk, t in comb:
                    res = res - verts[kk] * t
                wt = (sum((abs(t) for _, t in comb), fmpq(0))
                      + sum((brow[i] * abs(res[i, 0]) for i in range(N)), fmpq(0)))
                weights.setdefault((e, j), []).append(wt)
                pdata.append([e, j, r, [[kk, str(_F(t))] for kk, t in comb], str(_F(wt))])
    if clock() > deadline:
        return None
    wlists = list(weights.values())
    wfloat = [[float(w) for w in ws] for ws in wlists]
    maxdeg = max((len(ws) for ws in wlists), default=0)
    # the float sums below are then accurate to 1e-12 relatively (no overflow, no underflow of a nonzero term)
    tame = all(w == 0 or 1e-290 < w < 1e290 for ws in wfloat for w in ws)

    def bound(delta: Fraction) -> Fraction | None:
        sc = pert.scale(delta)
        if sc is None:
            return None
        # max over (e, j) of Σ_r w_ejr δ^r, exactly; floats only pick which sums can be the largest (all
        # terms are ≥ 0, so a float sum is within 1e-12 of its exact value, relatively)
        df = float(delta)
        sums = [sum(w * df ** (r + 1) for r, w in enumerate(ws)) for ws in wfloat]
        top = max(sums, default=0.0)
        pick = tame and 1e-290 < df ** maxdeg and df < 1e30 and math.isfinite(top) and top > 0
        dq = _Q(delta)
        worst = fmpq(0)
        for ws, fs in zip(wlists, sums):
            if pick and fs < top * (1 - 1e-9):
                continue  # its exact sum is below the largest one's
            acc, pw = fmpq(0), fmpq(1)
            for wt in ws:
                pw *= dq
                acc += wt * pw
            if acc > worst:
                worst = acc
        return base + sc * _F(worst)

    def ok(delta: Fraction) -> bool:
        b = bound(delta)
        return b is not None and b < theta

    delta = _largest_radius(ok, need)
    if delta <= 0:
        return None
    total = bound(delta)
    data = {
        "rho": str(rho),
        "bound": str(total),
        "vertices": [[str(_F(x)) for x in v.entries()] for v in verts],
        "combinations": [[e, j, [[kk, str(_F(t))] for kk, t in cs]] for e, j, cs in poly.combos],
        "basis": list(poly.basis),
        "beta": [[str(_F(poly.beta[i, kk])) for kk in range(N)] for i in range(N)],
        "B": str(B),
        "perturbation": pdata,
    }
    return Piece(c - delta, c + delta, "proved", c, delta, data, _alpha(float(total), fam.k, fam.m))


def _poly_matrix_at(fam: LineFamily, c: Fraction) -> list[list[list[fmpq_poly]]]:
    """T̃_e(c + h) = q(c + h) T_e(c + h): matrices of polynomials in h, exactly."""
    cq = _Q(c)
    nums = [_shift(p, cq) for p in fam.num]
    zero = fmpq_poly([])
    m, N, s = fam.m, fam.N, fam.s
    out = []
    for e in range(m):
        out.append([[nums[t] if 0 <= (t := m * i - j + e) <= s else zero for j in range(N)] for i in range(N)])
    return out


def _pmul(A, B):
    n, k, p = len(A), len(B), len(B[0])
    zero = fmpq_poly([])
    out = [[zero] * p for _ in range(n)]
    for i in range(n):
        for j in range(p):
            acc = zero
            for t in range(k):
                if not A[i][t].is_zero() and not B[t][j].is_zero():
                    acc = acc + A[i][t] * B[t][j]
            out[i][j] = acc
    return out


def _pcompound2(A):
    n = len(A)
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    return [[A[i1][j1] * A[i2][j2] - A[i1][j2] * A[i2][j1] for (j1, j2) in pairs] for (i1, i2) in pairs]


def _pdet(M) -> fmpq_poly:
    """det of a square matrix of fmpq_poly (fraction-free Bareiss elimination; exact divisions)."""
    A = [row[:] for row in M]
    n = len(A)
    sign, prev = 1, fmpq_poly([1])
    for k in range(n - 1):
        if A[k][k].is_zero():
            for r in range(k + 1, n):
                if not A[r][k].is_zero():
                    A[k], A[r] = A[r], A[k]
                    sign = -sign
                    break
            else:
                return fmpq_poly([])
        for i in range(k + 1, n):
            for j in range(k + 1, n):
                num = A[i][j] * A[k][k] - A[i][k] * A[k][j]
                qq, rr = divmod(num, prev)
                if not rr.is_zero():
                    raise ArithmeticError("Bareiss division not exact")
                A[i][j] = qq
        prev = A[k][k]
    return A[n - 1][n - 1] * sign


def _refute(fam: LineFamily, c: Fraction, T: list[fmpq_mat], cands, theta: Fraction, need: Fraction) -> Piece | None:
    """A product T_w whose spectral radius stays above θ^ℓ on the largest radius ≤ need found (exact)."""
    for rate, word in cands[:3]:
        if rate <= float(theta):
            break
        ell = len(word)
        P = product(T, word)
        ev = np.linalg.eigvals(to_float(P))
        lam = ev[int(np.argmax(np.abs(ev)))]
        complex_case = abs(lam.imag) > 1e-12 * abs(lam)
        if complex_case:
            M, e, target = compound2(P), 2 * ell, float(abs(lam) ** 2)
        else:
            M, e, target = P, ell, float(lam.real)
        t = theta**e
        sgn = 1 if target > 0 else -1
        g = Fraction(abs(target)) - t
        if g <= 0:
            continue
        chi = M.charpoly()
        ta = Fraction(abs(target))
        bracket = None
        for f in (Fraction(1, 2), Fraction(1, 8), Fraction(1, 64), Fraction(1, 10**6)):
            lo = simplest_between(ta - g * f * 11 / 10, ta - g * f * 9 / 10)
            hi = simplest_between(ta + g * f * 9 / 10, ta + g * f * 11 / 10)
            x0, x1 = sgn * lo, sgn * hi
            if lo > t and chi(_Q(x0)) * chi(_Q(x1)) < 0:
                bracket = (x0, x1)
                break
        if bracket is None:
            continue
        # G_i(h) = det(x_i q(c+h)^e I − M̃(c+h)), polynomials in h
        Tt = _poly_matrix_at(fam, c)
        Pt = Tt[word[0]]
        for s_ in word[1:]:
            Pt = _pmul(Pt, Tt[s_])
        Mt = _pcompound2(Pt) if complex_case else Pt
        n = len(Mt)
        qe = _shift(fam.den, _Q(c)) ** e
        Gs = []
        for x in bracket:
            A = [[(qe * _Q(x) if i == j else fmpq_poly([])) - Mt[i][j] for j in range(n)] for i in range(n)]
            Gs.append(_pdet(A))
        g0 = [_const(G) for G in Gs]
        if g0[0] * g0[1] >= 0:
            continue
        qs = _shift(fam.den, _Q(c))
        q0 = _const(qs)

        tails = [_abs_tail(G) for G in Gs]
        qs_tail = _abs_tail(qs)

        def ok(delta: Fraction) -> bool:
            return (_tail_at(qs_tail, delta) < abs(q0)
                    and all(_tail_at(tl, delta) < abs(v) for tl, v in zip(tails, g0)))

        delta = _largest_radius(ok, need)
        if delta <= 0:
            continue
        bound = min(abs(bracket[0]), abs(bracket[1]))
        rho_lo = float(bound) ** (1.0 / e)
        data = {
            "product": list(word),
            "matrix": "compound2" if complex_case else "product",
            "power": e,
            "bracket": [str(bracket[0]), str(bracket[1])],
            "polynomials": [_coeffs(G) for G in Gs],
        }
        return Piece(c - delta, c + delta, "refuted", c, delta, data, _alpha(rho_lo, fam.k, fam.m))
    return None


# ------------------------------------------------------------------------------------------------
# the search
# ------------------------------------------------------------------------------------------------
@dataclass
class SmoothnessRegion:
    """The outcome on the window [lo, hi] for C^n in ``param``.

    Guarantees: C^n at every parameter of each ``proved`` interval (ρ < θ, scheme convergence to C^n
    limits); not C^n at every parameter of each ``refuted`` interval (ρ > θ: some initial data have a limit
    that is not C^n). ``undecided`` covers the rest of the window; its total length is ≤ tol unless
    ``partial`` (then ``reason`` says why). ``pieces`` carry the proof data of each decided piece.
    """

    family: LineFamily
    smoothness: int
    window: tuple[Fraction, Fraction]
    tol: Fraction
    threshold: Fraction
    proved: list[tuple[Fraction, Fraction]]
    refuted: list[tuple[Fraction, Fraction]]
    undecided: list[tuple[Fraction, Fraction]]
    pieces: list[Piece] = field(default_factory=list)
    partial: bool = False
    reason: str | None = None
    seconds: float = 0.0

    def as_dict(self) -> dict:
        def iv(t):
            return {"lower": {"exact": str(t[0]), "float": float(t[0])},
                    "upper": {"exact": str(t[1]), "float": float(t[1])}}

        return {
            "scheme": self.family.name,
            "smoothness": self.smoothness,
            "param": self.family.param,
            "fixed": {k: str(v) for k, v in self.family.fixed.items()},
            "window": [str(self.window[0]), str(self.window[1])],
            "tol": str(self.tol),
            "sigma_multiplicity": self.family.k,
            "threshold": str(self.threshold),
            "proved": [iv(t) for t in self.proved],
            "refuted": [iv(t) for t in self.refuted],
            "undecided": [iv(t) for t in self.undecided],
            "undecided_length": float(sum((b - a for a, b in self.undecided), Fraction(0))),
            "pieces": len(self.pieces),
            "partial": self.partial,
            "reason": self.reason,
            "seconds": round(self.seconds, 3),
            "statement": statement(self.smoothness),
        }


def statement(n: int) -> str:
    return (f"proved: rho(p) < m^(k-1-{n}) at every p of the interval, so the scheme converges to C^{n} limits "
            f"for all initial data; refuted: rho(p) > m^(k-1-{n}) at every p, so the scheme is not C^{n} "
            f"(some initial data have a limit that is not C^{n}; no stability assumption); undecided: nothing claimed")


def _merge(ivs: list[tuple[Fraction, Fraction]]) -> list[tuple[Fraction, Fraction]]:
    out: list[tuple[Fraction, Fraction]] = []
    for a, b in sorted(ivs):
        if out and a <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], b))
        else:
            out.append((a, b))
    return out


def _join_gaps(und: list[tuple[Fraction, Fraction]], tol: Fraction) -> list[tuple[Fraction, Fraction]]:
    """Undecided intervals joined across the decided slivers between them while the joined span stays
    ≤ tol (claiming less is always sound), so that each crossing leaves one gap."""
    out: list[tuple[Fraction, Fraction]] = []
    for a, b in und:
        if out and b - out[-1][0] <= tol:
            out[-1] = (out[-1][0], b)
        else:
            out.append((a, b))
    return out


def _clip(pieces: list[Piece], und: list[tuple[Fraction, Fraction]]) -> list[Piece]:
    """The pieces with the undecided spans removed (a piece proves its statement on every sub-interval)."""
    out = []
    for p in pieces:
        segs = [(p.lower, p.upper)]
        for a, b in und:
            nxt = []
            for x, y in segs:
                if b <= x or y <= a:
                    nxt.append((x, y))
                    continue
                if x < a:
                    nxt.append((x, a))
                if b < y:
                    nxt.append((b, y))
            segs = nxt
        for x, y in segs:
            out.append(Piece(x, y, p.verdict, p.centre, p.radius, p.data, p.alpha_bound))
    return out


def _check_poles(fam: LineFamily, lo: Fraction, hi: Fraction) -> None:
    """InputError if the denominator may vanish in [lo, hi] (roots isolated by arb; a root is reported
    when its enclosure meets the window and the real axis)."""
    if fam.den.degree() < 1:
        return
    for r, _mult in fam.den.complex_roots():
        if r.imag.contains(0):
            a, b = float(r.real.lower()), float(r.real.upper())
            if b >= float(lo) and a <= float(hi):
                where = f"{float(r.real.mid()):.10g}"
                raise InputError(f"the window [{lo}, {hi}] contains a pole of the family at {fam.param} ~ {where}: "
                                 f"split the window there", file=fam.path)


def smoothness_region(scheme, smoothness: int, window, *, param: str | None = None,
                      at: Mapping[str, Any] | None = None, tol=None, max_seconds: float = 60.0,
                      progress: Progress | None = None, warm: bool = True) -> SmoothnessRegion:
    """Proved, refuted and undecided intervals of C^n (n = ``smoothness``) for ``param`` in ``window``.

    Guarantees: see SmoothnessRegion and the module docstring; every piece is decided exactly (floats only
    propose products, polytope vertices, centres). ``tol`` (default 1e-4 of the window) bounds the total
    undecided length unless the ``max_seconds`` budget (CPU seconds of this process) runs out (``partial``).
    InputError (one line) for an empty window, a pole inside it, n ≥ k (C^n needs σ_m^(n+1) | a) or a badly
    fixed family. ``warm=False`` (to measure the warm start of the bisection, see _search) scans at every
    centre and bypasses the memo.
    """
    t0 = time.monotonic()  # the seconds reported
    deadline = clock() + max_seconds  # the budget: CPU seconds of this process (regularity.numbers.clock)
    fam = line_family(scheme, param, at)
    lo, hi = (_F(window[0]), _F(window[1]))
    if not lo < hi:
        raise InputError(f"the window [{lo}, {hi}] is empty", file=fam.path)
    if not isinstance(smoothness, int) or smoothness < 0:
        raise InputError(f"the smoothness must be an integer >= 0, got {smoothness!r}", file=fam.path)
    if smoothness >= fam.k:
        raise InputError(f"C^{smoothness} needs sigma_{fam.m}^{smoothness + 1} | a(z), but sigma_{fam.m} has "
                         f"multiplicity {fam.k} for generic {fam.param}: ask for N <= {fam.k - 1}", file=fam.path)
    _check_poles(fam, lo, hi)
    tol = (hi - lo) / 10**4 if tol is None else _F(tol)
    if tol <= 0:
        raise InputError("the tolerance must be positive", file=fam.path)
    if not _MEMO.on or not warm:
        return _search(fam, smoothness, lo, hi, tol, deadline, max_seconds, progress, t0, warm)
    key = _memo_key(fam, smoothness, lo, hi, tol, max_seconds)
    if key in _MEMO.entries:  # the family is left out of an entry (picklable), rebuilt from the scheme here
        return replace(_MEMO.entries[key], family=fam)
    region = _search(fam, smoothness, lo, hi, tol, deadline, max_seconds, progress, t0)
    _MEMO.entries[key] = replace(region, family=None)
    return region


# {the exact family, n, window, tol and budget: the region found, without its family}: a region is a function of
# these (the budget aside), so the same question asked again (a certificate, another claim, a worker's answer
# handed to the parent process by install_memo) gets the same pieces without a second search
_MEMO = Memo()  # off unless a caller (verify) asks: a direct call always searches
use_memo, memo_entries, install_memo = _MEMO.use, _MEMO.snapshot, _MEMO.install


def _memo_key(fam: LineFamily, n: int, lo: Fraction, hi: Fraction, tol: Fraction, max_seconds: float) -> tuple:
    return (fam.name, fam.m, fam.k, fam.param, tuple(sorted((k, str(v)) for k, v in fam.fixed.items())),
            tuple(tuple(_coeffs(p)) for p in fam.mask_num), tuple(_coeffs(fam.den)), n, str(lo), str(hi),
            str(tol), float(max_seconds))


def _short_words(m: int) -> tuple:
    """Every word of the lengths 1, 2, … while there are at most WARM_SHORT of them: rated with the warm
    words, they reveal a spectrum maximiser that changed to a short product since the nearby centre."""
    out: list[tuple] = []
    level: list[tuple] = [()]
    while len(out) + len(level) * m <= WARM_SHORT:
        level = [w + (e,) for w in level for e in range(m)]
        out += level
    return tuple(out)


def _top_words(cands) -> tuple:
    """The words handed from a centre to the intervals it leaves: its WARM_WORDS best proposals."""
    return tuple(w for _, w in cands[:WARM_WORDS])


def _decide(fam: LineFamily, c: Fraction, T: list[fmpq_mat], cands, theta: Fraction, need: Fraction,
            deadline: float, a: Fraction, b: Fraction, min_width: Fraction, warm: bool = False) -> Piece | None:
    """A proved or refuted piece around c from the proposals ``cands`` (the side their best rate points to),
    or None. An interval of width ≤ min_width is decided only as a whole (so that the gaps at crossings stay
    below the tolerance). ``warm``: the proposals are only the words of a nearby centre, so the polytope
    attempt gets the smaller budget WARM_VERTICES / WARM_SECONDS and a failed polytope ends it (a wrong
    guess then costs about what the scan it was meant to save costs)."""
    if not cands or cands[0][0] <= 0:
        return None
    piece = None
    if cands[0][0] < float(theta):
        if warm:
            piece = _prove(fam, c, T, cands, theta, need, deadline, WARM_SECONDS, WARM_VERTICES, warm=True)
        else:
            piece = _prove(fam, c, T, cands, theta, need, deadline)
    elif cands[0][0] > float(theta):
        piece = _refute(fam, c, T, cands, theta, need)
    if piece is not None and b - a <= min_width and (piece.lower > a or piece.upper < b):
        piece = None
    return piece


def _search(fam: LineFamily, smoothness: int, lo: Fraction, hi: Fraction, tol: Fraction, deadline: float,
            max_seconds: float, progress: Progress | None, t0: float, warm: bool = True) -> SmoothnessRegion:
    """The bisection of smoothness_region on [lo, hi] (its arguments checked). ``warm`` (the default; off
    only to measure what it saves): a centre first tries the words proposed at the centre its interval came
    from, and scans only when they decide nothing; every piece is decided exactly either way."""
    theta = Fraction(fam.m) ** (fam.k - 1 - smoothness)
    min_width = tol / 4
    # the beam (to 3 times this length) finds the longer maximisers; the regions of the paper's six-ary
    # families are the same with length 5, 6 or 7, and length 7 costs six times as much as 6
    scan_length = max([L for L in range(2, SCAN_LENGTH + 1) if fam.m ** L <= SCAN_PRODUCTS], default=1)
    short = _short_words(fam.m)  # rated beside the warm words at every centre
    work: list[tuple[Fraction, Fraction, tuple]] = [(lo, hi, ())]  # (a, b, the words proposed nearby)
    pieces: list[Piece] = []
    undecided: list[tuple[Fraction, Fraction]] = []
    partial, reason = False, None
    done = Fraction(0)
    total = hi - lo
    while work:
        a, b, hint = work.pop()
        w = b - a
        if clock() > deadline:
            partial, reason = True, f"time limit of {max_seconds:g} s (CPU) reached"
            undecided.append((a, b))
            continue
        mid = (a + b) / 2
        c = simplest_between(mid - w / 4, mid + w / 4)
        need = max(c - a, b - c)
        T = fam.matrices_at(c)
        Tf = [to_float(t) for t in T]
        piece, words = None, ()
        if hint and warm:
            # warm start: the words that maximised the spectrum at the centre this interval came from, rated
            # at c (a few products); the full scan only when they decide nothing here
            cands = word_rates(Tf, hint + short)
            piece = _decide(fam, c, T, cands, theta, need, deadline, a, b, min_width, warm=True)
            words = _top_words(cands)
        if piece is None:
            cands, _ = propose_products(Tf, scan_length, min(deadline, clock() + 2.0))
            piece = _decide(fam, c, T, cands, theta, need, deadline, a, b, min_width)
            words = _top_words(cands)
        if piece is None and w <= min_width:
            undecided.append((a, b))
            done += w
        elif piece is not None:
            pa, pb = max(a, piece.lower), min(b, piece.upper)
            piece.lower, piece.upper = pa, pb
            pieces.append(piece)
            done += pb - pa
            # right part first on the stack so that the window is swept from left to right
            if pb < b:
                work.append((pb, b, words))
            if a < pa:
                work.append((a, pa, words))
        else:
            work.append((c, b, words))
            work.append((a, c, words))
        if progress:
            progress(float(done), float(total))
    undecided = _join_gaps(_merge(undecided), tol)
    pieces = _clip(pieces, undecided)
    proved = _merge([(p.lower, p.upper) for p in pieces if p.verdict == "proved"])
    refuted = _merge([(p.lower, p.upper) for p in pieces if p.verdict == "refuted"])
    widest = max((y - x for x, y in undecided), default=Fraction(0))
    if widest > tol and not partial:  # the tolerance bounds each crossing's gap
        partial, reason = True, f"an undecided interval of length {float(widest):.3g} exceeds the tolerance {float(tol):.3g}"
    pieces.sort(key=lambda p: p.lower)
    return SmoothnessRegion(fam, smoothness, (lo, hi), tol, theta, proved, refuted, undecided, pieces,
                            partial, reason, time.monotonic() - t0)


# ------------------------------------------------------------------------------------------------
# certificate steps (checked by subcert.certify.holder_interval, standard library only)
# ------------------------------------------------------------------------------------------------
def certificate_steps(region: SmoothnessRegion) -> list[dict]:
    """One step of kind "holder_interval" per decided piece: the family as exact polynomial data, the
    centre, radius and piece, and the polytope (verdict "below": ρ < θ, C^n) or the product with its
    characteristic-polynomial signs (verdict "above": ρ > θ, not C^n). Strings "p/q" only, no floats."""
    fam = region.family
    family = {
        "m": fam.m,
        "k": fam.k,
        "param": fam.param,
        "mask_numerators": [_coeffs(p) for p in fam.mask_num],
        "mask_denominator": _coeffs(fam.den),
    }
    steps = []
    for p in region.pieces:
        step = {
            "kind": "holder_interval",
            "family": family,
            "smoothness": region.smoothness,
            "centre": str(p.centre),
            "radius": str(p.radius),
            "lower": str(p.lower),
            "upper": str(p.upper),
        }
        if p.verdict == "proved":
            step["verdict"] = "below"
            step["polytope"] = {key: p.data[key] for key in
                                ("rho", "vertices", "basis", "beta", "combinations", "perturbation")}
        else:
            step["verdict"] = "above"
            step["product"] = {"word": p.data["product"], "matrix": p.data["matrix"],
                               "bracket": p.data["bracket"], "polynomials": p.data["polynomials"]}
        steps.append(step)
    return steps
