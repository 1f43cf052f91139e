"""`subcert regularity`: certified bounds on the Hoelder exponent (joint spectral radius) of one scheme, or
along a parameter with --curve (exact grid points, a certified best point when there is one).

Bounds are exact rationals (floats beside them for people); matplotlib only with --plot, the certificate
producers only with --cert. Bad input exits 2 with one line.
"""

from __future__ import annotations

import json
from fractions import Fraction

from .. import options
from ..analysis.regularity import holder_exponent, refined_curve
from ..errors import DomainError, InputError
from ..scheme import load_scheme
from ..views.progress import progress_bar
from ..views.regularity import holder_json, holder_text
from .common import EXIT_OK, naming, outputs, parse_at, write_cert


def run(args) -> int:
    outputs(args, "--plot", "--cert")
    options.seconds(args.max_seconds, file=args.file)
    if args.max_length < 1 or args.max_length > 30:
        raise InputError("--max-length must be from 1 to 30", file=args.file, key="--max-length")
    scheme = load_scheme(args.file)
    point = parse_at(args.at or [], scheme.params, args.file)
    kw = {"max_length": args.max_length, "max_seconds": args.max_seconds}
    try:
        if args.curve:
            name, sep, rng = args.curve.partition("=")
            if not sep or name not in scheme.params or name in point:
                raise InputError(f"expected NAME=LO:HI with NAME a free parameter, got {args.curve!r}",
                                 file=args.file, key="--curve")
            lo, hi = options.parse_window(rng, key="--curve", file=args.file, bounded=True)
            unset = [p for p in scheme.params if p != name and p not in point]
            if unset:
                raise InputError(f"fix the other parameters with --at (unset: {', '.join(unset)})", file=args.file,
                                 key="--at")
            if not 2 <= args.points <= 2000:
                raise InputError("--points must be from 2 to 2000", file=args.file, key="--points")
            if not 0 <= args.refine <= 10:
                raise InputError("--refine must be from 0 to 10", file=args.file, key="--refine")
            bar = None if args.json else progress_bar()
            best, h = refined_curve(scheme, name, Fraction(lo), Fraction(hi), args.points, args.refine, point,
                                    progress=(lambda i, n, r: bar(i - 1, n, f"{name} grid {r + 1}")) if bar else None,
                                    **kw)
            out = {"param": name, "fixed": {k: str(v) for k, v in point.items()}, "refine": args.refine,
                   "final_grid_step": str(h),
                   "points": [{"value": str(v), **holder_json(h)} for v, h in best.curve],
                   "best": {"value": None if best.value is None else str(best.value),
                            "certified_best_of_grid": best.is_certified_best,
                            "not_excluded": [str(v) for v in best.not_excluded], "statement": best.statement}}
            if args.plot is not None:
                from ..report.region_figures import holder_curve_figure  # only with --plot: matplotlib

                with naming("--plot"):
                    out["plot"] = holder_curve_figure(best, name, args.plot)
            if args.json:
                print(json.dumps(out, indent=2))
            else:
                for v, h in best.curve:
                    up = "inf" if h.upper is None else f"{h.upper_float:.7f}"
                    print(f"  {name} = {str(v):>14}  {h.lower_float:.7f} <= alpha <= {up}")
                print(best.statement)
            return EXIT_OK
        if point:
            scheme = scheme.at(point)
        h = holder_exponent(scheme, **kw)
    except DomainError as e:
        raise InputError(str(e), file=args.file, key="--at") from None
    except InputError as e:
        raise e.located(file=args.file) from None
    if args.cert is not None:  # before the output: a closed pipe must not lose the certificate
        from ..certify.assemble import regularity_certificate  # only with --cert

        write_cert(regularity_certificate(scheme, h, args.file), args.cert, "result")
    print(json.dumps(holder_json(h), indent=2) if args.json else holder_text(h))
    return EXIT_OK
