"""The exact analysis of a scheme: one computation, rendered by the terminal, JSON and LaTeX views of views/
(which import this module; it imports none of them).

Every field is decided by exact arithmetic over Q or Q(params). For a family (parameters left free) the
answers hold generically, i.e. for every parameter point outside the listed exceptional sets and poles.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from flint import fmpq, fmpq_mpoly

from ..exact.ratfunc import RatFunc, to_fraction
from ..scheme.model import Scheme
from . import differences as D
from .limit import LatticeValues, interpolation_kind, is_interpolatory, lattice_values
from .norms import NormFormula, norm_formula
from .reproduction import falling

DEFAULT_MAX_L = 3


@dataclass(frozen=True)
class Exceptional:
    """Parameter points where a generic answer changes: where every polynomial of ``polynomials`` vanishes."""

    quantity: str
    generic: object
    changes_to: str
    polynomials: tuple[fmpq_mpoly, ...]
    common_factor: fmpq_mpoly | None


@dataclass
class Analysis:
    """Everything `subcert analyze` reports, exactly. See :func:`analyze` for the guarantees."""

    scheme: Scheme
    max_L: int
    support: tuple[int, int]
    a_at_1: RatFunc
    subsymbol_sums: list[RatFunc]  # Σ_j a_(r+mj) = a_r(1) for r = 0..m-1 (the sum rules: all equal 1)
    cyclotomic: dict[int, D.Multiplicity]
    sigma_multiplicity: int
    sum_rules: bool
    tau: RatFunc
    generation_degree: int
    reproduction_degree: int
    reproduction_conditions: list[tuple[int, RatFunc, RatFunc]]  # (k, a^(k)(1)/m, τ(τ-1)...(τ-k+1))
    symmetry: str
    norms: list[NormFormula]
    continuity_proved: int | None
    continuity_witness: tuple[int, int] | None  # (n+1, L) of the norm < 1 that proves C^n
    lattice: LatticeValues | None
    interpolatory: str
    interpolatory_reason: str
    exceptional: list[Exceptional] = field(default_factory=list)
    poles: list[fmpq_mpoly] = field(default_factory=list)

    @property
    def is_generic(self) -> bool:
        return self.scheme.is_parametric

    def norm(self, n: int, L: int) -> NormFormula:
        for f in self.norms:
            if f.n == n and f.L == L:
                return f
        raise KeyError((n, L))


def subsymbols(scheme: Scheme) -> list:
    """[a_0(z), ..., a_(m-1)(z)], a_r(z) = Σ_j a_(r+mj) z^j, exactly (None where a_r is zero)."""
    from ..exact.laurent import Laurent

    m = scheme.arity
    first, last = scheme.support()
    mask = dict(zip(range(first, last + 1), scheme.mask()))
    out = []
    for r in range(m):
        js = [(i - r) // m for i in mask if i % m == r and not mask[i].is_zero()]
        if not js:
            out.append(None)
            continue
        j0 = min(js)
        coeffs = [mask.get(r + m * j, RatFunc.const(scheme.ring, 0)) for j in range(j0, max(js) + 1)]
        out.append(Laurent.from_coefficients(scheme.ring, j0, coeffs))
    return out


def subsymbol_sums(scheme: Scheme) -> list[RatFunc]:
    """[a_0(1), ..., a_(m-1)(1)], a_r(z) = Σ_j a_(r+mj) z^j the sub-symbols, exactly."""
    m, ring = scheme.arity, scheme.ring
    acc = [ring.const(0) for _ in range(m)]
    for i, c in scheme.symbol.coefficient_numerators().items():
        acc[i % m] += c
    return [RatFunc(ring, x, scheme.symbol.den) for x in acc]


def _symmetry(scheme: Scheme) -> str:
    """'primal' / 'dual' if a_i = a_(f+l-i) identically (centre (f+l)/2 integer / half-integer), else 'none'."""
    nums = scheme.symbol.coefficient_numerators()
    f, l = scheme.support()
    for i, c in nums.items():
        other = nums.get(f + l - i)
        if other is None or other != c:
            return "none"
    return "primal" if (f + l) % 2 == 0 else "dual"


def _exceptional_from(quantity, generic, changes_to, polys) -> Exceptional | None:
    if not polys:
        return None
    g = polys[0]
    for p in polys[1:]:
        g = g.gcd(p)
    common = None if g.is_constant() or len(polys) == 1 else g
    return Exceptional(quantity, generic, changes_to, tuple(polys), common)


def analyze(scheme: Scheme, max_L: int = DEFAULT_MAX_L, max_n: int | None = None) -> Analysis:
    """Analyse ``scheme`` exactly.

    Guarantees (each exact; for a family, generically in the parameters):
    - sum_rules: a(1) = m and σ_m | a(z);  sigma_multiplicity: σ_m^k ‖ a(z); cyclotomic: Φ_d^(k_d) ‖ a(z);
    - tau = a'(1)/m; generation_degree = k − 1; reproduction_degree: the largest d ≤ k − 1 with
      a^(j)(1) = m τ(τ−1)…(τ−j+1) for j = 0..d (−1 if a(1) ≠ m);
    - norms: the exact ‖(1/m S_n)^L‖∞ for 1 ≤ n ≤ min(k, max_n), 1 ≤ L ≤ max_L;
    - continuity_proved (points only): the largest n with ‖(1/m S_(n+1))^L‖∞ < 1 for some L ≤ max_L, given
      the sum rules (Dyn's criterion: then the scheme is C^n); −1 if none;
    - interpolatory: 'primal'/'dual' iff φ(n) = δ_(n,0) on the exact lattice eigenvector; decided at a point
      only when C^0 is proved (else 'undetermined'); for a family, stated for the points where it converges.
    """
    m = scheme.arity
    sym = scheme.symbol
    support = sym.support()
    a1 = sym.value_at_one()
    cyc = D.cyclotomic_multiplicities(sym, m)
    k = D.sigma_multiplicity(cyc)
    sum_rules = k >= 1 and a1 == m
    tau = sym.derivative_at_one(1) / m
    gen = k - 1

    # reproduction (Conti–Hormann): requires generation of the same degree
    conds = []
    rep = -1
    for j in range(0, gen + 2):
        lhs = sym.derivative_at_one(j) / m
        rhs = falling(tau, j)
        conds.append((j, lhs, rhs))
        if lhs != rhs or j > gen:
            break
        rep = j
    if not sum_rules:
        rep = -1

    exceptional: list[Exceptional] = []
    poles: list[fmpq_mpoly] = []
    if scheme.is_parametric:
        poles = [f for f, _ in sym.den.factor()[1]] if not sym.den.is_constant() else []
        for d, mu in cyc.items():
            e = _exceptional_from(f"multiplicity of Phi_{d}", mu.k, f"at least {mu.k + 1}", mu.jump or ())
            if e:
                exceptional.append(e)
        if not (a1 == m):
            e = _exceptional_from("a(1) = m", False, "true", [(a1 - m).num])
            if e:
                exceptional.append(e)
        if sum_rules and rep < gen:
            j, lhs, rhs = conds[-1]
            e = _exceptional_from("reproduction_degree", rep, f"at least {rep + 1}", [(lhs - rhs).num])
            if e:
                exceptional.append(e)

    # norms of the difference schemes
    top = k if max_n is None else min(k, max_n)
    norms: list[NormFormula] = [f for n in range(1, top + 1) for f in difference_norms(sym, m, n, max_L)]

    cont, witness = None, None
    if not scheme.is_parametric:
        cont = -1
        if sum_rules:
            for f in norms:
                if f.value() < 1 and f.n - 1 > cont:
                    cont, witness = f.n - 1, (f.n, f.L)

    lattice, interp, reason = _interpolation(scheme, sum_rules, tau, cont)
    return Analysis(scheme, max_L, support, a1, subsymbol_sums(scheme), cyc, k, sum_rules, tau, gen, rep, conds, _symmetry(scheme),
                    norms, cont, witness, lattice, interp, reason, exceptional, poles)


def difference_norms(sym, m: int, n: int, max_L: int) -> list[NormFormula]:
    """[the exact norm formula of (1/m S_n)^L for L = 1..max_L] (σ_m^n must divide the symbol); ResourceError
    before an iterated mask would exceed its term limit."""
    b = D.difference_symbol(sym, m, n).scale(fmpq(1, m))
    return [norm_formula(B, n, L, m) for L, B in enumerate(D.iterated_symbols(b, m, max_L), start=1)]


def _interpolation(scheme: Scheme, sum_rules: bool, tau: RatFunc, cont: int | None):
    if not sum_rules:
        return None, "no", "the sum rules fail, so the scheme does not converge"
    if not tau.is_constant():
        return None, "undetermined", "tau depends on the parameters, so the lattice (1/T)Z is not fixed"
    t = to_fraction(tau.constant_value())
    lv = lattice_values(scheme, t)
    ok = is_interpolatory(lv)
    if ok is None:
        why = ("the eigenvalue 1 of the lattice matrix has multiplicity %d" % lv.nullity) if lv.nullity != 1 \
            else "the eigenvector cannot be normalised by the partition of unity"
        return lv, "undetermined", why
    if cont is not None and cont < 0:
        return lv, "undetermined", "C^0 is not proved, so the eigenvector need not be values of a limit function"
    kind = interpolation_kind(t) if ok else "no"
    where = "wherever the scheme is C^0" if scheme.is_parametric else "C^0 is proved"
    reason = (f"phi(n) = delta(n,0) on the exact eigenvector ({where}), tau = {t}" if ok
              else f"phi(n) != delta(n,0) on the exact eigenvector ({where})")
    return lv, kind, reason
