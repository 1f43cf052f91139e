"""`subcert region`: the certified region of the norm criterion in one parameter, exactly (analysis.region1d),
printed by views.region_text / views.region_json; with --box, cli.run_command runs commands.region2d instead
(two parameters: boxes or the exact decomposition), which shares :func:`prepare`, :func:`located` and
:func:`emit` with this module, so that a one-parameter region imports neither 2-D engine.

Imports matplotlib (report.region_figures) only with --plot and the certificate producers only with --cert.
Bad input exits 2 with one line; an output path is checked before any work.
"""

from __future__ import annotations

import contextlib
import json
from fractions import Fraction

from .. import options
from ..analysis.region1d import regions_1d
from ..errors import DomainError, InputError, ResourceError
from ..scheme import Scheme, load_scheme
from ..views.region_json import region_1d_dict
from ..views.region_text import text_1d
from .common import EXIT_OK, MAX_REGION_L, naming, outputs, parse_at, suffixed, write_cert

MAX_WORKERS = 256  # processes for the box search


def prepare(args) -> tuple[list[int], Scheme, dict[str, Fraction]]:
    """(the orders, the scheme, the --at point) after the checks every region makes first, in this order: the
    output paths, --smoothness, --L, --workers, --max-seconds, the scheme file, --at."""
    outputs(args, "--plot", "--cert")
    orders = options.parse_orders(args.smoothness, file=args.file)
    options.int_in_range(args.L, 1, MAX_REGION_L, key="--L", file=args.file)
    options.int_in_range(args.workers, 1, MAX_WORKERS, key="--workers", file=args.file)
    options.seconds(args.max_seconds, file=args.file)
    scheme = load_scheme(args.file)
    return orders, scheme, parse_at(args.at or [], scheme.params, args.file)


@contextlib.contextmanager
def located(file: str):
    """The errors of a region computation as one InputError naming the scheme file (and --L for a size limit)."""
    try:
        yield
    except DomainError as e:
        raise InputError(str(e), file=file) from None
    except ResourceError as e:
        raise InputError(str(e).replace("--max-L", "--L"), file=file, key="--L") from None
    except InputError as e:
        raise e.located(file=file) from None


def emit(args, results: list[tuple[dict, str]], several: bool) -> None:
    """Print the results: one JSON object (a list of them for several orders) with --json, else the texts."""
    if args.json:
        print(json.dumps(results[0][0] if not several else [o for o, _ in results], indent=2))
    else:
        print("\n\n".join(t for _, t in results))


def run(args) -> int:
    orders, scheme, point = prepare(args)
    several = len(orders) > 1
    results = []
    with located(args.file):
        if point:
            scheme = scheme.at(point)
        free = list(scheme.params)
        if args.param:
            if args.param not in free:
                raise InputError(f"unknown or fixed parameter {args.param!r} (free: {', '.join(free) or 'none'})",
                                 file=args.file, key="--param")
            if free != [args.param]:
                others = ", ".join(p for p in free if p != args.param)
                raise InputError(f"fix the other parameters with --at ({others})", file=args.file, key="--param")
        if len(free) != 1:
            raise InputError(f"a one-parameter region needs exactly one free parameter (free: "
                             f"{', '.join(free) or 'none'}); fix the others with --at, or give two --box ranges",
                             file=args.file, key="--param")
        window = options.parse_window(args.window, file=args.file)
        for n, reg, formula in regions_1d(scheme, orders, args.L, window):
            # only the view that is printed (text_1d reads each decimal before the exact end, as after the JSON view)
            out, text = (region_1d_dict(reg), "") if args.json else ({}, text_1d(reg))
            plot = suffixed(args.plot, n, several)
            if plot is not None:
                from ..report.region_figures import plot_1d  # only with --plot: matplotlib

                with naming("--plot"):
                    out["plot"] = plot_1d(reg, formula, plot, window)
            if args.cert is not None:  # before the output: a closed pipe must not lose the certificate
                from ..certify.assemble import region_certificate  # only with --cert

                write_cert(region_certificate(scheme, reg, args.file, n, args.L),
                           suffixed(args.cert, n, several, ".cert.json"), "region")
            results.append((out, text))
    emit(args, results, several)
    return EXIT_OK
