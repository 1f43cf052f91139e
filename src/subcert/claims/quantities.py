"""More quantities of the ``value`` claim kind, as papers state them: the support of the mask, its symmetry,
the approximation order.

``value`` claims with ``quantity =``

- ``"support"``, ``expected = [first, last]``: the first and last index with a_i ≠ 0 (for a family: of the
  symbol over Q(parameters), i.e. generically; single members can have a smaller support);
- ``"symmetry"``, ``expected = "primal" | "dual" | "none"``: a_i = a_(f+l−i) identically, with the centre
  (f + l)/2 an integer (primal) or a half-integer (dual), or no such symmetry (see docs/conventions.md);
- ``"approximation_order"``, ``expected = d + 1``: the order of polynomial reproduction as the literature
  counts it — a scheme that reproduces polynomials of degree d (Conti–Hormann) has approximation order d + 1
  ("fourth-order accuracy" is reproduction of cubics); a scheme that reproduces no polynomial has order 0.

Guarantees: each verdict compares the printed value with the exact one of :func:`subcert.analysis.analyze`
(exact division by σ_m, exact derivative conditions); a refuted verdict on a family carries an exact
rational point where the member has the same exact value, not the printed one. Integers may be written as
strings (``expected = "3"``, ``["-3", "3"]``); anything else that is not an integer is an InputError.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any, Callable

from ..analysis import analyze
from ..analysis.design import first_nonzero_point
from ..errors import DomainError, InputError
from .model import Claim, Verdict


def as_int(value: Any, key: str) -> int:
    """An integer field, written as an integer or as a string of one (``"3"``, ``"-2"``); InputError else."""
    if isinstance(value, bool):
        raise InputError(f"expected an integer, got {value!r}", key=key)
    if isinstance(value, int):
        return value
    if isinstance(value, str) and value.strip().lstrip("+-").isdigit():
        return int(value.strip())
    raise InputError(f"expected an integer, got {value!r}", key=key)


def _member_witness(an, value_of: Callable, printed) -> dict | None:
    """An exact point of a family where the member's value is the generic one and differs from ``printed``."""
    s = an.scheme
    if not s.is_parametric:
        return None
    for i in range(1, 30):
        pt = {p: Fraction(i * (j + 2) + 1, 7 + 3 * j + i) for j, p in enumerate(s.params)}
        try:
            member = analyze(s.at(pt), max_L=1, max_n=0)
        except (DomainError, InputError):
            continue
        v = value_of(member)
        if v == value_of(an) and v != printed:
            return {"counterexample": {k: str(x) for k, x in pt.items()}, "value": _json(v)}
    return None


def _json(v):
    return list(v) if isinstance(v, tuple) else v


def _decide(claim: Claim, an, name: str, value_of: Callable, printed) -> Verdict:
    got = value_of(an)
    generic = " (generically)" if an.scheme.is_parametric else ""
    if got == printed:
        return Verdict("confirmed", f"{name} = {_show(got)} exactly{generic}", {"computed": _json(got)})
    ev: dict[str, Any] = {"computed": _json(got)}
    w = _member_witness(an, value_of, printed)
    if w:
        ev.update(w)
    return Verdict("refuted", f"{name} = {_show(got)} exactly{generic}, not {_show(printed)}", ev)


def _show(v) -> str:
    return f"[{v[0]}, {v[1]}]" if isinstance(v, tuple) else str(v)


def value_support(claim: Claim, an) -> Verdict:
    e = claim.fields["expected"]
    key = f"{claim.id}.expected"
    if not isinstance(e, (list, tuple)) or len(e) != 2:
        raise InputError("the support is written [first, last]", key=key)
    printed = (as_int(e[0], key), as_int(e[1], key))
    if printed[0] > printed[1]:
        raise InputError("the support [first, last] needs first <= last", key=key)
    return _decide(claim, an, "the support of the mask", lambda a: tuple(a.scheme.support()), printed)


def value_symmetry(claim: Claim, an) -> Verdict:
    e = claim.fields["expected"]
    if e not in ("primal", "dual", "none"):
        raise InputError(f"the symmetry is 'primal', 'dual' or 'none', got {e!r}", key=f"{claim.id}.expected")
    return _decide(claim, an, "the symmetry of the mask", lambda a: a.symmetry, e)


def value_approximation_order(claim: Claim, an) -> Verdict:
    printed = as_int(claim.fields["expected"], f"{claim.id}.expected")
    return _decide(claim, an, "the approximation order (reproduction degree + 1)",
                   lambda a: max(a.reproduction_degree, -1) + 1, printed)


def value_count(claim: Claim, an) -> Verdict:
    """generation_degree, reproduction_degree, sigma_multiplicity or sum_rules (the claim's ``quantity``) of the
    analysis ``an`` against the printed integer; refuted on a family with an exact rational point where the
    member's value is not the printed one, where one of the points tried has it."""
    q = claim.fields["quantity"]
    ring = an.scheme.ring
    got = getattr(an, q)
    exp = claim.fields["expected"]
    if got == exp:
        return Verdict("confirmed", f"{q} = {got} exactly" + (" (generically)" if ring.nparams else ""),
                       {"computed": got})
    ev: dict[str, Any] = {"computed": got}
    if ring.nparams:  # an exact point where the value is not the printed one
        for i in range(1, 30):
            pt = {p: Fraction(i * (j + 2) + 1, 7 + 3 * j + i) for j, p in enumerate(ring.params)}
            try:
                v = getattr(analyze(an.scheme.at(pt), max_L=1, max_n=0), q)
            except DomainError:
                continue
            if v != exp:
                ev["counterexample"] = {k: str(x) for k, x in pt.items()}
                ev["value"] = v
                break
    return Verdict("refuted", f"{q} = {got} exactly" + (" (generically)" if ring.nparams else "") + f", not {exp}",
                   ev)


def witness_point(ring, diff) -> dict[str, Fraction] | None:
    """A rational point where the rational function ``diff`` is defined and nonzero ({} without parameters), or
    None."""
    if not ring.nparams:
        return {}
    found = first_nonzero_point([diff])
    return None if found is None else found[0]


QUANTITIES: dict[str, Callable[[Claim, Any], Verdict]] = {
    "support": value_support,
    "symmetry": value_symmetry,
    "approximation_order": value_approximation_order,
}
