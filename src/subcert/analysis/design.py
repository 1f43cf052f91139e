"""The design problem of a scheme with prescribed values of its basic limit function, exactly.

Unknowns and parameters live in one ring Q(b…, params…). The mask comes from an ansatz (e.g.
a(z) = z^f σ_m(z)^k B(z)/c with a palindromic B whose coefficients are unknowns). The conditions are the
lattice eigen-equations v_j = Σ_k a_k v_(m j + τT − kT) with v the prescribed values (zero where none is
prescribed) and the sum rules. A printed solution family is a set of relations var = expression; it is a
solution iff every condition vanishes identically after substituting the relations (exact).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from itertools import combinations
from typing import Mapping

from ..errors import DomainError
from ..exact.laurent import Laurent
from ..exact.ratfunc import RatFunc, Ring
from .limit import _nullspace_field, lattice_indices


@dataclass
class Design:
    ring: Ring
    m: int
    tau: Fraction
    mask: Laurent
    values: dict[int, RatFunc]  # lattice index j (x = j/T) -> prescribed φ(x)
    T: int

    def equations(self) -> list[RatFunc]:
        """The eigen-equations (one per lattice point inside the support) and the sum rules, as functions that
        must vanish."""
        first, last = self.mask.support()
        _, idx = lattice_indices(first, last, self.m, self.tau)
        coeffs = dict(zip(range(first, last + 1), self.mask.coefficients()))
        zero = RatFunc.const(self.ring, 0)
        v = lambda j: self.values.get(j, zero)  # noqa: E731
        tT = int(self.tau * self.T)
        eqs = []
        for j in idx:
            s = zero
            for k, a in coeffs.items():
                i = self.m * j + tT - k * self.T
                if i in self.values and not a.is_zero():
                    s = s + a * self.values[i]
            eqs.append(v(j) - s)
        for r in range(self.m):
            eqs.append(sum((a for k, a in coeffs.items() if (k - r) % self.m == 0), zero) - 1)
        return [e for e in eqs if not e.is_zero()]


def substitute_all(exprs: list[RatFunc], ring: Ring, relations: Mapping[str, RatFunc]) -> tuple[list[RatFunc], Ring]:
    """Substitute var = expr for each relation, into the ring of the remaining variables. An expression may use
    another relation's variable (b1 = 216 - b0 beside a relation for b0): it is resolved through that relation
    first. DomainError when the relations use one another in a cycle."""
    rel = resolved(ring, relations)
    target = ring.sub(p for p in ring.params if p not in rel)
    images = {k: lift_to_ring(v, target) for k, v in rel.items()}
    return [e.substitute(target, images) for e in exprs], target


def resolved(ring: Ring, relations: Mapping[str, RatFunc]) -> dict[str, RatFunc]:
    """The relations var = expr (in ``ring``) with every expression free of the relations' variables, each used
    one resolved through the relation for it; DomainError when they use one another in a cycle."""
    rel = {k: lift_to_ring(v, ring) for k, v in relations.items()}
    for _ in range(len(rel) + 1):
        if not any(not v.derivative(x).is_zero() for v in rel.values() for x in rel):
            return rel
        rel = {k: v.substitute(ring, {x: e for x, e in rel.items() if x != k}) for k, v in rel.items()}
    raise DomainError(f"the relations {', '.join(sorted(rel))} use one another in a cycle")


def lift_to_ring(r: RatFunc, target: Ring) -> RatFunc:
    """A RatFunc of a ring into ``target`` (variables by name; all must exist in target)."""
    return r.substitute(target, {})


def first_nonzero_point(exprs: list[RatFunc]) -> tuple[dict, RatFunc] | None:
    """An exact rational point where one of ``exprs`` is defined and nonzero (a witness), or None."""
    for e in exprs:
        if e.is_zero():
            continue
        ring = e.ring
        for i in range(1, 60):
            pt = {p: Fraction(i * (j + 3) + 2, 5 + 2 * j + i) for j, p in enumerate(ring.params)}
            try:
                val = e.value(pt)
            except Exception:
                continue
            if val != 0:
                return pt, e
    return None


def fix_one_relation(eqs: list[RatFunc], ring: Ring, relations: dict[str, RatFunc]) -> tuple[str, Fraction] | None:
    """If changing the constant of one relation var = c to another rational makes every equation vanish
    identically, return (var, new constant): the smallest change that repairs a printed family."""
    for var, val in relations.items():
        if not val.is_constant():
            continue
        rest = {k: v for k, v in relations.items() if k != var}
        sub, target = substitute_all(eqs, ring, rest)
        # every equation, as a polynomial in the other variables, has coefficients that are polynomials in var
        roots = None
        for e in sub:
            if e.is_zero():
                continue
            polys = _coefficients_in(e.num, target, var)
            for p in polys:
                rs = _rational_roots(p)
                if rs is not None:
                    roots = rs if roots is None else roots & rs
        for r in sorted(roots or set()):
            trial = dict(relations)
            trial[var] = RatFunc.const(ring, r)
            if all(x.is_zero() for x in substitute_all(eqs, ring, trial)[0]):
                return var, r
    return None


def solve_missing(eqs: list[RatFunc], ring: Ring, relations: dict[str, RatFunc], candidates: list[str],
                  max_size: int = 2) -> dict[str, RatFunc] | None:
    """Relations for a few unconstrained variables that make every equation vanish identically: the
    equations must be linear in them; the solution must be unique (exact Gauss–Jordan over the fraction field)."""
    sub, target = substitute_all(eqs, ring, relations)
    sub = [e for e in sub if not e.is_zero()]
    for size in range(1, max_size + 1):
        for S in combinations([c for c in candidates if c in target.params], size):
            sol = _linear_solve(sub, target, list(S))
            if sol is None:
                continue
            trial = dict(relations)
            trial.update({k: lift_to_ring(v, ring) for k, v in sol.items()})
            if all(x.is_zero() for x in substitute_all(eqs, ring, trial)[0]):
                return sol
    return None


def _linear_solve(eqs, ring: Ring, S: list[str]):
    rows = []
    for e in eqs:
        coeffs = [e.derivative(s) for s in S]
        for c in coeffs:
            if any(not c.derivative(s).is_zero() for s in S):
                return None  # not linear in S
        const = e.substitute(ring, {s: RatFunc.const(ring, 0) for s in S})
        rows.append(coeffs + [const])
    if not rows:
        return None
    basis = _nullspace_field(ring, rows)
    # solutions x of A x + d = 0  <->  nullspace vectors (x, 1) of [A | d]
    sols = [v for v in basis if not v[-1].is_zero()]
    if len(basis) != 1 or not sols:
        return None
    v = sols[0]
    return {s: v[i] / v[-1] for i, s in enumerate(S)}


def _coefficients_in(poly, ring: Ring, var: str):
    """poly as a polynomial in the variables other than var: its coefficients, univariate in var (as lists)."""
    vi = 1 + ring.params.index(var)
    groups: dict = {}
    for e, c in poly.to_dict().items():
        key = tuple(x for i, x in enumerate(e) if i != vi)
        groups.setdefault(key, {})[int(e[vi])] = c
    return [[g.get(d, 0) for d in range(max(g) + 1)] for g in groups.values()]


def _rational_roots(coeffs) -> set[Fraction]:
    from flint import fmpq_poly

    p = fmpq_poly(coeffs)
    if p.degree() <= 0:
        return set() if not p.is_zero() else None  # the zero polynomial constrains nothing
    return {Fraction(int(r.p), int(r.q)) for r, _ in p.roots()}
