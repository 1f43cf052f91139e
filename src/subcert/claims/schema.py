"""The claims-file schema: one declarative table per claim kind, applied before any computation.

Guarantees of :func:`read_claim` (and of the tables it reads): a claim it returns has exactly the fields its kind
declares (unknown fields are errors), each of the declared type and range, every cross-reference resolved (scheme
ids, witness ids, design ids, parameter names of the claim's scheme, relation names of the design), no empty or
reversed interval or window, and every integer-valued field normalised to a Python ``int`` (an integer, or a
string holding one, such as ``"3"``; a boolean is never a number). Anything else raises :class:`InputError`
located at ``claim[i].FIELD`` (nested: ``claim[i].branches[0].curve``), in one line (names from the file are
shown escaped). Expressions and conditions are parsed here by the safe parser with the names their claim may use
(nothing is evaluated); the check reads them again in its ring.

The tables are also the documentation: :func:`markdown` renders the field tables of docs/claims-format.md, and a
test keeps the committed document equal to it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Callable, Mapping

from ..analysis import differences as D
from ..errors import DomainError, InputError
from ..exact import expr as _expr
from ..scheme.io import parse_point
from ..scheme.model import Scheme
from .conditions import parse_conditions

MAX_L = 12  # the L-th power of an m-ary scheme is m^L-ary: beyond 12 no engine finishes (and most refuse earlier)
MAX_SMOOTHNESS = 63  # C^n for n above this is not a statement any engine here can decide
MAX_ORDER = 64  # a^(k)(1) for k above the mask length is zero; a bound keeps the exact derivative small
MAX_TEXT = 200_000  # characters of one string field (the file itself is capped by its reader)
MAX_ITEMS = 10_000  # entries of one list field
_INT_TEXT = re.compile(r"[+-]?[0-9]{1,30}")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
GENERAL = ("id", "location", "statement", "kind", "scheme", "note")


@dataclass
class Env:
    """What a field may refer to: the file (for messages), its schemes and designs, the claim's own scheme."""

    file: str | None
    schemes: Mapping[str, Scheme]
    designs: Mapping[str, dict]
    scheme: Scheme | None = None
    current: dict = field(default_factory=dict)  # the raw claim being read (for fields that refer to others)
    _mult: dict = field(default_factory=dict)

    def sigma_multiplicity(self, s: Scheme) -> int:
        """k with σ_m^k ‖ a(z) (generically for a family): the difference schemes S_1..S_k exist."""
        if id(s) not in self._mult:
            self._mult[id(s)] = (s, D.sigma_multiplicity(D.cyclotomic_multiplicities(s.symbol, s.arity)))
        return self._mult[id(s)][1]


def _fail(env: Env, key: str, reason: str):
    raise InputError(reason, file=env.file, key=key)


def _one_line(reason: str) -> str:
    return reason if reason.isprintable() else "".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in reason)


def safe_key(name: Any) -> str:
    """A table key from the file as it may appear in a one-line message: as is when printable, else escaped."""
    text = str(name)
    return text if text.isprintable() and len(text) <= 60 and "'" not in text else repr(text[:60])


def _shown(v: Any) -> str:
    text = repr(v) if isinstance(v, str) else ("true" if v is True else "false" if v is False else
                                               "a table" if isinstance(v, dict) else
                                               "a list" if isinstance(v, list) else str(v))
    return text if len(text) <= 40 else text[:37] + "..."


def _params(env: Env) -> tuple:
    return tuple(env.scheme.params)


def _params_z(env: Env) -> tuple:
    return (*env.scheme.params, "z")


def _params_t(env: Env) -> tuple:
    """The scheme's parameters and, for a pencil family read in its invariant (`invariant = true`), t."""
    return (*env.scheme.params, "t") if env.current.get("invariant") is True else tuple(env.scheme.params)


def _design_names(env: Env) -> tuple:
    d = env.designs.get(env.current.get("design"), {})
    return tuple(str(x) for x in (*d.get("parameters", []), *d.get("unknowns", [])))


def _design_names_z(env: Env) -> tuple:
    return (*_design_names(env), "z")


# ------------------------------------------------------------------------------------------ field types
class Spec:
    """One field's type. ``read`` returns the normalised value or raises InputError at ``key``."""

    text = "any"

    def read(self, v: Any, env: Env, key: str) -> Any:
        """Any value, as given (for a table whose own reader checks it further)."""
        return v


class Integer(Spec):
    """An integer in lo..hi (either end may be None), or a string holding one; never a boolean or a float."""

    def __init__(self, lo: int | None = 0, hi: int | None = None):
        self.lo, self.hi = lo, hi
        self.text = ("integer" + (f" {lo}..{hi}" if lo is not None and hi is not None else
                                  f" >= {lo}" if lo is not None else f" <= {hi}" if hi is not None else ""))

    def read(self, v, env, key):
        n = None
        if isinstance(v, int) and not isinstance(v, bool):
            n = v
        elif isinstance(v, str) and _INT_TEXT.fullmatch(v.strip()):
            n = int(v.strip())
        if n is None or (self.lo is not None and n < self.lo) or (self.hi is not None and n > self.hi):
            _fail(env, key, f"must be an {self.text} (got {_shown(v)})")
        return n


class Boolean(Spec):
    text = "boolean"

    def read(self, v, env, key):
        if not isinstance(v, bool):
            _fail(env, key, f"must be a boolean, true or false (got {_shown(v)})")
        return v


class Text(Spec):
    """A non-empty string."""

    def __init__(self, text: str = "string"):
        self.text = text

    def read(self, v, env, key):
        if not isinstance(v, str) or not v.strip() or len(v) > MAX_TEXT or "\x00" in v:
            _fail(env, key, f"must be a non-empty {self.text} (got {_shown(v)})")
        return v


class Choice(Spec):
    def __init__(self, *values: str):
        self.values = values
        self.text = " \\| ".join(f"`{x}`" for x in values)

    def read(self, v, env, key):
        if not isinstance(v, str) or v not in self.values:
            _fail(env, key, f"must be one of {', '.join(self.values)} (got {_shown(v)})")
        return v


class Expression(Spec):
    """An expression for the safe parser: a non-empty string, or an integer (kept as given). With ``names``
    (the names it may use, from the claim's scheme or design), the string is parsed here, before any
    computation: its syntax and its names are checked, nothing is evaluated."""

    def __init__(self, text: str = "expression", names: Callable[[Env], tuple] | None = None):
        self.text, self.names = text, names

    def read(self, v, env, key):
        if isinstance(v, int) and not isinstance(v, bool):
            return v
        if not isinstance(v, str) or not v.strip() or len(v) > MAX_TEXT or "\x00" in v:
            _fail(env, key, f"must be an {self.text} written as a string (got {_shown(v)})")
        if self.names is not None:
            try:
                _expr.parse(v, self.names(env))
            except InputError as e:
                raise InputError(_one_line(e.reason), file=env.file, key=key) from None
        return v


class Condition(Spec):
    """A printed condition (``lhs OP rhs``, or a chain) in the parameters of the claim's scheme, parsed here."""

    text = "condition"

    def __init__(self, names: Callable[[Env], tuple] | None = None):
        self.names = names or _params

    def read(self, v, env, key):
        Text("condition").read(v, env, key)
        try:
            parse_conditions(v, self.names(env))
        except InputError as e:
            raise InputError(_one_line(e.reason), file=env.file, key=key) from None
        return v


class Seconds(Spec):
    """A time budget in CPU seconds of the engine's process (so a verdict does not depend on how busy the machine
    is): a finite number in (0, 3600] (a float is fine here: it decides nothing)."""

    text = "CPU seconds, a number in (0, 3600]"

    def read(self, v, env, key):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v <= 3600:
            _fail(env, key, f"must be a number of CPU seconds in (0, 3600] (got {_shown(v)})")
        return v


class Number(Spec):
    """An exact constant ("0.3672", "1/2", "sqrt(2)", or an integer), kept as given; ``exact`` reads it."""

    text = "exact number"

    def exact(self, v, env, key) -> Fraction:
        if isinstance(v, bool) or not isinstance(v, (int, str)) or (isinstance(v, str) and len(v) > 1000):
            _fail(env, key, f"must be an exact number written as a string or an integer (got {_shown(v)})")
        try:
            return Fraction(v) if isinstance(v, int) else _expr.constant(v)
        except InputError as e:
            raise e.located(file=env.file, key=key) from None

    def read(self, v, env, key):
        self.exact(v, env, key)
        return v


class ListOf(Spec):
    def __init__(self, item: Spec, *, min_len: int = 1, unique: bool = False, text: str | None = None):
        self.item, self.min_len, self.unique = item, min_len, unique
        self.text = text or f"list of {item.text}" + (" (non-empty)" if min_len else "") + (
            ", each once" if unique else "")

    def read(self, v, env, key):
        if not isinstance(v, list) or not self.min_len <= len(v) <= MAX_ITEMS:
            _fail(env, key, f"must be a {'non-empty ' if self.min_len else ''}list (got {_shown(v)})")
        out = [self.item.read(x, env, f"{key}[{i}]") for i, x in enumerate(v)]
        if self.unique:
            seen = set()
            for i, x in enumerate(out):
                h = repr(x)
                if h in seen:
                    _fail(env, f"{key}[{i}]", f"{_shown(x)} is listed twice")
                seen.add(h)
        return out


class Pair(Spec):
    """A two-element list [first, second]."""

    def __init__(self, first: Spec, second: Spec, text: str | None = None):
        self.first, self.second = first, second
        self.text = text or f"[{first.text}, {second.text}]"

    def read(self, v, env, key):
        if not isinstance(v, list) or len(v) != 2:
            _fail(env, key, f"must be a two-element list {self.text} (got {_shown(v)})")
        return [self.first.read(v[0], env, f"{key}[0]"), self.second.read(v[1], env, f"{key}[1]")]


class Record(Spec):
    """A table with declared keys: each required key present, no other key."""

    def __init__(self, required: dict[str, Spec], optional: dict[str, Spec] | None = None, text: str = "table"):
        self.required, self.optional, self.text = required, optional or {}, text

    def read(self, v, env, key):
        if not isinstance(v, dict):
            _fail(env, key, f"must be a table (got {_shown(v)})")
        return read_fields(v, self.required, self.optional, env, key + ".")


class Variants(Spec):
    """A table of one of several shapes, told apart by which key it has (the first of each shape's keys)."""

    def __init__(self, *shapes: Record, text: str):
        self.shapes, self.text = shapes, text

    def read(self, v, env, key):
        if isinstance(v, dict):
            for shape in self.shapes:
                if next(iter(shape.required)) in v:
                    return shape.read(v, env, key)
        _fail(env, key, f"must be a table with one of the keys "
                        f"{', '.join(next(iter(s.required)) for s in self.shapes)} (got {_shown(v)})")


class Ref(Spec):
    """The id of a scheme or design defined in the same claims file (``table``: the env attribute)."""

    def __init__(self, table: str, what: str):
        self.table, self.what, self.text = table, what, f"{what} id"

    def read(self, v, env, key):
        ids = getattr(env, self.table)
        if not isinstance(v, str) or v not in ids:
            _fail(env, key, f"names a missing {self.what} {_shown(v)} ({self.table}: {', '.join(ids) or 'none'})")
        return v


def SchemeRef() -> Ref:
    return Ref("schemes", "scheme")


def DesignRef() -> Ref:
    return Ref("designs", "design")


class Param(Spec):
    text = "parameter name of the scheme"

    def read(self, v, env, key):
        params = env.scheme.params if env.scheme else ()
        if not isinstance(v, str) or v not in params:
            _fail(env, key, f"must name a parameter of the scheme ({', '.join(params) or 'it has none'}; "
                            f"got {_shown(v)})")
        return v


class Point(Spec):
    """A table {parameter = exact value}, parameters of the claim's scheme; ``full``: every parameter fixed."""

    def __init__(self, full: bool = False):
        self.full = full
        self.text = "point: table NAME = exact value" + (", every parameter" if full else "")

    def read(self, v, env, key):
        ring = env.scheme.ring
        if isinstance(v, dict):
            for name in v:
                if name not in ring.params:
                    _fail(env, f"{key}.{safe_key(name)}", f"unknown parameter (parameters: "
                                                         f"{', '.join(ring.params) or 'none'})")
        parse_point(ring, v, env.file, key)
        unset = [p for p in ring.params if p not in v]
        if self.full and unset:
            _fail(env, key, f"must fix every parameter of the scheme; unset: {', '.join(unset)}")
        return v


class Window(Spec):
    """A table {parameter = "lo:hi"}: bounded, lo < hi exactly, parameters of the claim's scheme."""

    text = 'table NAME = "lo:hi" (lo < hi)'

    def __init__(self, names: Callable[[Env], tuple] | None = None):
        self.names = names or _params

    def read(self, v, env, key):
        if not isinstance(v, dict):
            _fail(env, key, f"must be a table NAME = \"lo:hi\" (got {_shown(v)})")
        for name, text in v.items():
            k = f"{key}.{safe_key(name)}"
            if not isinstance(name, str) or name not in self.names(env):
                _fail(env, k, f"must name a parameter ({', '.join(self.names(env)) or 'the scheme has none'}; "
                              f"got {_shown(name)})")
            if not isinstance(text, str) or text.count(":") != 1:
                _fail(env, k, f"must be a string \"lo:hi\" (got {_shown(text)})")
            lo, hi = (Number().exact(t.strip(), env, k) if t.strip() else None for t in text.split(":"))
            if lo is None or hi is None:
                _fail(env, k, "the window must be bounded (both ends)")
            if not lo < hi:
                _fail(env, k, f"the window is empty or reversed ({lo} >= {hi})")
        return v


class Relations(Spec):
    """A table {name = expression}, names among the design's parameters and unknowns."""

    text = "table NAME = expression, NAME a parameter or unknown of the design"

    def read(self, v, env, key):
        if not isinstance(v, dict) or not v:
            _fail(env, key, f"must be a non-empty table NAME = expression (got {_shown(v)})")
        d = env.designs.get(env.current.get("design"), {})
        names = [str(x) for x in d.get("parameters", [])] + [str(x) for x in d.get("unknowns", [])]
        for name, e in v.items():
            if name not in names:
                _fail(env, f"{key}.{safe_key(name)}", f"unknown name (the design's parameters and unknowns: "
                                                      f"{', '.join(names)})")
            Expression(names=_design_names).read(e, env, f"{key}.{name}")
        return v


class Name(Spec):
    text = "name (letters, digits, _)"

    def read(self, v, env, key):
        if not isinstance(v, str) or not _NAME.fullmatch(v) or len(v) > 100:
            _fail(env, key, f"must be a name of letters, digits and '_' (got {_shown(v)})")
        return v


class Table(Spec):
    """A table {key = value}: every key read by ``keys`` (a Spec for the key text), every value by ``values``."""

    def __init__(self, keys: Spec, values: Spec, text: str, min_len: int = 0):
        self.keys, self.values, self.text, self.min_len = keys, values, text, min_len

    def read(self, v, env, key):
        if not isinstance(v, dict) or len(v) < self.min_len:
            _fail(env, key, f"must be a {'non-empty ' if self.min_len else ''}table (got {_shown(v)})")
        for k, x in v.items():
            self.keys.read(k, env, f"{key}.{safe_key(k)}")
            self.values.read(x, env, f"{key}.{safe_key(k)}")
        return v


def read_fields(data: Mapping, required: Mapping[str, Spec], optional: Mapping[str, Spec], env: Env,
                prefix: str, general: tuple[str, ...] = ()) -> dict:
    """The declared fields of ``data``, each read by its Spec; unknown or missing keys are errors."""
    allowed = set(required) | set(optional) | set(general)
    for k in data:
        if k not in allowed:
            _fail(env, prefix + safe_key(k), f"unknown field (allowed here: {', '.join(sorted(allowed))})")
    out = {}
    for k, spec in required.items():
        if k not in data:
            _fail(env, prefix + k, "missing required field")
        out[k] = spec.read(data[k], env, prefix + k)
    for k, spec in optional.items():
        if k in data:
            out[k] = spec.read(data[k], env, prefix + k)
    return out


# ------------------------------------------------------------------------------------- cross-field rules
def _smoothness_fits(*names: str, offset: int = 1, at: str | None = None):
    """C^n by ‖(1/m S_(n+offset))^L‖ needs σ_m^(n+offset) | a(z): n + offset <= k (the member at ``at``)."""
    def rule(f: dict, env: Env, prefix: str):
        s = env.scheme
        if at and at in f:
            try:
                s = s.at(parse_point(s.ring, f[at], env.file, prefix + at))
            except DomainError:
                return  # a pole: the check says so (undetermined), with the reason
        k = env.sigma_multiplicity(s)
        for name in names:
            values = f[name] if isinstance(f.get(name), list) else [f[name]] if name in f else []
            for i, n in enumerate(values):
                if n + offset > k:
                    key = prefix + name + (f"[{i}]" if isinstance(f[name], list) else "")
                    what = f"C^{n}" if offset == 1 else f"S_{n}"
                    _fail(env, key, f"{what} needs sigma_{s.arity}(z)^{n + offset} | a(z), but sigma_{s.arity}^{k} "
                                    f"is the highest power dividing a(z): at most {k - offset}")
    shown = " and ".join(f"`{x}`" for x in names)
    rule.__doc__ = (f"{shown} + {offset}" if offset else shown) + " <= k, where σ_m^k ‖ a(z)" \
        + (f" (of the member at `{at}`)" if at else " (generically)") + ": the difference scheme must exist."
    return rule


def _interval_ordered(f: dict, env: Env, prefix: str):
    """`interval` is ordered and not empty: lo < hi exactly."""
    lo, hi = (Number().exact(x, env, f"{prefix}interval[{i}]") for i, x in enumerate(f["interval"]))
    if not lo < hi:
        _fail(env, prefix + "interval", f"the interval is empty or reversed (exactly {lo} >= {hi})")


def _param_free(f: dict, env: Env, prefix: str):
    """`at` fixes every parameter of the scheme but `param`."""
    if f["param"] in f["at"]:
        _fail(env, prefix + "param", f"{f['param']} is both fixed by 'at' and the free parameter")
    unset = [p for p in env.scheme.params if p not in f["at"] and p != f["param"]]
    if unset:
        _fail(env, prefix + "at", f"must fix every parameter but {f['param']}; unset: {', '.join(unset)}")


def _auto_L(f: dict, env: Env, prefix: str):
    """`max_L` only with `L = "auto"`; `beyond_L` only with an integer `L`."""
    if "max_L" in f and f["L"] != "auto":
        _fail(env, f"{prefix}max_L", f'only with L = "auto" (got L = {f["L"]})')
    if "beyond_L" in f and f["L"] == "auto":
        _fail(env, f"{prefix}beyond_L", 'needs an integer L (got L = "auto")')


def _beyond_exceeds_L(f: dict, env: Env, prefix: str):
    """each `beyond_L` is larger than `L`."""
    for i, L2 in enumerate(f.get("beyond_L", [])):
        if L2 <= f["L"]:
            _fail(env, f"{prefix}beyond_L[{i}]", f"must be larger than L = {f['L']} (got {L2})")


def _support_ordered(f: dict, env: Env, prefix: str):
    """`support` lo <= hi; each `residue` is 0..m-1."""
    lo, hi = f["support"]
    if lo > hi:
        _fail(env, prefix + "support", f"the support is empty or reversed ({lo} > {hi})")
    m = env.scheme.arity
    for i, r in enumerate(f["rules"]):
        if not 0 <= r["residue"] < m:
            _fail(env, f"{prefix}rules[{i}].residue", f"must be an integer 0..{m - 1} (got {r['residue']})")


def _expected_support_ordered(f: dict, env: Env, prefix: str):
    """`expected` = [first, last] with first <= last."""
    lo, hi = f["expected"]
    if lo > hi:
        _fail(env, prefix + "expected", f"the support is empty or reversed ({lo} > {hi})")


def _curves(f: dict, env: Env, prefix: str):
    """each `curve` reads `NAME = expression`, NAME a parameter, the expression in the parameters."""
    for i, br in enumerate(f["branches"]):
        key = f"{prefix}branches[{i}].curve"
        lhs, eq, rhs = br["curve"].partition("=")
        if not eq or lhs.strip() not in env.scheme.params:
            _fail(env, key, f"must read 'NAME = expression', NAME one of {', '.join(env.scheme.params)}")
        Expression("expression in the parameters", _params).read(rhs, env, key)


def _derivative_orders_once(f: dict, env: Env, prefix: str):
    """each order k is listed once."""
    seen = set()
    for i, (k, _) in enumerate(f["values"]):
        if k in seen:
            _fail(env, f"{prefix}values[{i}][0]", f"the order {k} is listed twice")
        seen.add(k)


def _equation(f: dict, env: Env, prefix: str):
    """`equation` is one equation LHS = RHS, LHS `d`k (a^(k)(1)/m) or an expression in the parameters."""
    lhs, eq, rhs = f["equation"].partition("=")
    if not eq or not lhs.strip() or not rhs.strip() or "=" in rhs or lhs.rstrip()[-1:] in "<>!":
        _fail(env, prefix + "equation", "must be one equation LHS = RHS (e.g. \"d4 = -15/16\")")
    if not re.fullmatch(r"d[0-9]{1,2}", lhs.strip()):  # d4 = a^(4)(1)/m, else an expression in the parameters
        Expression("equation side", _params).read(lhs, env, prefix + "equation")
    Expression("equation side", _params).read(rhs, env, prefix + "equation")


# --------------------------------------------------------------------------------------------- the kinds
L_SPEC = Integer(1, MAX_L)
MAX_AUTO_L = 8  # L = "auto" tries L = 1..max_L, max_L at most this (default)


class LOrAuto(Spec):
    """An integer 1..MAX_L (as :data:`L_SPEC`), or the string "auto" (the smallest L <= max_L that proves it)."""

    text = f'integer {L_SPEC.lo}..{MAX_L}, or "auto"'

    def read(self, v, env, key):
        if v == "auto":
            return "auto"
        if isinstance(v, str) and not _INT_TEXT.fullmatch(v.strip()):
            _fail(env, key, f"must be an {self.text} (got {_shown(v)})")
        return L_SPEC.read(v, env, key)
N_SPEC = Integer(0, MAX_SMOOTHNESS)
CONDITIONS = ListOf(Condition(), text="list of conditions (strings, non-empty)")


@dataclass(frozen=True)
class Kind:
    """One claim kind: its fields (required and optional), whether it names a scheme, exactly-one-of groups
    and cross-field rules. ``variants`` (kind ``value``): per ``quantity``, the further fields it takes."""

    doc: str
    scheme: str = "required"  # required | forbidden
    required: Mapping[str, Spec] = field(default_factory=dict)
    optional: Mapping[str, Spec] = field(default_factory=dict)
    one_of: tuple[tuple[str, ...], ...] = ()
    rules: tuple[Callable, ...] = ()
    variants: Mapping[str, "Kind"] = field(default_factory=dict)


VALUE_QUANTITIES: dict[str, Kind] = {
    "tau": Kind("tau = a'(1)/m", required={"expected": Expression("expression in the parameters", _params)}),
    "a_at_1": Kind("a(1)", required={"expected": Expression("expression in the parameters", _params)}),
    "derivative": Kind("a^(k)(1)/m with k = `order`",
                       required={"expected": Expression("expression in the parameters", _params),
                                 "order": Integer(0, MAX_ORDER)}),
    "generation_degree": Kind("degree of polynomial generation", required={"expected": Integer(0, None)}),
    "reproduction_degree": Kind("degree of polynomial reproduction", required={"expected": Integer(0, None)}),
    "sigma_multiplicity": Kind("k with σ_m^k ‖ a(z)", required={"expected": Integer(0, None)}),
    "sum_rules": Kind("whether the sum rules hold", required={"expected": Boolean()}),
    "norm": Kind("‖(1/m S_n)^L‖∞ at a point fixed by `at`",
                 required={"expected": Number(), "n": Integer(1, MAX_SMOOTHNESS + 1), "L": L_SPEC},
                 rules=(_smoothness_fits("n", offset=0, at="at"),)),
    "support": Kind("the first and last index i with a_i ≠ 0 (of a family: generically)",
                    required={"expected": Pair(Integer(None), Integer(None), "[first, last] (first <= last)")},
                    rules=(_expected_support_ordered,)),
    "symmetry": Kind("the mask's symmetry a_i = a_(f+l−i): about an integer (primal), a half-integer (dual), or none",
                     required={"expected": Choice("primal", "dual", "none")}),
    "approximation_order": Kind("the approximation order d + 1 of a scheme reproducing degree d (0: none)",
                                required={"expected": Integer(0, None)}),
    "symbol": Kind("the symbol a(z), against the scheme `against` (default: the claim's)",
                   required={"expected": Expression("expression in z and the parameters", _params_z)},
                   optional={"against": SchemeRef()}),
}

KINDS: dict[str, Kind] = {
    "rules": Kind("the printed refinement rules against the mask (convention p^(k+1)_i = Σ_j a_(i−mj) p^k_j)",
                  required={"rules": ListOf(Record({"residue": Integer(0, None),
                                                    "terms": ListOf(Pair(Integer(None), Integer(None),
                                                                         "[index, offset]"))},
                                                   text="{residue, terms = [[index, offset], …]}")),
                            "support": Pair(Integer(None), Integer(None), "[lo, hi] (lo <= hi)")},
                  rules=(_support_ordered,)),
    "value": Kind("one quantity, exactly; `quantity` decides which further fields it takes",
                  required={"quantity": Choice(*VALUE_QUANTITIES)}, optional={"at": Point()},
                  variants=VALUE_QUANTITIES),
    "divides": Kind("a factor of a(z) (identically, or at the point `at` fixing some or all parameters)",
                    required={"factor": Expression("polynomial in z", _params_z)}, optional={"at": Point()}),
    "interpolatory": Kind("primal or dual interpolatory (or not)",
                          required={"expected": Choice("primal", "dual", "no")}),
    "reproduction_rule": Kind("a printed reproduction condition, tested on schemes with proved reproduction",
                              scheme="forbidden",
                              required={"factor": Expression("expression in tau and l", lambda env: ("tau", "l")),
                                        "witnesses": ListOf(SchemeRef(), unique=True)}),
    "effective_parameters": Kind("the number of independent parameters", required={"count": Integer(0, 1000)}),
    "smoothness": Kind("C^n on the printed set, against the true C^n region (proved and refuted on whole intervals "
                       "of the one free parameter, or of the invariant t of a pencil family)",
                       required={"smoothness": N_SPEC},
                       optional={"condition": ListOf(Condition(_params_t), text="list of conditions (non-empty)"),
                                 "any_of": ListOf(ListOf(Condition(_params_t)),
                                                  text="list of lists of conditions (non-empty)"),
                                 "at": Point(), "window": Window(_params_t), "tol": Number(),
                                 "max_seconds": Seconds(), "invariant": Boolean()},
                       one_of=(("condition", "any_of"),),
                       rules=(_smoothness_fits("smoothness", at="at"),)),
    "region": Kind("a printed smoothness region, by ‖(1/m S_(n+1))^L‖∞ < 1 (L = \"auto\": the smallest L <= "
                   f"`max_L` (default {MAX_AUTO_L}) that proves it, else the verdict at L = `max_L`)",
                   required={"smoothness": N_SPEC, "L": LOrAuto()},
                   optional={"condition": CONDITIONS, "max_L": Integer(1, MAX_AUTO_L),
                             "any_of": ListOf(CONDITIONS, text="list of lists of conditions (non-empty)"),
                             "beyond_L": ListOf(L_SPEC, unique=True, text=f"list of integers {L_SPEC.lo}..{MAX_L}, "
                                                "each > L, each once"),
                             "window": Window()},
                   one_of=(("condition", "any_of"),),
                   rules=(_smoothness_fits("smoothness"), _auto_L, _beyond_exceeds_L)),
    "boundary": Kind("printed boundary curves of a region (pencil families)",
                     required={"branches": ListOf(Record({"curve": Text('equation "y = f(x)"')},
                                                         {"where": ListOf(Condition(), min_len=0)},
                                                         text='{curve = "y = f(x)", where = [conditions]}')),
                               "smoothness": N_SPEC, "L": L_SPEC},
                     rules=(_smoothness_fits("smoothness"), _curves)),
    "norm_classes": Kind("printed residue-class sums of ‖(1/m S_n)^L‖∞",
                         required={"n": Integer(1, MAX_SMOOTHNESS + 1), "L": L_SPEC,
                                   "classes": ListOf(Variants(
                                       Record({"terms": ListOf(Pair(Integer(1, 10**9), Expression(names=_params),
                                                                    "[weight, numerator]"))},
                                              {"scale": Expression(names=_params)}),
                                       Record({"constant": Expression(names=_params)}),
                                       Record({"illegible": Text()}),
                                       text="{scale, terms = [[weight, numerator], …]} \\| {constant} "
                                            "\\| {illegible}"))},
                         optional={"denominator": Expression("expression in the parameters", _params)},
                         rules=(_smoothness_fits("n", offset=0),)),
    "example_interval": Kind("a printed decimal interval of one parameter, the others fixed",
                             required={"at": Point(), "param": Param(),
                                       "interval": Pair(Number(), Number(), '["lo", "hi"] (lo < hi)'),
                                       "smoothness": N_SPEC, "L": L_SPEC},
                             rules=(_param_free, _interval_ordered, _smoothness_fits("smoothness", at="at"))),
    "regularity": Kind("C^n, or Hölder exponent >= a, at a point, by certified Hölder bounds",
                       required={"at": Point(full=True)},
                       optional={"smoothness": N_SPEC, "holder_at_least": Number()},
                       one_of=(("smoothness", "holder_at_least"),)),
    "holder_order": Kind("smoother nearer a point than farther", required={"nearer": Point(full=True),
                                                                          "farther": Point(full=True)}),
    "point_in_regions": Kind("the criterion at one point for each smoothness listed",
                             required={"at": Point(full=True), "smoothness": ListOf(N_SPEC, unique=True),
                                       "L": L_SPEC},
                             rules=(_smoothness_fits("smoothness", at="at"),)),
    "derivatives": Kind("printed a^(k)(1)/m",
                        required={"values": ListOf(Pair(Integer(0, MAX_ORDER), Expression(names=_params),
                                                        "[k, a^(k)(1)/m]"))},
                        rules=(_derivative_orders_once,)),
    "max_reproduction": Kind("reproduction degree at most `degree` at every admissible point",
                             required={"degree": Integer(0, None)}),
    "no_solution": Kind("a printed equation without admissible real solution",
                        required={"equation": Text('equation "LHS = RHS" (d4 = a^(4)(1)/m, …)')},
                        rules=(_equation,)),
    "lemma24_lhs": Kind("the Lemma 2.4 left-hand side of a design", scheme="forbidden",
                        required={"design": DesignRef(),
                                  "expected": Expression("expression in z and the parameters", _design_names_z)}),
    "design_families": Kind("the printed solution families of a design", scheme="forbidden",
                            required={"design": DesignRef(),
                                      "families": ListOf(Record({"name": Text(), "relations": Relations()},
                                                                text="{name, relations = {NAME = expression}}"))}),
    "prescribed_values": Kind("the prescribed values of φ against the scheme's exact eigenvector",
                              required={"design": DesignRef(), "relations": Relations()}),
}


DESIGN_REQUIRED: dict[str, Spec] = {
    "id": Text(), "arity": Integer(2, 1000), "tau": Number(), "T": Integer(1, 1000),
    "parameters": ListOf(Name(), min_len=0, unique=True), "unknowns": ListOf(Name(), unique=True),
    "ansatz": Expression("expression in z and the unknowns"),
    "values": Table(Number(), Expression(), "table \"x\" = phi(x), x on the lattice (1/T)Z", min_len=1)}
DESIGN_OPTIONAL: dict[str, Spec] = {
    "eliminate": Table(Name(), Expression(), "table UNKNOWN = expression"), "note": Text()}


def read_design(d: Any, i: int, env: Env) -> dict:
    """The i-th [[design]] table, validated: names distinct, eliminated names among the unknowns, every
    prescribed argument on the lattice (1/T)Z. Raises InputError at ``design[i].KEY``."""
    prefix = f"design[{i}]."
    if not isinstance(d, dict):
        _fail(env, f"design[{i}]", f"must be a table (got {_shown(d)})")
    out = read_fields(d, DESIGN_REQUIRED, DESIGN_OPTIONAL, env, prefix)
    both = set(out["parameters"]) & set(out["unknowns"])
    if both:
        _fail(env, prefix + "unknowns", f"{', '.join(sorted(both))} is both a parameter and an unknown")
    names = (*out["unknowns"], *out["parameters"])
    Expression(names=lambda env: (*names, "z")).read(out["ansatz"], env, prefix + "ansatz")
    for k, e in out.get("eliminate", {}).items():
        if k not in out["unknowns"]:
            _fail(env, f"{prefix}eliminate.{k}", f"must name an unknown ({', '.join(out['unknowns'])})")
        Expression(names=lambda env: names).read(e, env, f"{prefix}eliminate.{k}")
    for x, e in out["values"].items():
        key = f"{prefix}values.{safe_key(x)}"
        Expression(names=lambda env: names).read(e, env, key)
        q = Number().exact(x, env, key)
        if (q * out["T"]).denominator != 1:
            _fail(env, key, f"{q} is not on the lattice (1/{out['T']})Z")
    return out


def fields_of(kind: str) -> tuple[set[str], set[str]]:
    """(required, optional) field names of a kind, the union over its variants (for the checks' registry)."""
    k = KINDS[kind]
    req, opt = set(k.required), set(k.optional) | {f for g in k.one_of for f in g}
    for v in k.variants.values():
        opt |= set(v.required) | set(v.optional)
    if k.variants:  # a field every variant requires is required
        req |= set.intersection(*(set(v.required) for v in k.variants.values()))
    return req, opt - req


def read_claim(c: Any, i: int, env: Env) -> dict:
    """The fields of the i-th [[claim]] table (without the general ones), validated and normalised.

    ``env.scheme`` is set to the claim's scheme. Raises InputError at ``claim[i].KEY``."""
    prefix = f"claim[{i}]."
    if not isinstance(c, dict):
        _fail(env, f"claim[{i}]", f"must be a table (got {_shown(c)})")
    for k in ("id", "location", "statement", "kind"):
        if k not in c:
            _fail(env, prefix + k, "missing required field")
        Text().read(c[k], env, prefix + k)
    if "note" in c:
        Text().read(c["note"], env, prefix + "note")
    kind = c["kind"]
    if kind not in KINDS:
        _fail(env, prefix + "kind", f"unknown claim kind {_shown(kind)} (known: {', '.join(sorted(KINDS))})")
    spec = KINDS[kind]
    env.scheme = None
    if spec.scheme == "forbidden" and "scheme" in c:
        _fail(env, prefix + "scheme", f"a {kind} claim names no scheme (it does not use one)")
    if spec.scheme == "required":
        if "scheme" not in c:
            _fail(env, prefix + "scheme", "missing required field")
        env.scheme = env.schemes[SchemeRef().read(c["scheme"], env, prefix + "scheme")]
    env.current = c
    if "design" in c:  # before the fields that refer to it
        DesignRef().read(c["design"], env, prefix + "design")
    required, optional, rules = dict(spec.required), dict(spec.optional), list(spec.rules)
    if spec.variants:
        q = Choice(*spec.variants).read(c.get("quantity"), env, prefix + "quantity") if "quantity" in c else None
        if q is not None:
            v = spec.variants[q]
            required.update(v.required)
            optional.update(v.optional)
            rules.extend(v.rules)
    out = read_fields(c, required, optional, env, prefix, GENERAL)
    for group in spec.one_of:
        given = [g for g in group if g in out]
        if len(given) != 1:
            _fail(env, prefix + (given[1] if given else group[0]),
                  f"give exactly one of {', '.join(group)}" + (f" (got {', '.join(given)})" if given else ""))
    for rule in rules:
        rule(out, env, prefix)
    return out


# --------------------------------------------------------------------------------------------- the doc
BEGIN = "<!-- BEGIN FIELD TABLES (generated from subcert.claims.schema; do not edit by hand) -->"
END = "<!-- END FIELD TABLES -->"


def markdown() -> str:
    """The field tables of docs/claims-format.md, one per kind, rendered from :data:`KINDS`."""
    lines = [BEGIN, ""]
    for name, k in KINDS.items():
        lines.append(f"### `{name}`")
        lines.append("")
        lines.append(k.doc[0].upper() + k.doc[1:] + ". " + {"required": "Names a `scheme`.",
                                                           "forbidden": "Names no `scheme`."}[k.scheme])
        lines.append("")
        lines.append("| field | | type |")
        lines.append("|---|---|---|")
        for f, s in k.required.items():
            lines.append(f"| `{f}` | required | {s.text} |")
        for f, s in k.optional.items():
            lines.append(f"| `{f}` | optional | {s.text} |")
        for g in k.one_of:
            lines.append(f"| {' / '.join(f'`{x}`' for x in g)} | exactly one | |")
        for q, v in k.variants.items():
            extra = [f"`{f}`: {s.text}" for f, s in v.required.items()] + \
                    [f"`{f}` (optional): {s.text}" for f, s in v.optional.items()]
            lines.append(f"| `quantity = \"{q}\"` | {v.doc} | {'; '.join(extra)} |")
        lines.append("")
        notes = [r.__doc__ for r in k.rules] + [f"with `quantity = \"{q}\"`: {r.__doc__}"
                                               for q, v in k.variants.items() for r in v.rules]
        if notes:
            lines.extend(["Also checked before any computation: " + "; ".join(x.rstrip(".") for x in notes) + ".", ""])
    lines += ["### `[[design]]`", "",
              "A design problem (claims of the kinds that name a `design` refer to its `id`).", "",
              "| field | | type |", "|---|---|---|"]
    lines += [f"| `{f}` | required | {s.text} |" for f, s in DESIGN_REQUIRED.items()]
    lines += [f"| `{f}` | optional | {s.text} |" for f, s in DESIGN_OPTIONAL.items()]
    lines += ["", "Also checked: design ids are unique; no name is both a parameter and an unknown; `eliminate` names "
              "unknowns; every argument of `values` is on the lattice (1/T)Z.", "", END]
    return "\n".join(lines)


def updated_doc(text: str) -> str:
    """``text`` (docs/claims-format.md) with its generated field tables replaced by :func:`markdown`."""
    i, j = text.find(BEGIN), text.find(END)
    if i < 0 or j < i:
        raise ValueError("the document has no generated field tables (markers missing)")
    return text[:i] + markdown() + text[j + len(END):]


if __name__ == "__main__":  # python -m subcert.claims.schema docs/claims-format.md: regenerate the field tables
    import sys

    for doc in sys.argv[1:]:
        with open(doc, encoding="utf-8") as fh:
            old = fh.read()
        with open(doc, "w", encoding="utf-8") as fh:
            fh.write(updated_doc(old))
