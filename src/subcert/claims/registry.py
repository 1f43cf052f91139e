"""The registry of claim kinds: each check registers itself under its kind's name with :func:`kind`.

``KINDS`` maps a kind to its (required, optional) field names, ``CHECKS`` to its check, a function
``(Claim, Context) -> Verdict`` that returns the verdict with its certificate steps or the reason it has none
(``Verdict.proof``). The checks live in the kind modules of claims/kinds/; importing claims.checks imports them
all, so that both tables are complete.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Callable

from ..scheme.io import parse_point

KINDS: dict[str, tuple[set, set]] = {}
CHECKS: dict[str, Callable] = {}


def kind(name: str, required=(), optional=()):
    """Register the decorated check as the one of claim kind ``name``, with its field names; the check attaches
    to every verdict it returns its certificate steps or the reason it has none (a Proof)."""
    def deco(fn):
        KINDS[name] = (set(required), set(optional))
        CHECKS[name] = fn
        return fn
    return deco


def claim_point(ring, table, cid: str) -> dict[str, Fraction]:
    """The exact point of a claim's ``at`` table (values parsed exactly; InputError keyed ``<cid>.at``)."""
    return parse_point(ring, table, None, f"{cid}.at")
