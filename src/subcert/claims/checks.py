"""The audit's shared Context of cached computations, and the complete registry of claim checks.

Every claim kind lives in claims/kinds/, whose checks return their verdict with its certificate steps; this
module holds the Context they share (analyses, effective parameters, exact regions, Hölder bounds, built
designs) and imports claims/kinds/, so that the registry (claims/registry.py) is complete once it is imported.
"""

from __future__ import annotations

from fractions import Fraction

from ..analysis import analyze
from ..analysis.design import Design
from ..analysis.effective import effective_parameters
from ..analysis.region1d import criterion_region
from ..analysis.regularity import holder_exponent
from ..errors import InputError
from ..exact import expr as _expr
from ..exact.laurent import Laurent
from ..exact.ratfunc import RatFunc, Ring
from ..scheme.model import Scheme
from .model import Claim
from . import kinds  # importing the package registers its kinds
from .registry import CHECKS, KINDS

# What the audit reads from here: the registry, complete once this module is imported (every kind of
# claims/kinds/), and the audit's shared Context.
__all__ = ["CHECKS", "KINDS", "Context", "kinds"]


class Context:
    """Shared, cached computations of one audit (analyses, effective parameters, exact regions)."""

    def __init__(self, schemes: dict[str, Scheme], designs: dict[str, dict] | None = None):
        self.schemes = schemes
        self.designs = designs or {}
        self._design: dict = {}
        self._an: dict = {}
        self._eff: dict = {}
        self._reg: dict = {}
        self._holder: dict = {}
        self._an_reduced: dict = {}

    def scheme(self, claim: Claim) -> Scheme:
        if claim.scheme is None:
            raise InputError("this claim kind needs a 'scheme'", key=f"{claim.id}.scheme")
        return self.schemes[claim.scheme]

    def analysis(self, sid: str, at: dict | None = None, max_L: int = 1, max_n: int | None = None):
        key = (sid, tuple(sorted((at or {}).items())), max_L, max_n)
        if key not in self._an:
            s = self.schemes[sid]
            self._an[key] = analyze(s.at(at) if at else s, max_L=max_L, max_n=max_n)
        return self._an[key]

    def interpolation_analysis(self, sid: str):
        """The analysis an interpolatory claim rests on: the lattice values of phi and, for a scheme without
        parameters, C^0 by ||(1/m S_1)^L|| < 1 for some L <= 3 with m^L <= 256 (the powers a certificate's norm
        step is written for); a family's lattice values are stated where it converges."""
        s = self.schemes[sid]
        L = 1
        while not s.is_parametric and L < 3 and s.arity ** (L + 1) <= 256:
            L += 1
        return self.analysis(sid, max_L=L, max_n=0 if s.is_parametric else 1)

    def effective(self, sid: str):
        if sid not in self._eff:
            self._eff[sid] = effective_parameters(self.schemes[sid])
        return self._eff[sid]

    def design(self, did: str):
        """The design problem of a claims file's [[design]] table, built exactly (cached)."""
        if did not in self._design:
            self._design[did] = _build_design(self.designs[did], did)
        return self._design[did]

    def holder(self, sid: str, at: dict):
        """Certified Hölder bounds of the member at the exact point ``at`` (cached)."""
        key = (sid, tuple(sorted((k, Fraction(v)) for k, v in at.items())))
        if key not in self._holder:
            self._holder[key] = holder_exponent(self.schemes[sid].at(at) if at else self.schemes[sid])
        return self._holder[key]

    def t_region(self, sid: str, n: int, L: int):
        """The exact criterion region ‖(1/m S_n)^L‖ < 1 in the invariant t of a rank-1 pencil family."""
        key = (sid, n, L)
        if key not in self._reg:
            f = self._reduced_analysis(sid, n, L).norm(n, L)
            self._reg[key] = (criterion_region(f), f)
        return self._reg[key]

    def _reduced_analysis(self, sid: str, n: int, L: int):
        """An analysis of the reduced family (in t) with norms up to (n, L): a cached one when it has them, else
        a new one up to L and up to the largest n asked so far for this family (a claims file asks for the
        orders at L = 1 first, then each order at larger L: one analysis per larger L serves them all)."""
        have = self._an_reduced.setdefault(sid, [])
        for an_n, an_L, an in have:
            if an_n >= n and an_L >= L:
                return an
        top = max([n] + [an_n for an_n, _, _ in have])
        an = analyze(self.effective(sid).reduced, max_L=L, max_n=top)
        have.append((top, L, an))
        return an


def _build_design(d: dict, did: str):
    """(Design, eliminations) of a [[design]] table: the ansatz with the eliminated unknowns substituted, the
    prescribed values at j (x = j/T) and at -j; InputError keyed by the design for a value off the lattice."""
    names = [str(x) for x in d["unknowns"]] + [str(x) for x in d["parameters"]]
    full = Ring(tuple(names))
    ring = Ring(tuple(n for n in names if n not in d.get("eliminate", {})))  # eliminated unknowns are gone
    elim = {k: RatFunc.parse(ring, str(v), allow_z=False) for k, v in d.get("eliminate", {}).items()}
    mask_rf = RatFunc.parse(full, str(d["ansatz"])).substitute(ring, elim)
    mask = Laurent.from_ratfunc(mask_rf)
    tau = _expr.constant(str(d["tau"]))
    T = int(d["T"])
    values = {}
    for x, e in d["values"].items():
        q = _expr.constant(str(x))
        j = q * T
        if j.denominator != 1:
            raise InputError(f"{x} is not on the lattice (1/{T})Z", key=f"design {did}.values")
        v = RatFunc.parse(ring, str(e), allow_z=False)
        values[int(j)] = v
        values[-int(j)] = v  # symmetric prescription, as printed: phi(k/2) for k and -k
    return Design(ring, int(d["arity"]), tau, mask, values, T), elim
