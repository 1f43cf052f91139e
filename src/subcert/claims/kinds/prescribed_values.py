"""The ``prescribed_values`` kind: are the values a [[design]] table prescribes, with the printed relations
substituted, the values of phi of the resulting scheme (its exact lattice eigenvector)? A refutation is certified
by that eigenvector (limit_values with a C^0 proof) and the first lattice point where the comparison failed."""

from __future__ import annotations

from fractions import Fraction

from ...analysis.design import substitute_all
from ...certify import writer as W
from ...exact.ratfunc import RatFunc
from ..model import Claim, Verdict
from ..registry import kind
from .common import F, first_point, proved, unproved, witness
from .lattice import convergent_lattice


@kind("prescribed_values", required={"design", "relations"})
def check_prescribed_values(claim: Claim, ctx) -> Verdict:
    """Are the prescribed values the values of φ of the resulting scheme (the exact lattice eigenvector)?

    Proof, refuted (a family): phi's lattice values (limit_values) with a C^0 convergence proof at its rank point,
    and, at the first lattice point where the prescribed value differs from phi, the polynomial identity
    prescribed x E = P_x x Dp expecting fails (E the step's common denominator, P_x phi's numerator there).
    A confirmed verdict has no certificate form yet (nor a refutation of a scheme without parameters); an
    undetermined one certifies nothing."""
    design, _ = ctx.design(claim.fields["design"])
    s = ctx.scheme(claim)
    an = ctx.analysis(claim.scheme, max_L=1, max_n=0)
    lv = an.lattice
    if lv is None or lv.values is None:
        return Verdict("undetermined", "the lattice eigenvector is not determined", {},
                       proof=unproved("the verdict is undetermined: nothing was computed to certify"))
    rel = {k: RatFunc.parse(design.ring, str(v), allow_z=False) for k, v in claim.fields["relations"].items()}
    ratios = {}
    mismatch = None
    for j, phi in zip(lv.indices, lv.values):
        pv = design.values.get(j, RatFunc.const(design.ring, 0))
        (pv_s,), target = substitute_all([pv], design.ring, rel)
        used = {target.params[i - 1] for mono in list(pv_s.num.monoms()) + list(pv_s.den.monoms())
                for i, e in enumerate(mono) if i and e}
        if not used <= set(s.ring.params):
            return Verdict("undetermined", "the prescribed values involve variables the scheme does not have", {},
                           proof=unproved("the verdict is undetermined: nothing was computed to certify"))
        pv_s = pv_s.substitute(s.ring, {})
        if not phi.is_zero():
            ratios[str(Fraction(j, lv.T))] = str(pv_s / phi)
        if pv_s != phi and mismatch is None:
            mismatch = (j, pv_s, phi)
    ev = {"prescribed_over_actual": ratios}
    if mismatch is None:
        return Verdict("confirmed", "the prescribed values are exactly the values of phi on the lattice", ev,
                       proof=unproved("a confirmed prescribed_values has no certificate form yet"))
    j, pv, phi = mismatch
    w = first_point(pv - phi)
    if w:
        ev["counterexample"], ev["value"] = w
    uniq = set(ratios.values())
    how = f"; prescribed = ({uniq.pop()}) * phi at every lattice point" if len(uniq) == 1 else ""
    return Verdict("refuted", f"at x = {Fraction(j, lv.T)} the prescribed value is {pv}, phi is {phi}{how}", ev,
                   proof=_refuted(claim, s, an, Fraction(j, lv.T), pv))


def _refuted(claim, s, an, x: Fraction, pv):
    """[limit_values, C^0 norm, prescribed(x) != phi(x) expecting fails] (see check_prescribed_values)."""
    if not s.is_parametric:
        return unproved("only families are handled")
    lattice = convergent_lattice(s, an)
    if isinstance(lattice, str):
        return unproved(lattice)
    step = lattice[0]
    fam, _ = W.family_from_laurent(s.symbol)
    E = {tuple(e): F(c) for c, e in step["denominator"]}
    Px = {Fraction(v): {tuple(e): F(c) for c, e in p} for v, p in step["values"]}
    n_, d_ = W.exponents_over(pv.num, fam.vars), W.exponents_over(pv.den, fam.vars)
    ident = W.polynomial_identity_step(list(fam.vars), [[n_, E]], [[Px.get(x, {}), d_]], expect="fails")
    ident["note"] = (f"at x = {x}: the prescribed value Np/Dp = {pv} times the common denominator E "
                     f"of the limit_values step differs from phi's numerator P_x times Dp, so prescribed != phi(x)")
    return proved(lattice + [witness(ident)], [claim.scheme])
