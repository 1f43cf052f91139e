"""‖(1/m S_n)^L‖∞ exactly: at a rational point as a rational number, for a family as an explicit formula.

For an M-ary scheme with symbol c(z) (here M = m^L, c = Π_l a^(n)(z^(m^l))/m), the ∞-norm of the
subdivision operator is max over residues r mod M of Σ_j |c_(r+Mj)|. The shift z^k of the symbol only
permutes the residues, so it does not change the norm.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import lcm
from typing import Mapping

from flint import fmpq, fmpq_mpoly

from ..errors import DomainError, InputError
from ..exact.laurent import Laurent
from ..exact.ratfunc import RatFunc, Ring, pole_message


@dataclass(frozen=True)
class ResidueClass:
    """The coefficients c_(r+Mj) = N_j / den of one or more residues r with the same multiset of |N_j|."""

    residues: tuple[int, ...]
    numerators: tuple[fmpq_mpoly, ...]


@dataclass(frozen=True)
class NormFormula:
    """‖(1/m S_n)^L‖∞ = max over classes of Σ_j |N_j(p)| / |den(p)|, exactly, for every p with den(p) ≠ 0."""

    n: int
    L: int
    modulus: int
    ring: Ring
    den: fmpq_mpoly
    classes: tuple[ResidueClass, ...]

    def value(self, point: Mapping[str, fmpq] | None = None) -> fmpq:
        """The exact norm at a point fixing every parameter (no point needed without parameters)."""
        point = self.ring.point(point or {})
        d = _eval(self.ring, self.den, point)
        if d == 0:
            raise DomainError(pole_message(self.ring, self.den, point))
        best = fmpq(0)
        for cl in self.classes:
            s = sum((abs(_eval(self.ring, nj, point)) for nj in cl.numerators), fmpq(0))
            best = max(best, s)
        return best / abs(d)

    def class_sums(self, point: Mapping[str, fmpq] | None = None) -> list[fmpq]:
        """Σ_j |c_(r+Mj)| for each class, exactly."""
        point = self.ring.point(point or {})
        d = abs(_eval(self.ring, self.den, point))
        return [sum((abs(_eval(self.ring, nj, point)) for nj in cl.numerators), fmpq(0)) / d for cl in self.classes]

    def is_numeric(self) -> bool:
        return not self.ring.nparams

    def class_terms(self, cl: ResidueClass) -> list[RatFunc]:
        return [RatFunc(self.ring, nj, self.den) for nj in cl.numerators]

    def to_str(self) -> str:
        """The formula in the literature's notation: max{Σ|...|, ...}; constant classes as numbers."""
        if self.is_numeric():
            return str(self.value())
        parts = []
        for cl in self.classes:
            terms = self.class_terms(cl)
            if all(t.is_constant() for t in terms):
                parts.append(str(sum((abs(t.constant_value()) for t in terms), fmpq(0))))
            else:
                parts.append(" + ".join(f"|{t}|" for t in terms))
        return "max{" + ", ".join(parts) + "}"


Terms = tuple[tuple[tuple[int, ...], int], ...]  # ((parameter exponents, nonzero integer coefficient), ...), sorted


@dataclass(frozen=True)
class IntegerForm:
    """The norm formula as integers: D and every numerator multiplied by one positive integer (the lcm of
    their coefficient denominators), so every ratio Σ_j |N_j| / |D| is unchanged. ``numerators`` are the
    distinct nonzero numerators in order of first appearance; a class is the tuple of their indices, with
    repetition, in the order of its numerators."""

    params: tuple[str, ...]
    den: Terms
    numerators: tuple[Terms, ...]
    classes: tuple[tuple[int, ...], ...]


def common_denominator(polys) -> int:
    """The lcm of the denominators of every coefficient of ``polys`` (1 for none)."""
    d = 1
    for p in polys:
        for c in p.coeffs():
            d = lcm(d, int(fmpq(c).q))
    return d


def integer_terms(poly: fmpq_mpoly, scale: int) -> Terms:
    """scale·poly as sorted (parameter exponents, integer) pairs; ``scale`` must clear every denominator.
    InputError if poly involves z (a norm formula's polynomials are functions of the parameters only)."""
    terms = []
    for e, c in poly.to_dict().items():
        if e[0]:
            raise InputError("a norm numerator involves z")
        v = fmpq(c) * scale
        if v.q != 1:
            raise ValueError(f"the scale {scale} does not clear the denominator of {c}")
        if v != 0:
            terms.append((tuple(int(k) for k in e[1:]), int(v.p)))
    return tuple(sorted(terms))


_COUNT = {1: "one", 2: "two"}


def integer_form(f: NormFormula, nparams: int) -> IntegerForm:
    """The integer form of ``f``, exactly; InputError unless f has exactly ``nparams`` (1 or 2) free parameters,
    or when its denominator is zero."""
    if f.ring.nparams != nparams:
        word = _COUNT[nparams]
        raise InputError(f"a {word}-parameter region needs exactly {word} free parameter{'s' if nparams > 1 else ''}, "
                         f"not {list(f.ring.params)}")
    scale = common_denominator([f.den] + [nj for c in f.classes for nj in c.numerators])
    den = integer_terms(f.den, scale)
    if not den:
        raise InputError("the denominator of the norm formula is zero")
    numerators: list[Terms] = []
    index: dict[Terms, int] = {}
    classes = []
    for c in f.classes:
        row = []
        for nj in c.numerators:
            t = integer_terms(nj, scale)
            if not t:
                continue
            if t not in index:
                index[t] = len(numerators)
                numerators.append(t)
            row.append(index[t])
        classes.append(tuple(row))
    return IntegerForm(tuple(f.ring.params), den, tuple(numerators), tuple(classes))


def _eval(ring: Ring, poly: fmpq_mpoly, point: Mapping[str, fmpq]) -> fmpq:
    if poly.is_zero():
        return fmpq(0)
    if not ring.nparams:
        return ring.constant_value(poly)
    spec, sub = ring.specialize(poly, point)
    return sub.constant_value(spec)


def _canonical_key(d: dict) -> tuple:
    """A hashable key of ±N (N given by its term dictionary) with the sign fixed so that |N| is what counts:
    the lex-leading term (largest exponent tuple, as FLINT orders lex) is made positive."""
    lead = max(d)
    sign = -1 if d[lead] < 0 else 1
    # coefficients as integer pairs: hashing fmpq goes through fractions.Fraction and is slow
    return tuple(sorted((e, int(c.p) * sign, int(c.q)) for e, c in d.items()))


def norm_formula(B: Laurent, n: int, L: int, m: int) -> NormFormula:
    """The norm formula of the M-ary scheme with symbol B (M = m^L). Classes with the same multiset of
    |N_j| are merged (their sums are identical functions); classes whose coefficients vanish are dropped."""
    M = m**L
    by_residue: dict[int, list[tuple]] = {}
    for i, d in B.coefficient_dicts().items():
        by_residue.setdefault(i % M, []).append(_canonical_key(d))
    merged: dict[tuple, list[int]] = {}
    for r in sorted(by_residue):
        merged.setdefault(tuple(sorted(by_residue[r])), []).append(r)
    ctx = B.ring.ctx
    classes = tuple(ResidueClass(tuple(rs), tuple(ctx.from_dict({e: fmpq(p, q) for e, p, q in k}) for k in key))
                    for key, rs in merged.items())
    return NormFormula(n, L, M, B.ring, B.den, classes)
