"""The structural quantities of a ``value`` claim — sigma_multiplicity, support, symmetry — decided exactly on the
scheme's analysis (or its member's, with ``at``), with the steps that state the true value built from the same
analysed scheme."""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction

from ...certify import writer as W
from ..model import Claim, Verdict
from ..quantities import QUANTITIES, value_count
from .common import fam_or_mask, poly_dict, probe_point, proved, unproved, witness

STRUCTURE = ("sigma_multiplicity", "support", "symmetry")
SYMMETRY_CODE = {"none": 0, "primal": 1, "dual": 2}  # docs/certificates.md: the encoding of a stated value


def check_structure(claim: Claim, an) -> Verdict:
    """A value claim of a quantity in :data:`STRUCTURE`, against the analysis ``an`` of the claim's scheme (of its
    member at ``at``): the verdict of the exact comparison, carrying its steps.

    Proof: sigma_multiplicity k, σ_m^k divides the mask and σ_m^(k+1) does not (at a rational point of a family);
    support [f, l], the refinement rules of exactly a_f..a_l (ends nonzero); symmetry primal/dual,
    z^s a(1/z) = a(z) for the mask a_0..a_s. The checker computes each quantity itself. A refutation states the
    true value (as confirmed) and a witness 'printed = true' expecting fails."""
    q = claim.fields["quantity"]
    verdict = value_count(claim, an) if q == "sigma_multiplicity" else QUANTITIES[q](claim, an)
    s = an.scheme
    if verdict.verdict == "refuted":
        proof = _refuted(claim, verdict, s)
    elif verdict.verdict != "confirmed":
        proof = unproved(f"a {verdict.verdict} {q} has no certificate form (the checker decides it)")
    else:
        proof = _steps(claim, s, claim.fields["expected"])
    return replace(verdict, proof=proof)


def _encoded(q, v) -> dict:
    """sigma_multiplicity k -> k; support [f, l] -> f + l x; symmetry none/primal/dual -> 0/1/2 (polynomials in x)."""
    vals = [int(v)] if q == "sigma_multiplicity" else [int(x) for x in v] if q == "support" else [SYMMETRY_CODE[v]]
    return {(e,): Fraction(c) for e, c in enumerate(vals) if c}


def _refuted(claim, verdict, s):
    """A refuted sigma_multiplicity / support / symmetry: the steps of the true value (as for a confirmed print of
    it, where it has a holding form) and a witness 'printed = true' (a polynomial identity in x of the encoded
    values, expecting fails), which the checker binds to the printed value and to the value it computes. The
    true value is the one the verdict computed (its evidence)."""
    q = claim.fields["quantity"]
    true = verdict.evidence["computed"]
    printed = claim.fields["expected"]
    if q == "symmetry" and printed not in SYMMETRY_CODE:
        return unproved(f"the printed symmetry {printed!r} is none of {sorted(SYMMETRY_CODE)}")
    if (q, true) == ("symmetry", "none"):
        is_fam, obj, _ = fam_or_mask(s)
        made = proved([witness(_reversal_identity(is_fam, obj, list(obj.numerators if is_fam else obj), "fails"))],
                      [claim.scheme])
    else:
        made = _steps(claim, s, true)
    if made.reason is not None:
        return made
    wit = W.polynomial_identity_step(["x"], [[_encoded(q, printed)]], [[_encoded(q, true)]], expect="fails")
    wit["note"] = (f"printed {q} {printed} = true {q} {true}, encoded as polynomials in x (sigma_multiplicity k: k; "
                   "support [f, l]: f + l x; symmetry none/primal/dual: 0/1/2): false")
    return proved(list(made.steps) + [witness(wit)], made.schemes)


def _steps(claim, s, value):
    """The holding steps stating the structural quantity ``value`` (see check_structure)."""
    q, m = claim.fields["quantity"], s.arity
    is_fam, obj, shift = fam_or_mask(s)
    if q == "sigma_multiplicity":
        k = int(value)
        if not is_fam:
            return proved([W.divides_step(obj, m, k), W.not_divides_step(obj, m, k + 1)], [claim.scheme])
        pt = next((probe_point(obj.vars, i) for i in range(8) if _divides_at(obj, m, k + 1, i) is False), None)
        steps = [W.family_divides_step(obj, m, k)] if k else []
        return proved(steps + [W.not_divides_step(obj, m, k + 1, point=pt)], [claim.scheme]) if pt else \
            unproved("no rational point where sigma_m^(k+1) does not divide the member")
    N = [c for c in (obj.numerators if is_fam else obj)]
    if q == "support":
        idx = range(shift, shift + len(N))
        rules = [(r, [(i, (r - i) // m) for i in idx if (r - i) % m == 0]) for r in range(m)]
        return proved([W.refinement_rules_step(obj, m, rules, shift)], [claim.scheme])
    if value == "none":
        return unproved("an asymmetric mask has no step form that holds")
    return proved([_reversal_identity(is_fam, obj, N)], [claim.scheme])


def _reversal_identity(is_fam, obj, N, expect="holds"):
    """z^s a(1/z) = a(z) for the mask a_0..a_s (a polynomial identity over z and the parameters)."""
    vars_ = ["z", *(obj.vars if is_fam else ())]
    nv = len(vars_) - 1
    terms = [({(0,) * nv: c} if not is_fam else poly_dict(c)) for c in N]
    lhs = {(len(N) - 1 - i,) + e: c for i, t in enumerate(terms) for e, c in t.items()}
    rhs = {(i,) + e: c for i, t in enumerate(terms) for e, c in t.items()}
    step = W.polynomial_identity_step(vars_, [[lhs]], [[rhs]], expect=expect)
    step["note"] = ("z^s a(1/z) = a(z) for the mask a_0..a_s (shift removed): a_i = a_(s-i), the mask is symmetric"
                    + (" -- false: the mask is not symmetric" if expect == "fails" else ""))
    return step


def _divides_at(fam, m, n, i):
    """Whether σ_m^n divides the member of ``fam`` at the i-th probe point (None at a pole)."""
    pt = probe_point(fam.vars, i)
    try:
        W.divides_step(fam, m, n, point=pt)
        return True
    except ValueError:
        try:
            W.not_divides_step(fam, m, n, point=pt)
            return False
        except (ValueError, ZeroDivisionError):
            return None
    except ZeroDivisionError:
        return None
