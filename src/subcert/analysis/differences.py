"""Sum rules, cyclotomic multiplicities, difference schemes and their iterates, exactly.

Values "at the m-th roots of unity" are never computed with complex numbers: a(ζ) = 0 for every primitive
d-th root ζ is the statement Φ_d | a, decided by exact division with remainder.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb
from typing import Sequence, TypeVar

from flint import fmpq_mpoly

from ..errors import DomainError, ResourceError
from ..exact.laurent import Laurent
from ..exact.ratfunc import Ring, divisors_gt1

T = TypeVar("T")

MAX_TERMS = 3_000_000  # estimated terms of an iterated mask before we refuse (memory)


@dataclass(frozen=True)
class Multiplicity:
    """Φ^k ‖ a generically. ``jump`` lists the polynomials in the parameters whose common zeros are
    exactly the points where the multiplicity exceeds k (empty tuple: nowhere; None: no parameters)."""

    divisor: str
    k: int
    jump: tuple[fmpq_mpoly, ...] | None


def multiplicity(sym: Laurent, divisor: fmpq_mpoly, label: str) -> Multiplicity:
    """The multiplicity of the monic polynomial ``divisor`` (in z only) in the numerator of ``sym``.

    Guarantee: divisor^k divides a(z) identically in the parameters and divisor^(k+1) does not; at a
    parameter point p (not a pole) divisor^(k+1) | a_p iff every polynomial of ``jump`` vanishes at p.
    """
    num, k = sym.num, 0
    while True:
        q, r = divmod(num, divisor)
        if not r.is_zero():
            break
        num, k = q, k + 1
    return Multiplicity(label, k, _jump_conditions(sym.ring, r))


def _z_groups(poly: fmpq_mpoly) -> dict[int, dict]:
    """{i: the term dictionary of the coefficient of z^i (its z-exponent set to 0)} of a polynomial in (z, params)."""
    groups: dict[int, dict] = {}
    for e, c in poly.to_dict().items():
        groups.setdefault(e[0], {})[(0,) + tuple(e[1:])] = c
    return groups


def _jump_conditions(ring: Ring, r: fmpq_mpoly):
    """The z-coefficients of a remainder, as polynomials in the parameters (None if there are none)."""
    if not ring.nparams:
        return None
    polys = [ring.from_dict(d) for _, d in sorted(_z_groups(r).items())]
    if any(p.is_constant() for p in polys):
        return ()  # a nonzero constant never vanishes
    return tuple(polys)


def cyclotomic_multiplicities(sym: Laurent, m: int) -> dict[int, Multiplicity]:
    """{d: multiplicity of Φ_d in a(z)} for every divisor d > 1 of m."""
    return {d: multiplicity(sym, sym.ring.cyclotomic(d), f"Phi_{d}") for d in divisors_gt1(m)}


def sigma_multiplicity(mults: dict[int, Multiplicity]) -> int:
    """The multiplicity of σ_m = Π_{d|m, d>1} Φ_d: σ_m is squarefree, so it is the least Φ_d multiplicity."""
    return min(x.k for x in mults.values())


def divide_sigma(coeffs: Sequence[T], m: int, times: int | None = None) -> tuple[list[T], int]:
    """(q, k): Σ coeffs[i] z^i = σ_m(z)^k Σ q[i] z^i exactly, k as large as possible (at most ``times``), where
    σ_m(z) = 1 + z + … + z^(m−1) and the coefficients lie in any exact ring (fmpq, fmpq_poly in a parameter,
    fmpq_mpoly). σ_m is monic with integer coefficients, so the long division needs no inverse: it is exact.
    ValueError for the zero polynomial (every power of σ_m divides it)."""
    c = list(coeffs)
    while c and c[-1] == 0:
        c.pop()
    if not c:
        raise ValueError("the zero polynomial: every power of sigma_m divides it")
    k = 0
    while (times is None or k < times) and len(c) >= m:
        rem = list(c)
        q = [rem[0] - rem[0]] * (len(c) - m + 1)
        for j in range(len(q) - 1, -1, -1):
            lead = q[j] = rem[j + m - 1]
            if lead != 0:
                for t in range(m):
                    rem[j + t] = rem[j + t] - lead
        if any(x != 0 for x in rem[: m - 1]):
            break
        c, k = q, k + 1
    return c, k


def difference_symbol(sym: Laurent, m: int, n: int) -> Laurent:
    """a^(n)(z) = (m z / σ_m(z))^n a(z), the symbol of the n-th difference scheme S_n.

    Raises DomainError when σ_m^n does not divide a(z) (S_n does not exist).
    """
    ring = sym.ring
    groups = _z_groups(sym.num)
    coeffs = [ring.from_dict(groups.get(i, {})) for i in range(max(groups) + 1)] if groups else []
    if not coeffs or n == 0:
        return sym
    q, k = divide_sigma(coeffs, m, n)
    if k < n:
        raise DomainError(f"S_{n} does not exist: sigma_{m}(z)^{k + 1} does not divide a(z)")
    num = ring.from_dict({(i,) + e[1:]: v * m**n for i, c in enumerate(q) for e, v in c.to_dict().items()})
    return Laurent(ring, num, sym.shift + n, sym.den)


def estimate_terms(b: Laurent, m: int, L: int) -> int:
    """An upper estimate of the number of terms of Π_{l<L} b(z^(m^l)) (to refuse what exhausts memory)."""
    length = b.degree_z() * (m**L - 1) // (m - 1) + 1
    k = b.ring.nparams
    if not k:
        return length
    dp = max(sum(e[1:]) for e in b.num.monoms())
    return length * comb(L * dp + k, k)


def iterated_symbols(b: Laurent, m: int, max_L: int, limit: int = MAX_TERMS) -> list[Laurent]:
    """[B_1, ..., B_maxL], B_L = Π_{l=0}^{L-1} b(z^(m^l)): the symbol of the L-th power of the m-ary scheme
    with symbol b, an m^L-ary scheme. Raises ResourceError before a product would exceed ``limit`` terms."""
    out: list[Laurent] = []
    acc = None
    for L in range(1, max_L + 1):
        est = estimate_terms(b, m, L)
        if est > limit:
            raise ResourceError(
                f"L = {L} is too large: the iterated mask would have about {est:,} terms "
                f"(limit {limit:,}); use a smaller --max-L"
            )
        factor = b.inflate(m ** (L - 1))
        acc = factor if acc is None else acc * factor
        out.append(acc)
    return out
