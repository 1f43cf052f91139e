"""Checking the published facts stated in scheme files against the exact engine.

Statuses: ``holds`` (the exact computation equals the stated value; for a region fact, the exact criterion
region has exactly the stated algebraic endpoints), ``fails`` (it differs; the computed value is given), and
``not-checked`` (the engine for that quantity is not built yet; the reason says which).
"""

from __future__ import annotations

from dataclasses import dataclass

from .analysis import analyze
from .analysis.analyze import Analysis
from .errors import InputError
from .exact import expr as _expr
from .exact.ratfunc import RatFunc
from .scheme.model import Fact, Scheme

SIMPLE = ("sum_rules", "sigma_multiplicity", "generation_degree", "reproduction_degree", "symmetry",
          "interpolatory")


@dataclass(frozen=True)
class FactResult:
    key: str
    quantity: str
    status: str
    expected: object
    computed: object
    detail: str
    source: str

    def as_dict(self) -> dict:
        return {"key": self.key, "quantity": self.quantity, "status": self.status, "expected": self.expected,
                "computed": self.computed, "detail": self.detail, "source": self.source}


class FactChecker:
    """Checks the facts of one scheme, reusing analyses that share a point and max_L."""

    def __init__(self, scheme: Scheme):
        self.scheme = scheme
        self._cache: dict = {}

    def analysis(self, at: dict, max_L: int = 3) -> Analysis:
        key = (tuple(sorted(at.items())), max_L)
        if key not in self._cache:
            member = self.scheme.at(at) if at else self.scheme
            self._cache[key] = analyze(member, max_L=max_L)
        return self._cache[key]

    def check(self, fact: Fact) -> FactResult:
        q = fact.quantity
        at = dict(fact.at)

        def result(status, computed, detail=""):
            return FactResult(fact.key, q, status, fact.value, computed, detail, fact.source)

        def compare(computed, expected=fact.value):
            return result("holds" if computed == expected else "fails", computed)

        if q == "holder":
            return self._holder(fact, result)
        if q == "region":
            return self._region(fact, result)
        if q == "norm":
            n, L = fact.fields["n"], fact.fields["L"]
            an = self.analysis(at, max_L=L)
            f = an.norm(n, L)
            if not f.is_numeric():
                return result("not-checked", None, "a norm fact needs every parameter fixed by 'at'")
            return compare(str(f.value()), str(_expr.constant(fact.value)))
        if q == "continuity_proved":
            an = self.analysis(at, max_L=fact.fields["max_L"])
            if an.continuity_proved is None:
                return result("not-checked", None, "continuity_proved needs every parameter fixed by 'at'")
            return compare(an.continuity_proved)
        an = self.analysis(at)
        if q in SIMPLE:
            return compare(getattr(an, q))
        if q == "tau":
            expected = RatFunc.parse(an.scheme.ring, fact.value, allow_z=False)
            return result("holds" if expected == an.tau else "fails", str(an.tau))
        raise InputError(f"unknown quantity {q!r}", key=fact.key)

    def _holder(self, fact: Fact, result) -> FactResult:
        """The stated α = value ± tolerance holds iff the certified interval [lower, upper] lies inside it."""
        from .analysis.regularity import holder_exponent

        member = self.scheme.at(dict(fact.at)) if fact.at else self.scheme
        if member.is_parametric:
            return result("not-checked", None, "a Hölder fact needs every parameter fixed by 'at'")
        h = holder_exponent(member)
        v, tol = _expr.constant(fact.value), _expr.constant(fact.fields["tolerance"])
        computed = {"lower": None if h.lower is None else str(h.lower),
                    "upper": None if h.upper is None else str(h.upper), "exact": h.exact, "method": h.method}
        inside = h.lower is not None and h.upper is not None and v - tol <= h.lower and h.upper <= v + tol
        detail = f"certified {h.lower_float:.9f} <= alpha <= {h.upper_float:.9f}" + (f" (alpha = {h.exact})"
                                                                                     if h.exact else "")
        return result("holds" if inside else "fails", computed, detail)

    def _region(self, fact: Fact, result) -> FactResult:
        """The stated set {p : ‖(1/m S_(n+1))^L‖∞ < 1} against the exact criterion region on the whole line:
        the same intervals with exactly equal algebraic endpoints."""
        from .analysis.region1d import criterion_region
        from .claims.lines import quadratic_number, read_line

        param, n, L = fact.fields["param"], fact.fields["smoothness"], fact.fields["L"]
        free = [p for p in self.scheme.params if p not in fact.at]
        if free != [param]:
            return result("not-checked", None, f"a region fact needs exactly the parameter {param!r} free")
        stated = []
        for i, interval in enumerate(fact.value):
            if not (isinstance(interval, list) and len(interval) == 2):
                raise InputError("a region is a list of [lower, upper] pairs", key=f"{fact.key}.value[{i}]")
            ends = []
            for e in interval:
                line = read_line(str(e), param, [])
                ends.append(quadratic_number(line.a0, line.b0, line.r))
            stated.append(tuple(ends))
        an = self.analysis(dict(fact.at), max_L=L)
        reg = criterion_region(an.norm(n + 1, L))
        computed = [(iv.lower, iv.upper) for iv in reg.intervals]
        shown = [[str(a), str(b)] for a, b in computed]
        same = len(stated) == len(computed) and all(
            a is not None and b is not None and a == x and b == y for (a, b), (x, y) in zip(computed, stated))
        if same:
            return result("holds", shown, "the exact criterion region has exactly these endpoints")
        return result("fails", shown, "the exact criterion region differs")


def check_facts(scheme: Scheme) -> list[FactResult]:
    checker = FactChecker(scheme)
    return [checker.check(f) for f in scheme.facts]

