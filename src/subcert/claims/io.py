"""Reading claims files (TOML): the paper, its schemes and its claims. Data from strangers: checked key by key."""

from __future__ import annotations

import os
from typing import Any

from ..errors import InputError
from ..scheme import load_scheme
from ..scheme.io import _check_type, _require, _unknown, read_toml
from ..scheme.model import Scheme
from .model import Claim

TOP = {"paper", "scheme", "claim", "design", "figure"}
PAPER = {"title", "source", "id", "note"}
SCHEME = {"id", "file", "note"}
CLAIM_COMMON = {"id", "location", "statement", "kind", "scheme", "note"}
DESIGN = {"id", "arity", "tau", "T", "parameters", "unknowns", "ansatz", "eliminate", "values", "note"}
FIGURE = {"id", "scheme", "at", "steps", "caption", "claim", "note", "curve", "points", "refine"}


class ClaimsFile:
    def __init__(self, path: str, paper: dict, schemes: dict[str, Scheme], files: dict[str, str],
                 claims: list[Claim], designs: dict[str, dict] | None = None, figures: list[dict] | None = None):
        self.path, self.paper, self.schemes, self.files, self.claims = path, paper, schemes, files, claims
        self.designs = designs or {}
        self.figures = figures or []  # limit curves and basic limit functions for the report


def load_claims(path: str, kinds: dict[str, tuple[set, set]]) -> ClaimsFile:
    """Read and validate a claims file; ``kinds`` maps each kind to (required fields, optional fields).

    Scheme files are resolved relative to the claims file and loaded (and validated) eagerly.
    """
    data = read_toml(path)
    _unknown(data, TOP, path)
    paper = _check_type(_require(data, "paper", dict, path), dict, path, "paper")
    _unknown(paper, PAPER, path, "paper.")
    for k in ("title", "source"):
        _require(paper, k, str, path, "paper.")
    base = os.path.dirname(os.path.abspath(path))
    schemes: dict[str, Scheme] = {}
    files: dict[str, str] = {}
    for i, entry in enumerate(_check_type(data.get("scheme", []), list, path, "scheme")):
        key = f"scheme[{i}]."
        _check_type(entry, dict, path, f"scheme[{i}]")
        _unknown(entry, SCHEME, path, key)
        sid = _require(entry, "id", str, path, key)
        f = _require(entry, "file", str, path, key)
        if sid in schemes:
            raise InputError(f"scheme id {sid!r} used twice", file=path, key=key + "id")
        full = os.path.normpath(os.path.join(base, f))
        root = os.path.dirname(base)  # the proofs tree: a paper may cite the literature corpus beside it
        if os.path.isabs(f) or not full.startswith(root + os.sep):
            raise InputError("a scheme file must be a relative path inside the proofs tree", file=path,
                             key=key + "file")
        schemes[sid] = load_scheme(full)
        files[sid] = f
    designs: dict[str, dict] = {}
    for i, d in enumerate(_check_type(data.get("design", []), list, path, "design")):
        key = f"design[{i}]."
        _check_type(d, dict, path, f"design[{i}]")
        _unknown(d, DESIGN, path, key)
        for k in ("id", "arity", "tau", "T", "parameters", "unknowns", "ansatz", "values"):
            _require(d, k, object, path, key)
        designs[d["id"]] = dict(d)
    claims: list[Claim] = []
    seen: set[str] = set()
    for i, c in enumerate(_check_type(_require(data, "claim", list, path), list, path, "claim")):
        key = f"claim[{i}]."
        _check_type(c, dict, path, f"claim[{i}]")
        cid = _require(c, "id", str, path, key)
        if cid in seen:
            raise InputError(f"claim id {cid!r} used twice", file=path, key=key + "id")
        seen.add(cid)
        kind = _require(c, "kind", str, path, key)
        if kind not in kinds:
            raise InputError(f"unknown claim kind {kind!r} (known: {', '.join(sorted(kinds))})", file=path,
                             key=key + "kind")
        required, optional = kinds[kind]
        _unknown(c, CLAIM_COMMON | required | optional, path, key)
        for r in sorted(required):
            _require(c, r, object, path, key)
        for k in ("location", "statement"):
            _require(c, k, str, path, key)
        sid = c.get("scheme")
        if sid is not None and sid not in schemes:
            raise InputError(f"claim names a missing scheme {sid!r} (schemes: {', '.join(schemes) or 'none'})",
                             file=path, key=key + "scheme")
        fields: dict[str, Any] = {k: v for k, v in c.items() if k not in CLAIM_COMMON}
        claims.append(Claim(cid, c["location"], c["statement"], kind, sid, fields, c.get("note")))
    for c in claims:
        if "design" in c.fields and c.fields["design"] not in designs:
            raise InputError(f"claim names a missing design {c.fields['design']!r}", file=path, key=f"{c.id}.design")
    figures = []
    for i, f in enumerate(_check_type(data.get("figure", []), list, path, "figure")):
        key = f"figure[{i}]."
        _check_type(f, dict, path, f"figure[{i}]")
        _unknown(f, FIGURE, path, key)
        fid = _require(f, "id", str, path, key)
        if not fid.replace("-", "").replace("_", "").isalnum():
            raise InputError("a figure id may use letters, digits, '-' and '_' only", file=path, key=key + "id")
        sid = _require(f, "scheme", str, path, key)
        if sid not in schemes:
            raise InputError(f"figure names a missing scheme {sid!r}", file=path, key=key + "scheme")
        steps = f.get("steps", 3)
        if not isinstance(steps, int) or isinstance(steps, bool) or not 1 <= steps <= 6:
            raise InputError("steps must be an integer from 1 to 6", file=path, key=key + "steps")
        if "claim" in f and f["claim"] not in seen:
            raise InputError(f"figure names a missing claim {f['claim']!r}", file=path, key=key + "claim")
        from ..scheme.io import parse_point

        at = parse_point(schemes[sid].ring, f.get("at", {}), path, key + "at")
        curve = None
        if "curve" in f:  # the certified Hölder exponent along one parameter: NAME = "LO:HI"
            from ..region import parse_window

            c = _check_type(f["curve"], dict, path, key + "curve")
            if len(c) != 1 or next(iter(c)) not in schemes[sid].params or next(iter(c)) in at:
                raise InputError("curve must be a table with one free parameter, e.g. { mu3 = \"0.36:0.39\" }",
                                 file=path, key=key + "curve")
            (name, rng), = c.items()
            try:
                lo, hi = parse_window(str(rng))
            except InputError as e:
                raise e.located(file=path, key=key + "curve") from None
            if lo is None or hi is None:
                raise InputError("the curve needs both ends", file=path, key=key + "curve")
            pts, ref = f.get("points", 11), f.get("refine", 0)
            for k, v, top in (("points", pts, 101), ("refine", ref, 6)):
                if not isinstance(v, int) or isinstance(v, bool) or not (2 if k == "points" else 0) <= v <= top:
                    raise InputError(f"{k} must be an integer up to {top}", file=path, key=key + k)
            curve = {"param": name, "lo": lo, "hi": hi, "points": pts, "refine": ref}
        unset = [p for p in schemes[sid].params if p not in at and not (curve and p == curve["param"])]
        if unset:
            raise InputError(f"a figure needs every parameter fixed; unset: {', '.join(unset)}", file=path,
                             key=key + "at")
        figures.append({"id": fid, "scheme": sid, "at": at, "steps": steps, "curve": curve,
                        "caption": str(_check_type(f.get("caption", ""), str, path, key + "caption")),
                        "claim": f.get("claim")})
    return ClaimsFile(path, dict(paper), schemes, files, claims, designs, figures)
