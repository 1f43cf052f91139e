"""`subcert smoothness`: the true C^N region of a one-parameter family on a window, proved and refuted on
whole intervals (analysis.smoothness), with --json, --plot, --cert and a progress bar on a terminal.

Bad input exits 2 with one line (InputError, located at the file and option); nothing is written then:
the certificate and the figure are written only after the computation succeeded.
"""

from __future__ import annotations

import json
import os
import sys
from fractions import Fraction

from ..analysis.smoothness import certificate_steps, smoothness_region, statement
from ..errors import DomainError, InputError
from ..report.figures import pyplot

MAX_SECONDS = 3600.0


def _constant(text: str, file: str, key: str) -> Fraction:
    from ..exact import expr

    try:
        return Fraction(expr.constant(text))
    except InputError as e:
        raise e.located(file=file, key=key) from None


def _parse_at(items, params, file) -> dict[str, Fraction]:
    point: dict[str, Fraction] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise InputError(f"expected NAME=VALUE, got {item!r}", file=file, key="--at")
        if name not in params:
            raise InputError(f"{name!r} is not a parameter of the family (parameters: "
                             f"{', '.join(params) or 'none'})", file=file, key="--at")
        if name in point:
            raise InputError(f"parameter {name!r} given twice", file=file, key="--at")
        point[name] = _constant(value, file, f"--at {name}")
    return point


def _window(text: str, file: str) -> tuple[Fraction, Fraction]:
    lo, sep, hi = text.partition(":")
    if not sep or not lo.strip() or not hi.strip():
        raise InputError(f"expected LO:HI with both ends, got {text!r}", file=file, key="--window")
    a, b = _constant(lo, file, "--window"), _constant(hi, file, "--window")
    if not a < b:
        raise InputError(f"the window [{a}, {b}] is empty", file=file, key="--window")
    return a, b


def _bar():
    """A progress display on a terminal (stderr), None otherwise."""
    stream = sys.stderr
    if not getattr(stream, "isatty", lambda: False)():
        return None

    def show(done: float, total: float):
        width = 30
        k = int(width * done / total) if total else width
        stream.write(f"\r[{'#' * k}{'.' * (width - k)}] {100 * done / total:5.1f}% of the window decided")
        stream.flush()
        if done >= total:
            stream.write("\r" + " " * (width + 40) + "\r")

    return show


def _text(region) -> str:
    fam = region.family
    lines = [f"C^{region.smoothness} in {fam.param} on [{region.window[0]}, {region.window[1]}]"
             + (f" (with {', '.join(f'{k} = {v}' for k, v in fam.fixed.items())})" if fam.fixed else "")
             + f": sigma multiplicity k = {fam.k}, threshold rho < {region.threshold}"]
    for label, ivs in (("proved", region.proved), ("refuted", region.refuted), ("undecided", region.undecided)):
        for a, b in ivs:
            lines.append(f"  {label:9} [{a}, {b}]  (~[{float(a):.10g}, {float(b):.10g}])")
    lines.append(f"  {len(region.pieces)} certified pieces, {region.seconds:.1f} s")
    if region.partial:
        lines.append(f"  partial: {region.reason}")
    lines.append(statement(region.smoothness))
    return "\n".join(lines)


def _certificate(region, file: str) -> dict:
    from ..certify.writer import FORMAT, inputs, tool_versions

    fam = region.family
    fixed = ", ".join(f"{k} = {v}" for k, v in fam.fixed.items())
    # the checker reads the scheme file and binds the family to it at this point: "NAME at p=v, q=v"
    subject_id = fam.name + (" at " + ", ".join(f"{k}={v}" for k, v in fam.fixed.items()) if fam.fixed else "")
    st = (f"C^{region.smoothness} of {fam.name} for {fam.param} in the proved intervals, not C^{region.smoothness} "
          f"in the refuted ones" + (f" ({fixed})" if fixed else "") + "; " + statement(region.smoothness))
    return {"format": FORMAT,
            "subject": {"kind": "smoothness", "id": subject_id, "statement": st, "verdict": "holds"},
            "inputs": inputs([file]), "tool": tool_versions(), "steps": certificate_steps(region)}


def figure(region, path: str) -> list[str]:
    """α's certified bounds on each piece (a lower bound on proved pieces, an upper bound on refuted ones;
    floats for the eye) and the proved/refuted/undecided bands: FILE.pdf and FILE.png."""
    plt = pyplot()

    fig, ax = plt.subplots(figsize=(4.2, 2.6))
    n = region.smoothness
    first = {"proved": True, "refuted": True}
    for p in region.pieces:
        up = p.verdict == "proved"
        colour = "tab:green" if up else "tab:red"
        label = None
        if first[p.verdict]:
            label = r"$\alpha >$ bound (C$^{%d}$ proved)" % n if up else r"$\alpha <$ bound (C$^{%d}$ refuted)" % n
            first[p.verdict] = False
        y = max(min(p.alpha_bound, n + 3), n - 3)
        ax.plot([float(p.lower), float(p.upper)], [y, y], color=colour, lw=1.2, label=label)
    ax.axhline(n, color="gray", lw=0.6, ls=":")
    ymin, ymax = ax.get_ylim()
    band = (ymax - ymin) * 0.04
    for ivs, colour in ((region.proved, "tab:green"), (region.refuted, "tab:red"), (region.undecided, "gold")):
        for a, b in ivs:
            ax.axvspan(float(a), float(b), ymin=0, ymax=0.04, color=colour, lw=0)
    ax.set_ylim(ymin - band, ymax)
    ax.set_xlim(float(region.window[0]), float(region.window[1]))
    ax.set_xlabel(region.family.param)
    ax.set_ylabel(r"Hölder exponent $\alpha$")
    ax.legend(fontsize=6)
    fig.tight_layout()
    stem = os.path.splitext(path)[0]
    if os.path.dirname(stem):
        os.makedirs(os.path.dirname(stem), exist_ok=True)
    out = []
    for ext in (".pdf", ".png"):
        meta = {"CreationDate": None} if ext == ".pdf" else {"Software": None}  # deterministic files
        fig.savefig(stem + ext, dpi=200, metadata=meta)
        out.append(stem + ext)
    plt.close(fig)
    return out


def run(args) -> int:
    from ..scheme import load_scheme

    file = args.file
    scheme = load_scheme(file)
    point = _parse_at(args.at or [], scheme.params, file)
    window = _window(args.window, file)
    tol = None if args.tol is None else _constant(args.tol, file, "--tol")
    if tol is not None and tol <= 0:
        raise InputError("the tolerance must be positive", file=file, key="--tol")
    if not 0 < args.max_seconds <= MAX_SECONDS:
        raise InputError(f"--max-seconds must be in (0, {MAX_SECONDS:g}]", file=file, key="--max-seconds")
    if args.smoothness < 0:
        raise InputError("N must be >= 0", file=file, key="--smoothness")
    bar = None if args.json else _bar()
    try:
        region = smoothness_region(scheme, args.smoothness, window, param=args.param, at=point, tol=tol,
                                   max_seconds=args.max_seconds, progress=bar)
    except DomainError as e:
        raise InputError(str(e), file=file, key="--at") from None
    except InputError as e:
        raise e.located(file=file) from None
    out = region.as_dict()
    if args.cert:  # before the output: a closed pipe must not lose the certificate
        from ..certify.writer import write_certificate

        write_certificate(args.cert, _certificate(region, file))
        print(f"subcert: certificate written to {args.cert}", file=sys.stderr)
    if args.plot:
        out["plot"] = figure(region, args.plot)
    print(json.dumps(out, indent=2) if args.json else _text(region))
    return 0
