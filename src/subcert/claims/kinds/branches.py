"""The printed sets of the region-like claim kinds (region, boundary, smoothness): branches of conditions, a
conjunction of constant bounds on one parameter as exact numbers, and the line of a printed bound."""

from __future__ import annotations

from ...errors import InputError
from ...exact import expr as _expr
from ..conditions import parse_conditions
from ..lines import Line, quadratic_number, read_line_tree
from ..model import Claim


def claim_branches(claim: Claim, names) -> list[list]:
    """The printed set of a region-like claim (``condition``, or ``any_of`` a list of them) as a list of branches,
    each a list of parsed conditions on ``names``."""
    f = claim.fields
    if "any_of" in f:
        groups = f["any_of"]
    elif "condition" in f:
        groups = [f["condition"]]
    else:
        raise InputError("a region needs 'condition' or 'any_of'", key=claim.id)
    out = []
    for g in groups:
        conds = []
        for c in g:
            conds.extend(parse_conditions(str(c), names))
        out.append(conds)
    return out


def line_of(tree, x) -> Line:
    """The line of a printed bound's expression tree in x (claims.lines)."""
    return read_line_tree(tree, x)


def printed_interval(conds, p: str, cid: str):
    """A printed conjunction of constant bounds on the one parameter p as (lo, hi): exact numbers of degree
    <= 2, None for a missing side. InputError for a condition that is not a constant bound on p."""
    return printed_bounds(conds, p, cid)[:2]


def printed_bounds(conds, p: str, cid: str):
    """(lo, hi, lo_closed, hi_closed): ``printed_interval`` with whether each binding bound is non-strict (<=, >=):
    the printed set then holds that end."""
    lo = hi = None
    lo_closed = hi_closed = False
    for c in conds:
        if c.lhs == ("name", p) and p not in _expr.names_in(c.rhs):
            bound, is_upper = c.rhs, c.op in ("<", "<=")
        elif c.rhs == ("name", p) and p not in _expr.names_in(c.lhs):
            bound, is_upper = c.lhs, c.op in (">", ">=")
        else:
            raise InputError(f"expected bounds on {p}, got {c.text!r}", key=cid)
        line = line_of(bound, p)
        v, closed = quadratic_number(line.a0, line.b0, line.r), c.op in ("<=", ">=")
        if is_upper:
            if hi is None or v < hi:
                hi, hi_closed = v, closed
            elif not hi < v:  # the same end twice: closed only if both are
                hi_closed = hi_closed and closed
        elif lo is None or v > lo:
            lo, lo_closed = v, closed
        elif not v < lo:
            lo_closed = lo_closed and closed
    return lo, hi, lo_closed, hi_closed
