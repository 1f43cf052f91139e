"""Reading scheme files (TOML). A file is data from a stranger: every key is checked, nothing is evaluated.

See docs/scheme-format.md for the format. Every error is an InputError naming the file, the key and the reason.
"""

from __future__ import annotations

import re
import sys
import tomllib
from fractions import Fraction
from typing import Any, Mapping

from ..atomic import read_input
from ..errors import DomainError, InputError
from ..exact import expr as _expr
from ..exact.laurent import Laurent
from ..exact.ratfunc import RatFunc, Ring
from .model import Fact, Scheme

MAX_FILE_BYTES = 5_000_000
MAX_ARITY = 64
MAX_SUPPORT = 256  # coefficients from the first to the last nonzero one: analysis time grows like its cube
MAX_MASK_LENGTH = MAX_SUPPORT
MAX_PARAMETERS = 16
MAX_NAME_LENGTH = 64
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*", re.ASCII)

TOP_KEYS = {"name", "arity", "parameters", "symbol", "mask", "description", "source", "fact"}
MASK_KEYS = {"first", "coefficients"}

# quantity -> (type of value, extra fields and their types)
FACT_QUANTITIES: dict[str, tuple[type | tuple, dict[str, type]]] = {
    "sum_rules": (bool, {}),
    "sigma_multiplicity": (int, {}),
    "generation_degree": (int, {}),
    "reproduction_degree": (int, {}),
    "tau": (str, {}),
    "interpolatory": (str, {}),
    "symmetry": (str, {}),
    "continuity_proved": (int, {"max_L": int}),
    "norm": (str, {"n": int, "L": int}),
    "region": (list, {"param": str, "smoothness": int, "L": int}),
    "holder": (str, {"tolerance": str}),
}
FACT_COMMON = {"quantity", "value", "source", "at", "note"}
CHOICES = {"interpolatory": {"primal", "dual", "no"}, "symmetry": {"primal", "dual", "none"}}


def read_toml(path: str, *, root: str | None = None) -> dict:
    """The parsed TOML document at ``path``; InputError for a missing, special (device, FIFO, socket), huge
    (more than MAX_FILE_BYTES, counted while reading) or malformed file, or, given ``root``, one whose real
    path lies outside ``root``."""
    raw = read_input(path, cap=MAX_FILE_BYTES, root=root)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError("not valid UTF-8", file=path) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"not valid TOML: {e}", file=path) from None
    except RecursionError:  # tomllib recurses into nested arrays and inline tables
        raise InputError("not valid TOML: nested too deeply", file=path) from None
    except ValueError:  # int() inside tomllib: Python's int/str limit
        raise InputError(f"an integer with more than {sys.get_int_max_str_digits()} digits", file=path) from None


def load_scheme(path: str) -> Scheme:
    """Read and validate the scheme file at ``path``; the symbol is exact and reduced."""
    return scheme_from_dict(read_toml(path), file=str(path))


def _type_name(t) -> str:
    return {bool: "a boolean", int: "an integer", str: "a string", list: "a list", dict: "a table"}.get(t, str(t))


def _require(data: Mapping, key: str, typ, file: str | None, prefix: str = "") -> Any:
    full = prefix + key
    if key not in data:
        raise InputError("missing required key", file=file, key=full)
    return _check_type(data[key], typ, file, full)


def _check_type(value, typ, file, key):
    ok = isinstance(value, typ) and not (typ is int and isinstance(value, bool))
    if not ok:
        raise InputError(f"expected {_type_name(typ)}, got {type(value).__name__}", file=file, key=key)
    return value


def _unknown(data: Mapping, allowed: set[str], file, prefix: str = ""):
    extra = sorted(set(data) - allowed)
    if extra:
        raise InputError(f"unknown key (allowed: {', '.join(sorted(allowed))})", file=file, key=prefix + extra[0])


def _expression(ring: Ring, value, file, key, *, allow_z: bool) -> RatFunc:
    if isinstance(value, bool) or not isinstance(value, (int, str)):
        raise InputError(f"expected an expression (string or integer), got {type(value).__name__}",
                         file=file, key=key)
    try:
        if isinstance(value, int):
            return RatFunc.const(ring, value)
        return RatFunc.parse(ring, value, allow_z=allow_z)
    except (InputError, DomainError) as e:
        err = e if isinstance(e, InputError) else InputError(str(e))
        raise err.located(file=file, key=key) from None


def parse_parameters(data: Mapping, file) -> tuple[str, ...]:
    params = data.get("parameters", [])
    _check_type(params, list, file, "parameters")
    if len(params) > MAX_PARAMETERS:
        raise InputError(f"more than {MAX_PARAMETERS} parameters", file=file, key="parameters")
    for i, p in enumerate(params):
        key = f"parameters[{i}]"
        _check_type(p, str, file, key)
        # ASCII only: str.isidentifier() admits names such as "ǅ" that FLINT's variable names cannot hold
        if not _IDENTIFIER.fullmatch(p) or len(p) > MAX_NAME_LENGTH or p in ("z", "sqrt"):
            raise InputError(f"{p[:MAX_NAME_LENGTH]!r} is not a valid parameter name (an ASCII identifier of at "
                             f"most {MAX_NAME_LENGTH} characters, other than z and sqrt)", file=file, key=key)
    if len(set(params)) != len(params):
        raise InputError("a parameter is named twice", file=file, key="parameters")
    return tuple(params)


def scheme_from_dict(data: Mapping, file: str | None = None) -> Scheme:
    """Validate a decoded scheme document and build the exact scheme."""
    if not isinstance(data, Mapping):
        raise InputError("a scheme file must be a TOML table", file=file)
    _unknown(data, TOP_KEYS, file)
    name = _require(data, "name", str, file)
    if not name.strip():
        raise InputError("the name is empty", file=file, key="name")
    arity = _require(data, "arity", int, file)
    if arity < 2:
        raise InputError(f"arity must be at least 2, got {arity}", file=file, key="arity")
    if arity > MAX_ARITY:
        raise InputError(f"arity above {MAX_ARITY} is not supported", file=file, key="arity")
    params = parse_parameters(data, file)
    ring = Ring(params)
    for key in ("description", "source"):
        if key in data:
            _check_type(data[key], str, file, key)

    if ("symbol" in data) == ("mask" in data):
        raise InputError("give exactly one of 'symbol' and a [mask] table", file=file, key="symbol")
    if "symbol" in data:
        text = _check_type(data["symbol"], str, file, "symbol")
        rf = _expression(ring, text, file, "symbol", allow_z=True)
        if rf.is_zero():
            raise InputError("empty mask: the symbol is zero", file=file, key="symbol")
        try:
            symbol = Laurent.from_ratfunc(rf)
        except InputError as e:
            raise e.located(file=file, key="symbol") from None
        first, last = symbol.support()
        if last - first + 1 > MAX_SUPPORT:
            raise InputError(f"the mask has {last - first + 1} coefficients from the first to the last nonzero "
                             f"one (at most {MAX_SUPPORT})", file=file, key="symbol")
    else:
        mask = _check_type(data["mask"], dict, file, "mask")
        _unknown(mask, MASK_KEYS, file, "mask.")
        first = _require(mask, "first", int, file, "mask.")
        if abs(first) > _expr.MAX_DEGREE:
            raise InputError(f"the first index must be from -{_expr.MAX_DEGREE} to {_expr.MAX_DEGREE}", file=file,
                             key="mask.first")
        coeffs = _require(mask, "coefficients", list, file, "mask.")
        if not coeffs:
            raise InputError("empty mask: no coefficients", file=file, key="mask.coefficients")
        if len(coeffs) > MAX_MASK_LENGTH:
            raise InputError(f"more than {MAX_MASK_LENGTH} coefficients", file=file, key="mask.coefficients")
        values = [_expression(ring, c, file, f"mask.coefficients[{i}]", allow_z=False) for i, c in enumerate(coeffs)]
        if all(v.is_zero() for v in values):
            raise InputError("empty mask: every coefficient is zero", file=file, key="mask.coefficients")
        symbol = Laurent.from_coefficients(ring, first, values)

    facts = [_fact(ring, f, file, i) for i, f in enumerate(_fact_list(data, file))]
    return Scheme(name, arity, symbol.reduced(), data.get("source"), data.get("description"), facts, file)


def _fact_list(data, file) -> list:
    facts = data.get("fact", [])
    _check_type(facts, list, file, "fact")
    return facts


def parse_point(ring: Ring, at: Mapping, file, key) -> dict[str, Fraction]:
    """A table {param: "exact value"} as exact rationals (values are constant expressions)."""
    _check_type(at, dict, file, key)
    point = {}
    for name, v in at.items():
        k = f"{key}.{name}"
        if name not in ring.params:
            raise InputError(f"unknown parameter {name!r} (parameters: {', '.join(ring.params) or 'none'})",
                             file=file, key=k)
        if isinstance(v, bool) or not isinstance(v, (int, str)):
            raise InputError("expected an exact value (string or integer)", file=file, key=k)
        try:
            point[name] = Fraction(v) if isinstance(v, int) else _expr.constant(v)
        except InputError as e:
            raise e.located(file=file, key=k) from None
    return point


def _fact(ring: Ring, f, file, i) -> Fact:
    prefix = f"fact[{i}]."
    _check_type(f, dict, file, f"fact[{i}]")
    quantity = _require(f, "quantity", str, file, prefix)
    if quantity not in FACT_QUANTITIES:
        raise InputError(f"unknown quantity {quantity!r} (known: {', '.join(FACT_QUANTITIES)})",
                         file=file, key=prefix + "quantity")
    vtype, extra = FACT_QUANTITIES[quantity]
    _unknown(f, FACT_COMMON | set(extra), file, prefix)
    value = _require(f, "value", vtype, file, prefix)
    if quantity in CHOICES and value not in CHOICES[quantity]:
        raise InputError(f"expected one of {sorted(CHOICES[quantity])}", file=file, key=prefix + "value")
    source = _require(f, "source", str, file, prefix)
    fields = {k: _require(f, k, t, file, prefix) for k, t in extra.items() if k != "tolerance" or k in f}
    point = parse_point(ring, f.get("at", {}), file, prefix + "at")
    note = f.get("note")
    if note is not None:
        _check_type(note, str, file, prefix + "note")
    return Fact(quantity, value, source, point, fields, note, f"fact[{i}]")
