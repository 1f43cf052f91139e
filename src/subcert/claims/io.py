"""Reading claims files (TOML): the paper, its schemes and its claims. Data from strangers: checked key by key.

Guarantees of :func:`load_claims`: the whole file is read and validated before anything is computed -- every
claim against its kind's table in :mod:`.schema` (types, ranges, cross-references; unknown fields are errors),
every scheme file confined to the proofs tree by its real path and read with a size cap (:mod:`.paths`). Any
violation raises one InputError naming the file, the key and the reason; nothing else escapes.
"""

from __future__ import annotations

import os
import tomllib
from typing import Any

from ..atomic import read_input
from ..errors import InputError
from ..scheme.io import MAX_FILE_BYTES, parse_point, scheme_from_dict
from ..scheme.model import Scheme
from . import schema as S
from .model import Claim
from .paths import confined

TOP = {"paper", "scheme", "claim", "design", "figure"}
PAPER = {"title": S.Text(), "source": S.Text()}
PAPER_OPTIONAL = {"id": S.Text(), "note": S.Text()}
SCHEME = {"id": S.Text(), "file": S.Text("relative path")}
SCHEME_OPTIONAL = {"note": S.Text()}
CLAIM_COMMON = set(S.GENERAL)
FIGURE_REQUIRED = {"id": S.Text(), "scheme": S.SchemeRef()}
FIGURE_OPTIONAL = {"at": S.Spec(), "steps": S.Integer(1, 6), "caption": S.Text(), "claim": S.Text("claim id"),
                   "note": S.Text(), "curve": S.Spec(), "points": S.Integer(2, 101), "refine": S.Integer(0, 6)}


class ClaimsFile:
    def __init__(self, path: str, paper: dict, schemes: dict[str, Scheme], files: dict[str, str],
                 claims: list[Claim], designs: dict[str, dict] | None = None, figures: list[dict] | None = None):
        self.path, self.paper, self.schemes, self.files, self.claims = path, paper, schemes, files, claims
        self.designs = designs or {}
        self.figures = figures or []  # limit curves and basic limit functions for the report


def _toml(raw: bytes, file: str) -> dict:
    try:
        return tomllib.loads(raw.decode("utf-8"))
    except UnicodeDecodeError:
        raise InputError("not valid UTF-8", file=file) from None
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"not valid TOML: {e}", file=file) from None


def _list(data: dict, key: str, path: str, required: bool = False) -> list:
    if key not in data:
        if required:
            raise InputError("missing required key", file=path, key=key)
        return []
    v = data[key]
    if not isinstance(v, list) or (required and not v):
        raise InputError(f"must be a {'non-empty ' if required else ''}list of [[{key}]] tables", file=path, key=key)
    return v


def load_claims(path: str, kinds: dict[str, tuple[set, set]] | None = None) -> ClaimsFile:
    """Read and validate a claims file against :data:`.schema.KINDS` (``kinds``, the checks' registry, must
    name the same kinds: a kind without a check is refused).

    Scheme files are resolved relative to the claims file, confined to the proofs tree and loaded eagerly.
    """
    data = _toml(read_input(path, cap=MAX_FILE_BYTES, file=path), path)
    env = S.Env(path, {}, {})
    S.read_fields(data, {"paper": S.Record(PAPER, PAPER_OPTIONAL)}, {k: S.Spec() for k in TOP - {"paper"}}, env, "")
    paper = data["paper"]
    schemes: dict[str, Scheme] = {}
    files: dict[str, str] = {}
    for i, entry in enumerate(_list(data, "scheme", path)):
        key = f"scheme[{i}]."
        S.Record(SCHEME, SCHEME_OPTIONAL).read(entry, env, f"scheme[{i}]")
        sid, f = entry["id"], entry["file"]
        if sid in schemes:
            raise InputError(f"scheme id {sid!r} used twice", file=path, key=key + "id")
        real = confined(f, path, file=path, key=key + "file")
        shown = os.path.normpath(os.path.join(os.path.dirname(path), f))
        schemes[sid] = scheme_from_dict(_toml(read_input(real, cap=MAX_FILE_BYTES, file=shown), shown), file=shown)
        files[sid] = f
    env.schemes = schemes
    designs: dict[str, dict] = {}
    for i, d in enumerate(_list(data, "design", path)):
        S.read_design(d, i, env)
        if d["id"] in designs:
            raise InputError(f"design id {d['id']!r} used twice", file=path, key=f"design[{i}].id")
        designs[d["id"]] = dict(d)
    env.designs = designs
    claims: list[Claim] = []
    seen: set[str] = set()
    for i, c in enumerate(_list(data, "claim", path, required=True)):
        fields: dict[str, Any] = S.read_claim(c, i, env)
        cid, kind = c["id"], c["kind"]
        if cid in seen:
            raise InputError(f"claim id {cid!r} used twice", file=path, key=f"claim[{i}].id")
        seen.add(cid)
        if kinds is not None and kind not in kinds:
            raise InputError(f"no check for the claim kind {kind!r} (checked: {', '.join(sorted(kinds))})",
                             file=path, key=f"claim[{i}].kind")
        claims.append(Claim(cid, c["location"], c["statement"], kind, c.get("scheme"), fields, c.get("note")))
    figures = []
    for i, f in enumerate(_list(data, "figure", path)):
        key = f"figure[{i}]."
        if not isinstance(f, dict):
            raise InputError("must be a table", file=path, key=f"figure[{i}]")
        f = S.read_fields(f, FIGURE_REQUIRED, FIGURE_OPTIONAL, env, key)
        fid = f["id"]
        if not fid.replace("-", "").replace("_", "").isalnum():
            raise InputError("a figure id may use letters, digits, '-' and '_' only", file=path, key=key + "id")
        sid = f["scheme"]
        steps = f.get("steps", 3)
        if "claim" in f and f["claim"] not in seen:
            raise InputError(f"figure names a missing claim {f['claim']!r}", file=path, key=key + "claim")
        at = parse_point(schemes[sid].ring, f.get("at", {}), path, key + "at")
        curve = None
        if "curve" in f:  # the certified Hölder exponent along one parameter: NAME = "LO:HI"
            c = f["curve"]
            if not isinstance(c, dict) or len(c) != 1 or next(iter(c)) not in schemes[sid].params \
                    or next(iter(c)) in at:
                raise InputError("curve must be a table with one free parameter, e.g. { mu3 = \"0.36:0.39\" }",
                                 file=path, key=key + "curve")
            (name, rng), = c.items()
            env.scheme = schemes[sid]
            S.Window().read(c, env, key + "curve")  # bounded, lo < hi exactly
            lo, hi = (S.Number().exact(t.strip(), env, key + "curve") for t in rng.split(":"))
            pts, ref = f.get("points", 11), f.get("refine", 0)
            curve = {"param": name, "lo": lo, "hi": hi, "points": pts, "refine": ref}
        for k in ("points", "refine"):
            if k in f and curve is None:
                raise InputError("only a figure with a 'curve' takes this field", file=path, key=key + k)
        unset = [p for p in schemes[sid].params if p not in at and not (curve and p == curve["param"])]
        if unset:
            raise InputError(f"a figure needs every parameter fixed; unset: {', '.join(unset)}", file=path,
                             key=key + "at")
        figures.append({"id": fid, "scheme": sid, "at": at, "steps": steps, "curve": curve,
                        "caption": f.get("caption", ""),
                        "claim": f.get("claim")})
    return ClaimsFile(path, dict(paper), schemes, files, claims, designs, figures)
