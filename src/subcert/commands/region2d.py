"""`subcert region --box`: the certified region of the norm criterion in two parameters, by boxes (interval
branch-and-bound), by the exact decomposition, or both with a check that they agree (analysis.region), printed by
views.region_text / the results' own JSON. cli.run_command runs this module for `region` with --box; the checks
before the work, the error messages and the output are commands.region's (:func:`prepare`, :func:`located`,
:func:`emit`).

Imports matplotlib (report.region_figures) only with --plot. Exit 1 when the two methods disagree.
"""

from __future__ import annotations

from .. import options
from ..analysis.region import agreement, region_2d, region_2d_exact
from ..errors import InputError
from ..views.progress import progress_bar
from ..views.region_text import text_2d, text_2d_exact
from .common import EXIT_FAIL, EXIT_OK, naming, suffixed
from .region import emit, located, prepare


def run(args) -> int:
    orders, scheme, point = prepare(args)
    several = len(orders) > 1
    results, code = [], EXIT_OK
    with located(args.file):
        if point:
            scheme = scheme.at(point)
        free = list(scheme.params)
        box = options.parse_box(args.box, free, file=args.file)
        if len(box) != 2 or len(free) != 2:
            raise InputError("a two-parameter region needs exactly two free parameters, each with a --box",
                             file=args.file, key="--box")
        b2 = (box[free[0]], box[free[1]])
        for n in orders:
            out, text, ok = _region_2d_one(args, scheme, n, b2, suffixed(args.plot, n, several))
            results.append((out, text))
            code = code if ok else EXIT_FAIL
    emit(args, results, several)
    return code


def _region_2d_one(args, scheme, n: int, box, plot: str | None) -> tuple[dict, str, bool]:
    """One order of a two-parameter region: (JSON object, text, whether the methods agree)."""

    def boxes():
        bar = None if args.json else progress_bar()
        return region_2d(scheme, n, args.L, box, workers=args.workers, max_seconds=args.max_seconds,
                         progress=(lambda x: bar(int(1000 * x), 1001, "decided area")) if bar else None)[0]

    if args.method in ("exact", "both"):
        ex, _ = region_2d_exact(scheme, n, args.L, box)
        out = ex.as_dict()
        out.pop("seconds", None)
        text = text_2d_exact(ex)
        if args.method == "both":
            res = boxes()
            out = {"exact": out, "boxes": res.as_dict(boxes=bool(args.json_boxes)), "agreement": agreement(ex, res)}
            text += "\n" + text_2d(res) + f"\nthe two methods agree: {out['agreement']['agree']}"
        if plot is not None:
            from ..report.region_figures import plot_2d_exact  # only with --plot: matplotlib

            with naming("--plot"):
                out["plot"] = plot_2d_exact(ex, plot)
        return out, text, args.method != "both" or out["agreement"]["agree"]
    res = boxes()
    out = res.as_dict(boxes=bool(args.json_boxes))
    if plot is not None:
        from ..report.region_figures import plot_2d  # only with --plot: matplotlib

        with naming("--plot"):
            out["plot"] = plot_2d(res, plot)
    return out, text_2d(res), True
