"""The structural quantities of a ``value`` claim — sigma_multiplicity, support, symmetry — decided exactly on the
scheme's analysis (or its member's, with ``at``). The checker computes each of them itself from the scheme file,
so their certificates carry no steps (a step would only restate the problem)."""

from __future__ import annotations

from dataclasses import replace

from ..model import Claim, Verdict
from ..quantities import QUANTITIES, value_count
from .common import proved, unproved

STRUCTURE = ("sigma_multiplicity", "support", "symmetry")


def check_structure(claim: Claim, an) -> Verdict:
    """A value claim of a quantity in :data:`STRUCTURE`, against the analysis ``an`` of the claim's scheme (of its
    member at ``at``): the verdict of the exact comparison.

    Proof of a confirmed or refuted verdict: a certificate without steps, bound to the claims and scheme files;
    the checker computes the quantity itself (docs/certificates.md, "value")."""
    q = claim.fields["quantity"]
    verdict = value_count(claim, an) if q == "sigma_multiplicity" else QUANTITIES[q](claim, an)
    if verdict.verdict in ("confirmed", "refuted"):
        return replace(verdict, proof=proved([], [claim.scheme]))
    return replace(verdict, proof=unproved(f"a {verdict.verdict} {q} has no certificate form (the checker decides "
                                           "it)"))
