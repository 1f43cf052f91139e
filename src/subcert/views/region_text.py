"""The terminal views of the criterion regions (`subcert region`): exact ends, floats only as approximations."""

from __future__ import annotations

from ..analysis.region1d import Region1D


def _shown(e, digits: int, gap: str) -> str:
    """An end (or pole) exactly, then ≈ its decimal. The decimal is computed first: an end given by an isolating
    interval is printed with the interval its decimal refined (the same text whether or not the JSON view, which
    takes the decimals too, was made before)."""
    approx = float(e)
    return f"{e}{gap}(≈ {approx:.{digits}g})"


def text_1d(reg: Region1D) -> str:
    lines = [f"C^{reg.n - 1} by ||(1/m S_{reg.n})^{reg.L}||_inf < 1, exactly, for {reg.param} in:"]
    if not reg.intervals:
        lines.append("  (nowhere in the window)")
    for iv in reg.intervals:
        lo = "-inf" if iv.lower is None else _shown(iv.lower, 12, "  ")
        hi = "+inf" if iv.upper is None else _shown(iv.upper, 12, "  ")
        lines.append(f"  ({lo},\n   {hi})")
    if reg.poles:
        lines.append("the window contains poles of the family, where it is split: "
                     + ", ".join(_shown(p, 6, " ") for p in reg.poles))
    return "\n".join(lines)


def text_2d(res) -> str:
    a = res.areas
    total = a["total"]
    (x0, x1), (y0, y1) = res.box
    return (f"boxes over {res.params[0]} in [{x0}, {x1}] x {res.params[1]} in [{y0}, {y1}]: "
            f"inside {float(a['inside_area']):.6g}, "
            f"outside {float(a['outside_area']):.6g}, undecided {float(a['undecided_area']):.6g} "
            f"({100 * float(a['undecided_area'] / total):.4f}% of the window)"
            + ("  [partial: stopped by the time limit]" if res.partial else ""))


def text_2d_exact(r) -> str:
    d = r.as_dict()["counts"]
    (x0, x1), (y0, y1) = r.box
    bps = ", ".join(str(p) for p in r.boundary_polynomials()) or "none"
    return (f"exact region over {r.params[0]} in [{x0}, {x1}] x {r.params[1]} in [{y0}, {y1}]: "
            f"{d['columns']} columns, {d['sectors']} sectors ({d['inside_sectors']} inside); "
            f"boundary curves: {bps}")
