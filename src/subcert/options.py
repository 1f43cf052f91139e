"""Readers of option values (the command line's, and the same values in claims files): windows, boxes, points,
orders, counts and durations. Values are data from strangers: read with the safe expression parser, never
evaluated; every reader either returns a checked value or raises InputError naming the option (``key``) and
the reason.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Iterable, Sequence

from .atomic import check_path
from .errors import InputError
from .exact import expr as _expr

# options whose values may start with '-' (a negative number: `--window -1:1`, `--box w=-1:1`, `--at w=-1`)
DASH_VALUE_OPTIONS = ("--window", "--box", "--at", "--curve")
MAX_ORDERS = 16  # smoothness orders in one `region --smoothness 0,1,...` call


def exact_value(text: str, *, key: str, file: str | None = None) -> Fraction:
    """The exact rational a constant expression denotes ("3/8", "-0.25", "2^-3"), within the parser's limits."""
    try:
        return _expr.constant(text)
    except InputError as e:
        raise e.located(file=file, key=key) from None


def parse_window(text: str | None, *, key: str = "--window", file: str | None = None,
                 bounded: bool = False) -> tuple[Fraction | None, Fraction | None]:
    """LO:HI with exact ends; an empty end is unbounded (an error when ``bounded``); LO < HI when both are given.
    None gives (None, None)."""
    if text is None:
        return None, None
    if not isinstance(text, str):
        raise InputError(f"expected LO:HI, got {type(text).__name__}", file=file, key=key)
    lo, sep, hi = text.partition(":")
    if not sep:
        raise InputError(f"expected LO:HI, got {_expr.clip(text)!r}", file=file, key=key)
    out = [None if not part.strip() else exact_value(part, key=key, file=file) for part in (lo, hi)]
    if bounded and (out[0] is None or out[1] is None):
        raise InputError("both ends are needed", file=file, key=key)
    if out[0] is not None and out[1] is not None and not out[0] < out[1]:
        raise InputError(f"empty window [{_expr.clip(str(out[0]))}, {_expr.clip(str(out[1]))}]", file=file,
                         key=key)
    return out[0], out[1]


def _name_value(item: str, key: str, file: str | None, what: str) -> tuple[str, str]:
    name, sep, value = item.partition("=")
    name = name.strip()
    if not sep or not name:
        raise InputError(f"expected {what}, got {_expr.clip(item)!r}", file=file, key=key)
    return name, value


def parse_at(items: Iterable[str], params: Sequence[str], *, file: str | None = None,
             key: str = "--at") -> dict[str, Fraction]:
    """NAME=VALUE items as {parameter: exact value}: known parameters, each at most once."""
    point: dict[str, Fraction] = {}
    for item in items:
        name, value = _name_value(item, key, file, "NAME=VALUE")
        if name not in params:
            known = ", ".join(params) if params else "the scheme has none"
            raise InputError(f"unknown parameter {_expr.clip(name)!r} (parameters: {known})", file=file, key=key)
        if name in point:
            raise InputError(f"parameter {name!r} given twice", file=file, key=key)
        point[name] = exact_value(value, key=f"{key} {name}", file=file)
    return point


def parse_box(items: Iterable[str], free: Sequence[str], *, file: str | None = None,
              key: str = "--box") -> dict[str, tuple[Fraction, Fraction]]:
    """NAME=LO:HI items as {parameter: (lo, hi)}: free parameters, each at most once, both ends given."""
    box: dict[str, tuple[Fraction, Fraction]] = {}
    for item in items:
        name, rng = _name_value(item, key, file, "NAME=LO:HI")
        if name not in free:
            raise InputError(f"expected NAME=LO:HI with NAME a free parameter ({', '.join(free) or 'none'}), "
                             f"got {_expr.clip(item)!r}", file=file, key=key)
        if name in box:
            raise InputError(f"parameter {name!r} given twice", file=file, key=key)
        box[name] = parse_window(rng, key=key, file=file, bounded=True)
    return box


def parse_orders(text: str, *, key: str = "--smoothness", file: str | None = None) -> list[int]:
    """A comma-separated list of distinct smoothness orders N >= 0 ("1", "0,1,2"), at most MAX_ORDERS."""
    parts = [p.strip() for p in str(text).split(",")]
    if not parts or any(not p.isascii() or not p.isdigit() or len(p) > 4 for p in parts):
        raise InputError(f"expected N or N,N,... with each N an integer from 0 to 9999, got "
                         f"{_expr.clip(str(text))!r}", file=file, key=key)
    orders = [int(p) for p in parts]
    if len(set(orders)) != len(orders):
        raise InputError("an order is given twice", file=file, key=key)
    if len(orders) > MAX_ORDERS:
        raise InputError(f"more than {MAX_ORDERS} orders", file=file, key=key)
    return orders


def int_in_range(value: int | None, lo: int, hi: int | None, *, key: str, file: str | None = None) -> int | None:
    """``value`` if lo <= value <= hi (hi None: no upper bound); None passes (an absent option)."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"expected an integer, got {type(value).__name__}", file=file, key=key)
    if value < lo or (hi is not None and value > hi):
        bound = f"from {lo} to {hi}" if hi is not None else f"at least {lo}"
        raise InputError(f"must be {bound}, got {value}", file=file, key=key)
    return value


def seconds(value: float, *, key: str = "--max-seconds", file: str | None = None, most: float = 86_400.0) -> float:
    """A time budget: a finite number of seconds, more than 0 and at most ``most`` (a day)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or not 0 < value <= most:
        raise InputError(f"must be a number of seconds, more than 0 and at most {most:g}", file=file, key=key)
    return float(value)


def path_value(value: str | None, *, key: str) -> str | None:
    """An output or input path given to an option: None (absent) passes; else non-empty, no null byte."""
    if value is None:
        return None
    return check_path(value, key=key)


def join_dash_values(argv: Sequence[str], options: Iterable[str] = DASH_VALUE_OPTIONS) -> list[str]:
    """``argv`` with ``OPT VALUE`` joined into ``OPT=VALUE`` for the options in ``options`` when VALUE starts
    with a single '-' (a negative number): argparse would read `--window -1:1` as a missing value followed by
    an unknown option. Everything else is unchanged (`--window --json` is still a missing value)."""
    opts = set(options)
    out: list[str] = []
    i = 0
    argv = list(argv)
    while i < len(argv):
        a = argv[i]
        if a == "--":  # everything after it is positional
            out.extend(argv[i:])
            break
        nxt = argv[i + 1] if i + 1 < len(argv) else ""
        if a in opts and nxt.startswith("-") and not nxt.startswith("--") and nxt != "-h":
            out.append(f"{a}={argv[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out
