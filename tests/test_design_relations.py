"""Relations var = expr substituted into design equations (analysis/design.py): an expression may use another
relation's variable, which is resolved first; relations that use one another in a cycle are refused."""

from __future__ import annotations

import pytest

from subcert.analysis.design import resolved, substitute_all
from subcert.errors import DomainError
from subcert.exact.ratfunc import RatFunc, Ring

RING = Ring(("b0", "b1", "mu"))


def rf(text):
    return RatFunc.parse(RING, text, allow_z=False)


def test_a_relation_using_another_relations_variable_is_resolved_through_it():
    rel = resolved(RING, {"b1": rf("216 - b0"), "b0": rf("mu/2")})
    assert rel["b1"] == rf("216 - mu/2") and rel["b0"] == rf("mu/2")
    (e,), target = substitute_all([rf("b0 + b1 - 216")], RING, {"b1": rf("216 - b0"), "b0": rf("mu/2")})
    assert target.params == ("mu",) and e.is_zero()
    (e,), _ = substitute_all([rf("b1 - b0")], RING, {"b1": rf("216 - b0"), "b0": rf("mu/2")})
    assert e == RatFunc.parse(Ring(("mu",)), "216 - mu", allow_z=False)


@pytest.mark.parametrize("rel", [{"b0": "b1", "b1": "b0"}, {"b0": "b0 + 1"}, {"b0": "b1 + mu", "b1": "2*b0"}])
def test_relations_in_a_cycle_are_refused(rel):
    with pytest.raises(DomainError, match="cycle"):
        resolved(RING, {k: rf(v) for k, v in rel.items()})
