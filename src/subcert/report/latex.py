"""The LaTeX certificate report of an audit: one view of the AuditReport, like its JSON and its text.

Nothing is recomputed here: every number and formula comes from the AuditReport (verdicts, reasons, exact
evidence, corrections). Strings in the report come from claims files and papers, i.e. from strangers: every one
of them is escaped for LaTeX (:func:`escape`) or, where it is an expression, read by the safe parser
(:mod:`subcert.exact.expr`, never ``eval``/``sympify``) and printed by SymPy's LaTeX printer; what does not
parse is typeset verbatim (escaped). The output is deterministic: no dates, stable ordering.

API::

    render_certificate(report, figures=()) -> str          # the whole .tex document
    write_certificate(report, reports_dir="reports", figures=()) -> str   # reports/<paper>/certificate.tex
    compile_pdf(tex_path, timeout=300) -> (ok, message)    # latexmk -pdf, deterministic where possible
    report_from_dict(d) -> AuditReport                     # from audit.json (AuditReport.as_dict())
    escape(text) -> str;  math_display(text) -> str | None
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import tempfile
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Iterable, Sequence

from ..claims.model import VERDICTS, AuditReport, Claim, ClaimResult, Verdict
from ..errors import InputError
from ..exact import expr as _expr

# ---------------------------------------------------------------------------------------------------------
# escaping

_ESCAPES = {
    "\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&", "%": r"\%", "#": r"\#",
    "_": r"\_", "^": r"\textasciicircum{}", "~": r"\textasciitilde{}",
    # OT1 (the default encoding; T1 fonts are not in texlive-latex-*) has no glyphs for | < > in text
    "|": r"\textbar{}", "<": r"\textless{}", ">": r"\textgreater{}",
}
_UNICODE = {
    "≈": r"\ensuremath{\approx}", "‖": r"\ensuremath{\|}", "∞": r"\ensuremath{\infty}", "≤": r"\ensuremath{\le}",
    "≥": r"\ensuremath{\ge}", "≠": r"\ensuremath{\neq}", "−": r"\ensuremath{-}", "·": r"\ensuremath{\cdot}",
    "×": r"\ensuremath{\times}", "±": r"\ensuremath{\pm}", "∈": r"\ensuremath{\in}", "→": r"\ensuremath{\to}",
    "⇒": r"\ensuremath{\Rightarrow}", "⇔": r"\ensuremath{\Leftrightarrow}", "Σ": r"\ensuremath{\Sigma}",
    "Π": r"\ensuremath{\Pi}", "√": r"\ensuremath{\surd}", "…": r"\dots{}", "–": "--", "—": "---",
    "‘": "`", "’": "'", "“": "``", "”": "''", "²": r"\ensuremath{^2}", "³": r"\ensuremath{^3}",
    "é": r"\'e", "è": r"\`e", "ä": r"\"a", "ö": r"\"o", "ü": r"\"u", "ß": r"\ss{}", "á": r"\'a", "ó": r"\'o",
}
_GREEK = ("alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi pi rho sigma tau upsilon "
          "phi chi psi omega").split()
_UNICODE.update({chr(0x3B1 + i): rf"\ensuremath{{\{g}}}" for i, g in enumerate(
    "alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi omicron pi rho varsigma sigma tau "
    "upsilon varphi chi psi omega".split()) if g != "omicron"})


def escape(text: Any, breakable: bool = False) -> str:
    """``text`` (any value; str() of it) as LaTeX text that typesets the same characters.

    Guarantees: the result contains no active LaTeX syntax from the input — every one of ``\\ { } $ & % # _ ^ ~``
    (and ``| < >``) becomes a text command, non-ASCII characters outside a small table of symbols become
    ``[U+XXXX]``, control characters become spaces. With ``breakable`` a line break is allowed after operators,
    commas and every 16 characters of a long unbroken run (for formulas typeset as text).
    """
    s = str(text)
    out: list[str] = []
    run = 0
    for ch in s:
        if ch in _ESCAPES:
            out.append(_ESCAPES[ch])
        elif ch == "\n" or ch == "\t" or ch == "\r":
            out.append(" ")
        elif ord(ch) < 32 or ord(ch) == 127:
            out.append(" ")
        elif ord(ch) > 126:
            out.append(_UNICODE.get(ch, f"[U+{ord(ch):04X}]"))
        else:
            out.append(ch)
        if ch == " ":
            run = 0
            continue
        run += 1
        if breakable and (ch in "+-*/,=(|;" or run >= 16):
            out.append(r"\allowbreak{}")
            run = 0
    return "".join(out)


def _tt(text: Any) -> str:
    """Breakable typewriter text (for identifiers, file names, unparsed formulas)."""
    return r"\texttt{" + escape(text, breakable=True) + "}"


# ---------------------------------------------------------------------------------------------------------
# formulas: safe parse -> exact factorisation (FLINT) -> SymPy LaTeX, broken into lines of bounded width

WIDTH = 86  # display-line width, in "characters" of math as _sw estimates them (the text block holds ~100)
_W = [WIDTH]  # the width in force (math_display narrows it inside nested lists)
_NAME = re.compile(r"[^\W\d]\w*")
_MAX_FORMULA = 50_000


def _math_name_ok(name: str) -> bool:
    if name == "sqrt":
        return True
    base = name.rstrip("0123456789")
    return base in _GREEK or (len(base) <= 2 and base.isascii() and base.isalpha())


def _sym_width(name: str) -> float:
    base = name.rstrip("0123456789")
    return 1 + 0.7 * (len(name) - len(base)) + (0 if base in _GREEK or len(base) == 1 else len(base) - 1)


def _sw(e) -> float:
    """An estimate of the typeset width of a SymPy expression (for line breaking only)."""
    import sympy

    if e.is_Integer:
        return len(str(abs(int(e)))) * 1.0 + (1 if e < 0 else 0)
    if e.is_Rational:
        return max(len(str(abs(e.p))), len(str(e.q))) + (1 if e < 0 else 0) + 0.5
    if e.is_Symbol:
        return _sym_width(e.name)
    if e.is_Add:
        return sum(_sw(a) + 2 for a in e.args) - 2
    if e.is_Pow:
        b, x = e.args
        if x == sympy.Rational(1, 2):
            return _sw(b) + 1.5
        if x.is_negative:
            return _sw(b ** (-x))
        return _sw(b) + (2 if b.is_Add else 0) + 0.7 * len(str(x))
    if e.is_Mul:
        n, d = sympy.fraction(e)
        if d != 1:
            return max(_sw(n), _sw(d)) + 1
        return sum(_sw(a) + (2 if a.is_Add else 0) for a in e.args) + 0.3 * len(e.args)
    return float(len(str(e)))


Token = tuple[str, float]  # an unbreakable piece of a formula and its width


def _latex(e) -> str:
    import sympy

    return sympy.latex(e)


def _sum_tokens(e, opener: str = "", closer: str = "") -> list[Token]:
    """Tokens of a sum, one per term (breaks allowed between terms), wrapped in opener/closer."""
    terms = e.as_ordered_terms() if e.is_Add else [e]
    toks: list[Token] = []
    for i, t in enumerate(terms):
        if i == 0:
            toks.append((_latex(t), _sw(t)))
        elif t.could_extract_minus_sign():
            toks.append(("- " + _latex(-t), _sw(-t) + 2))
        else:
            toks.append(("+ " + _latex(t), _sw(t) + 2))
    return _wrap(toks, opener, closer)


def _wrap(toks: list[Token], opener: str, closer: str) -> list[Token]:
    if not toks:
        return [(opener + closer, 2)]
    first, last = toks[0], toks[-1]
    toks = list(toks)
    toks[0] = (opener + " " + first[0], first[1] + (1 if opener else 0))
    toks[-1] = (toks[-1][0] + " " + closer, toks[-1][1] + (1 if closer else 0)) if len(toks) > 1 else \
        (toks[0][0] + " " + closer, toks[0][1] + (1 if closer else 0))
    return toks


def _glue(toks: list[Token]) -> Token:
    return " ".join(t for t, _ in toks), sum(w for _, w in toks)


def _factor_tokens(P, e: int) -> list[Token]:
    """Tokens of P^e, P a polynomial (SymPy): one token when it fits, else one per term inside big parentheses."""
    sup = f"^{{{e}}}" if e != 1 else ""
    w = _sw(P) + (2 if P.is_Add else 0) + (0.7 * len(str(e)) if e != 1 else 0)
    if not P.is_Add:
        return [(_latex(P) + sup if not sup or P.is_Symbol else r"\left(" + _latex(P) + r"\right)" + sup, w)]
    if w <= _W[0]:
        return [(r"\left(" + _latex(P) + r"\right)" + sup, w)]
    return _poly_tokens(P, r"\Bigl(", r"\Bigr)" + sup)


def _poly_tokens(P, opener: str, closer: str) -> list[Token]:
    """A long polynomial: collected by powers of z when it has z and parameters (as in the literature:
    Σ_k c_k(params) z^k), else one token per term."""
    import sympy

    z = next((s for s in P.free_symbols if s.name == "z"), None)
    if z is None or P.free_symbols == {z}:
        return _sum_tokens(P, opener, closer)
    coeffs = sympy.Poly(P, z).all_coeffs()[::-1]  # c_0, c_1, ...
    toks: list[Token] = []
    for k, c in enumerate(coeffs):
        if c == 0:
            continue
        zk = "" if k == 0 else (" z" if k == 1 else f" z^{{{k}}}")
        wz = 0 if k == 0 else 2
        if c.is_Add:
            inner = _sum_tokens(c, r"\bigl(", r"\bigr)" + zk)
            inner = [(t, w + (wz if i == len(inner) - 1 else 0)) for i, (t, w) in enumerate(inner)]
            lead = "+ " if toks else ""
        else:
            neg = c.could_extract_minus_sign()
            cc = -c if neg else c
            body = "" if cc == 1 and k else _latex(cc)
            inner = [(body + zk, _sw(cc) + wz)]
            lead = "- " if neg else ("+ " if toks else "")
        toks += _prefix(lead, inner)
    return _wrap(toks, opener, closer)


def _ratfunc_tokens(tree, names: Sequence[str]) -> list[Token]:
    """An expression without sqrt as an exactly factored rational function: c · Π P_i^e_i / Π Q_j^f_j with
    primitive integer polynomials (FLINT's factorisation; the value is unchanged)."""
    import sympy

    from ..exact.ratfunc import RatFuncAlgebra, Ring, to_fmpq, to_sympy_poly

    ring = Ring(tuple(sorted(n for n in names if n != "z")))
    rf = _expr.evaluate(tree, RatFuncAlgebra(ring))
    if rf.num.is_zero():
        return [("0", 1)]
    content = Fraction(1)
    nums, dens = [], []
    for poly, sink, sign in ((rf.num, nums, 1), (rf.den, dens, -1)):
        c, facs = poly.factor()
        c = to_fmpq(c)
        content *= Fraction(int(c.p), int(c.q)) ** sign
        for f, e in facs:
            cf, P = ring.primitive(f)
            cf = to_fmpq(cf)
            content *= Fraction(int(cf.p), int(cf.q)) ** (sign * e)
            sink.append((to_sympy_poly(ring, P), int(e)))
    key = lambda fe: (fe[0].is_Add, _sw(fe[0]), str(fe[0]))  # monomials first, then by size
    nums.sort(key=key)
    dens.sort(key=key)
    neg = content < 0
    p, q = abs(content.numerator), content.denominator
    num_t = [t for P, e in nums for t in _factor_tokens(P, e)]
    den_t = [t for P, e in dens for t in _factor_tokens(P, e)]
    if p != 1 or not num_t:
        num_t.insert(0, (str(p), len(str(p))))
    if q != 1:
        den_t.insert(0, (str(q), len(str(q))))
    sign = "-" if neg else ""
    nw, dw = sum(w for _, w in num_t), sum(w for _, w in den_t)
    if not den_t:
        if nw <= _W[0]:
            return [(sign + _glue(num_t)[0], nw + len(sign))]
        return _prefix(sign, num_t)
    if max(nw, dw) <= _W[0]:
        if len(nums) == 1 and nums[0][1] == 1 and len(num_t) == 1 and nums[0][0].is_Add:
            num_t = [(_latex(nums[0][0]), nw)]  # a lone numerator needs no parentheses
        return [(rf"{sign}\frac{{{_glue(num_t)[0]}}}{{{_glue(den_t)[0]}}}", max(nw, dw) + len(sign))]
    if dw <= _W[0] * 0.9:
        lead_num = str(p) if p != 1 or not nums else "1"
        rest = [t for P, e in nums for t in _factor_tokens(P, e)]
        return [(rf"{sign}\frac{{{lead_num}}}{{{_glue(den_t)[0]}}}", dw + 1)] + rest
    return _prefix(sign, num_t) + _wrap(den_t, r"\Bigm/ \Bigl(", r"\Bigr)")


def _prefix(prefix: str, toks: list[Token]) -> list[Token]:
    if not prefix or not toks:
        return toks
    return [(prefix + toks[0][0], toks[0][1] + len(prefix))] + toks[1:]


def _sympy_tokens(tree, names) -> list[Token]:
    import sympy

    e = sympy.together(_expr.to_sympy(tree))
    n, d = sympy.fraction(e)
    if _sw(e) <= _W[0]:
        return [(_latex(e), _sw(e))]
    if d == 1:
        return _sum_tokens(n)
    return [(rf"\frac{{1}}{{{_latex(d)}}}", _sw(d))] + _sum_tokens(sympy.expand(n), r"\Bigl(", r"\Bigr)")


def _expr_tokens(text: str) -> list[Token] | None:
    """Tokens of one expression string, or None when it is not an expression the safe parser reads."""
    text = text.strip()
    if not text or len(text) > _MAX_FORMULA or "." in text and not re.fullmatch(r"[-+]?\d+\.\d+", text):
        return None  # decimals stay as printed (see below)
    if re.fullmatch(r"[-+]?\d+\.\d+", text):
        return [(text, len(text))]
    names = sorted(set(_NAME.findall(text)) - {"sqrt"})
    if not all(_math_name_ok(n) for n in names):
        return None
    try:
        tree = _expr.parse(text, names)
        if tree[0] == "name" and len(tree[1].rstrip("0123456789")) > 1 and tree[1].rstrip("0123456789") not in _GREEK:
            return None
        if _expr.has_sqrt(tree):
            return _sympy_tokens(tree, names)
        return _ratfunc_tokens(tree, names)
    except (InputError, ZeroDivisionError, ValueError, RecursionError):
        return None


_REL = {"=": "=", "<": "<", ">": ">", "<=": r"\le", ">=": r"\ge", "!=": r"\ne"}
_LHS_FUNC = re.compile(r"([A-Za-z]\w{0,3})\((z|x|t)\)")
_LHS_NORM = re.compile(r"\|\|\(1/(\d+) ?S_(\d+)\)\^(\d+)\|\|_inf")


def _split_top(text: str, seps: Iterable[str]) -> list[str]:
    """Split at separators outside (), [], {} (separators tried longest first)."""
    seps = sorted(seps, key=len, reverse=True)
    parts, depth, start, i = [], 0, 0, 0
    while i < len(text):
        ch = text[i]
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif depth == 0:
            for s in seps:
                if text.startswith(s, i):
                    parts.append(text[start:i])
                    parts.append(s)
                    i += len(s)
                    start = i
                    break
            else:
                i += 1
                continue
            continue
        i += 1
    parts.append(text[start:])
    return parts


def _side_tokens(text: str) -> list[Token] | None:
    text = text.strip()
    m = _LHS_FUNC.fullmatch(text)
    if m and m.group(1) not in ("sqrt",):
        return [(f"{_latex_name(m.group(1))}({m.group(2)})", len(text))]
    m = _LHS_NORM.fullmatch(text)
    if m:
        return [(rf"\bigl\|\bigl(\tfrac{{1}}{{{m.group(1)}}} S_{{{m.group(2)}}}\bigr)^{{{m.group(3)}}}\bigr\|_\infty",
                 12)]
    if text.startswith("max{") and text.endswith("}"):
        return _max_tokens(text[4:-1])
    m = re.fullmatch(r"root of (.+) in \[([^,\[\]]+), ([^,\[\]]+)\]", text)
    if m:
        P, a, b = (_expr_tokens(g) for g in m.groups())
        if P is None or a is None or b is None:
            return None
        return _prefix(r"\text{the root of }", P) + _prefix(r"\text{ in }\bigl[", a) + _wrap(b, ",", r"\bigr]")
    return _expr_tokens(text)


def _latex_name(name: str) -> str:
    import sympy

    return sympy.latex(sympy.Symbol(name))


def _max_tokens(inner: str) -> list[Token] | None:
    classes = _split_top(inner, [", "])[::2]
    toks: list[Token] = []
    for k, cl in enumerate(classes):
        cl = cl.strip()
        terms = [cl] if not cl.startswith("|") else _split_abs_terms(cl)
        if terms is None:
            return None
        ctoks: list[Token] = []
        for j, t in enumerate(terms):
            absval = t.startswith("|") and t.endswith("|")
            body = _expr_tokens(t[1:-1] if absval else t)
            if body is None:
                return None
            if absval:
                body = _wrap(body, r"\Bigl|", r"\Bigr|")
            ctoks += _prefix("+ " if j else "", body)
        if k < len(classes) - 1:
            ctoks[-1] = (ctoks[-1][0] + ",\\;", ctoks[-1][1] + 1)
        toks += ctoks
    return _wrap(toks, r"\max\Bigl\{", r"\Bigr\}")


def _split_abs_terms(cl: str) -> list[str] | None:
    parts = [p.strip() for p in cl.split("| + |")]
    if not (parts[0].startswith("|") and parts[-1].endswith("|")):
        return None
    if len(parts) == 1:
        return parts
    return [parts[0] + "|"] + ["|" + p + "|" for p in parts[1:-1]] + ["|" + parts[-1]]


def formula_tokens(text: str) -> list[Token] | None:
    """Tokens of a formula string: expressions, relation chains ``a < b = c``, ``max{|..| + |..|, ..}``,
    ``root of P in [a, b]``, ``a(z) = ...``, ``||(1/m S_n)^L||_inf = ...``; None when any part does not parse."""
    parts = _split_top(str(text), [" <= ", " >= ", " != ", " = ", " < ", " > "])
    toks: list[Token] = []
    for i in range(0, len(parts), 2):
        side = _side_tokens(parts[i])
        if side is None:
            return None
        if i:
            side = _prefix(_REL[parts[i - 1].strip()] + " ", side)
        toks += side
    return toks


def _pack(toks: list[Token], width: float = _W[0]) -> list[str]:
    lines: list[list[str]] = [[]]
    w = 0.0
    for t, tw in toks:
        if lines[-1] and w + tw > width:
            lines.append([])
            w = 0.0
        lines[-1].append(t)
        w += tw + 0.5
    return [" ".join(l) for l in lines]


def math_display(text: str, prefix: str = "", width: float | None = None) -> str | None:
    """Display math for a formula string (parsed safely, printed by SymPy, broken into lines of at most about
    _W[0] characters with ``multline*``), or None when it does not parse. ``prefix`` is LaTeX put before it."""
    saved = _W[0]
    _W[0] = width if width is not None else WIDTH
    try:
        toks = formula_tokens(text)
    finally:
        width, _W[0] = _W[0], saved
    if toks is None:
        return None
    if prefix:
        toks = _prefix(prefix + " ", toks)
    lines = _pack(toks, width)
    if len(lines) == 1:
        return r"\[ " + lines[0] + r" \]"
    return "\\begin{multline*}\n" + " \\\\\n".join(lines) + "\n\\end{multline*}"


def math_inline(text: str, max_width: float = 40) -> str | None:
    """Inline math for a short formula string, or None (too long, or it does not parse)."""
    toks = formula_tokens(text)
    if toks is None or sum(w for _, w in toks) > max_width:
        return None
    return r"\(" + " ".join(t for t, _ in toks) + r"\)"


# ---------------------------------------------------------------------------------------------------------
# evidence: nested dicts and lists of exact strings

_MAX_DEPTH = 4  # LaTeX nests itemize at most 4 deep; the evidence list starts at level 1


def _scalar_tex(v: Any, block: bool = True, depth: int = 0) -> str:
    """A scalar of the evidence: numbers and parsed formulas as math, anything else verbatim (escaped)."""
    if v is None:
        return r"\textit{none}"
    if isinstance(v, bool):
        return r"\textit{" + ("true" if v else "false") + "}"
    if isinstance(v, int):
        s = str(v)
        return r"\(" + s + r"\)" if len(s) <= 60 else _tt(s)
    if isinstance(v, float):
        return r"\(" + repr(v) + r"\)"
    s = str(v)
    inline = math_inline(s)
    if inline is not None:
        return inline
    if block:
        disp = math_display(s, width=WIDTH - 7 * depth)
        if disp is not None:
            return "\n" + disp + "\n"
    return _tt(s)


def _is_scalar(v) -> bool:
    return v is None or isinstance(v, (bool, int, float, str))


def _key_tex(k: str) -> str | None:
    if re.fullmatch(r"[A-Za-z]+\d*", k) and _math_name_ok(k):
        return _latex_name(k)
    if re.fullmatch(r"-?\d+(/\d+)?", k):
        return math_inline(k, 12)[2:-2] if math_inline(k, 12) else None
    return None


def _inline_dict(d: dict) -> str | None:
    r"""A small dict of short formulas {name: value} as "\(name = value\), ..." (None if it is not one)."""
    if len(d) > 8:
        return None
    parts = []
    for k, v in sorted(d.items(), key=lambda kv: str(kv[0])):
        kt = _key_tex(str(k))
        if kt is None or not (isinstance(v, (str, int)) and not isinstance(v, bool)):
            return None
        vt = math_inline(str(v), 30)
        if vt is None:
            return None
        parts.append(r"\(" + kt + " = " + vt[2:-2] + r"\)")
    return ", ".join(parts)


def evidence_tex(value: Any, depth: int = 0) -> str:
    """The evidence (a JSON-like value) as nested lists; formulas typeset, other strings escaped."""
    if _is_scalar(value):
        return _scalar_tex(value, depth=depth)
    if depth >= _MAX_DEPTH:
        return _tt(json.dumps(value, sort_keys=True, ensure_ascii=False))
    if isinstance(value, dict):
        if not value:
            return r"\textit{(empty)}"
        inline = _inline_dict(value)
        if inline is not None:
            return inline
        items = [r"\item " + _tt(k) + ": " + evidence_tex(v, depth + 1) for k, v in sorted(value.items(), key=lambda kv: str(kv[0]))]
    elif isinstance(value, (list, tuple)):
        if not value:
            return r"\textit{(empty)}"
        if all(_is_scalar(v) for v in value):
            short = [math_inline(str(v), 20) if isinstance(v, str) else None for v in value]
            if len(value) <= 12 and all(isinstance(v, (int, float, bool)) or v is None or s is not None
                                        for v, s in zip(value, short)):
                return ", ".join(s if s is not None else _scalar_tex(v) for v, s in zip(value, short))
        items = [r"\item " + evidence_tex(v, depth + 1) for v in value]
    else:
        return _tt(value)
    return "\n\\begin{itemize}\n" + "\n".join(items) + "\n\\end{itemize}\n"


# ---------------------------------------------------------------------------------------------------------
# the document

_VERDICT_COLOR = {"confirmed": "green!45!black", "refuted": "red!75!black", "corrected": "orange!85!black",
                  "undetermined": "gray!70!black"}


def _verdict(v: str) -> str:
    color = _VERDICT_COLOR.get(v, "black")
    return rf"\textcolor{{{color}}}{{\textbf{{{escape(v)}}}}}"


@dataclass(frozen=True)
class Figure:
    """A figure to include: ``path`` (a PDF/PNG file; relative paths are taken relative to the .tex file's
    folder), a caption (plain text, escaped), and optionally the id of the claim whose section shows it."""

    path: str
    caption: str
    claim: str | None = None
    width: str = r"0.48\linewidth"


_SAFE_PATH = re.compile(r"[A-Za-z0-9._/\-]+")


def _figure_tex(fig: Figure, tex_dir: str | None) -> str:
    path = fig.path
    if tex_dir is not None and os.path.isabs(path):
        path = os.path.relpath(path, tex_dir)
    path = path.replace(os.sep, "/")
    if not _SAFE_PATH.fullmatch(path) or path.startswith("-"):
        raise ValueError(f"figure path {fig.path!r} has characters LaTeX cannot take safely; rename the file")
    if not re.fullmatch(r"[\\a-z0-9.]+", fig.width):
        raise ValueError(f"bad figure width {fig.width!r}")
    stem, ext = os.path.splitext(path)
    # \detokenize keeps dots and slashes inert; the extension is given explicitly to graphicx
    return ("\\begin{figure}[htbp]\n\\centering\n"
            f"\\includegraphics[width={fig.width}]{{{stem}{ext}}}\n"
            f"\\caption{{{escape(fig.caption, breakable=True)}}}\n\\end{{figure}}\n")


PREAMBLE = r"""\documentclass[10pt,a4paper]{article}
% Deterministic output (pdfTeX): no dates, no trailer ID. The rest of the environment sets
% SOURCE_DATE_EPOCH=0 and FORCE_SOURCE_DATE=1 (see subcert.report.latex.compile_pdf).
\ifdefined\pdftrailerid \pdftrailerid{}\fi
\ifdefined\pdfinfoomitdate \pdfinfoomitdate=1\fi
\ifdefined\pdfsuppressptexinfo \pdfsuppressptexinfo=-1\fi
\usepackage[margin=2.2cm]{geometry}
\usepackage{amsmath}
\usepackage{amssymb}
\usepackage{booktabs}
\usepackage{longtable}
\usepackage{array}
\usepackage{graphicx}
\usepackage[table]{xcolor}
\usepackage[pdfcreator={},pdfproducer={},hidelinks,bookmarksnumbered]{hyperref}
\setlength{\emergencystretch}{3em}
\allowdisplaybreaks
\setcounter{tocdepth}{1}
% Only Type 1 fonts: the default OT1 text fonts take these symbols from TS1, whose fonts are bitmaps
% generated on first use (mktexpk), which would make the PDF depend on the machine's font cache.
\renewcommand{\labelitemi}{\ensuremath{\bullet}}
\renewcommand{\labelitemiii}{\ensuremath{\ast}}
\renewcommand{\labelitemiv}{\ensuremath{\cdot}}
\DeclareRobustCommand{\$}{\ensuremath{\mathdollar}}
"""


def _claim_label(i: int) -> str:
    return f"claim:{i}"


def _clip(text: str, n: int = 220) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[: n - 1].rstrip() + "…"


def _summary(report: AuditReport) -> str:
    rows = []
    for i, r in enumerate(report.results):
        rows.append(rf"\hyperref[{_claim_label(i)}]{{{_tt(r.claim.id)}}} & {escape(r.claim.location, True)} & "
                    rf"{escape(_clip(r.claim.statement), True)} & {_verdict(r.verdict.verdict)} \\")
    counts = report.counts()
    tally = ", ".join(f"{n} {escape(v)}" for v, n in counts.items())
    head = (r"\textbf{Claim} & \textbf{Location} & \textbf{Printed statement} & \textbf{Verdict} \\")
    return ("\\section*{Summary}\n\\addcontentsline{toc}{section}{Summary}\n"
            f"{len(report.results)} claims: {tally}.\n\n"
            "{\\small\\sloppy\n"
            "\\begin{longtable}{@{}>{\\raggedright\\arraybackslash}p{0.16\\linewidth}"
            ">{\\raggedright\\arraybackslash}p{0.19\\linewidth}"
            ">{\\raggedright\\arraybackslash}p{0.42\\linewidth}l@{}}\n"
            "\\toprule\n" + head + "\n\\midrule\n\\endfirsthead\n"
            "\\toprule\n" + head + "\n\\midrule\n\\endhead\n"
            "\\bottomrule\n\\endfoot\n" + "\n".join(rows) + "\n\\end{longtable}\n}\n")


def _schemes(report: AuditReport) -> str:
    if not report.schemes:
        return ""
    items = []
    for sid, path in sorted(report.schemes.items()):
        line = r"\item " + _tt(sid) + ": " + _tt(path)
        d = report.derived.get(sid) if isinstance(report.derived, dict) else None
        if isinstance(d, dict):
            if "effective_parameters" in d:
                line += f"; effective parameters: {escape(d['effective_parameters'])}"
            inv = d.get("invariant")
            if inv:
                m = math_inline(str(inv), 60)
                line += "; invariant: " + (m if m is not None else _tt(inv))
        items.append(line)
    extra = {k: v for k, v in (report.derived or {}).items() if k not in report.schemes}
    out = ("\\section*{Schemes}\n\\addcontentsline{toc}{section}{Schemes}\n"
           "The scheme files the claims refer to (paths relative to the claims file).\n"
           "\\begin{itemize}\n" + "\n".join(items) + "\n\\end{itemize}\n")
    if extra:
        out += "Further shared findings:" + evidence_tex(extra)
    return out


def _correction_tex(corr: str) -> str:
    """The correction as printed by the audit (escaped) and, when it (or its part after the last ': ') is a
    formula, typeset; a long formula is shown typeset only."""
    disp = math_display(corr)
    head = ""
    if disp is None and ": " in corr:
        head, _, tail = corr.rpartition(": ")
        disp = math_display(tail)
        head += ":"
    if disp is None:
        return escape(corr, breakable=True)
    if len(corr) <= 160:
        return escape(corr, breakable=True) + "\n" + disp
    return (escape(head, breakable=True) if head else "(typeset from the audit's exact expression)") + "\n" + disp


def _claim_section(i: int, r: ClaimResult, figs: list[Figure], tex_dir: str | None, cert: str | None = None,
                   cert_folder: str = "certificates") -> str:
    c, v = r.claim, r.verdict
    title = f"{escape(c.id)} ({escape(c.location)})"
    parts = [f"\\section{{{title}}}\\label{{{_claim_label(i)}}}",
             "{\\sloppy",
             "\\begin{description}",
             rf"\item[Location] {escape(c.location, True)}" + (rf"; scheme {_tt(c.scheme)}" if c.scheme else "")
             + rf"; kind {_tt(c.kind)}.",
             rf"\item[Printed] {escape(c.statement, True)}"]
    if v.correction is not None:
        parts.append(rf"\item[Corrected] {_correction_tex(v.correction)}")
    parts.append(rf"\item[Verdict] {_verdict(v.verdict)}")
    parts.append(rf"\item[Reason] {escape(v.reason, True)}")
    if c.note:
        parts.append(rf"\item[Note] {escape(c.note, True)}")
    if cert:
        if cert.startswith("no certificate"):
            parts.append(rf"\item[Certificate] none yet ({escape(cert[len('no certificate: '):], True)})")
        else:
            parts.append(rf"\item[Certificate] {_tt(cert_folder.rstrip('/') + '/' + cert)}")
    parts.append("\\end{description}")
    if v.evidence:
        parts.append("\\paragraph{Evidence (exact).}" + evidence_tex(v.evidence))
    parts.append("}")
    for f in figs:
        parts.append(_figure_tex(f, tex_dir))
    return "\n".join(parts) + "\n"


def _recheck(cert_path: str, certificates: dict[str, str] | None = None, n_claims: int = 0) -> str:
    if certificates is None:
        stored = "The results of the exact arithmetic are stored as re-checkable certificates. "
    else:
        n = sum(1 for v in certificates.values() if v and not v.startswith("no certificate"))
        stored = (f"{n} of the {n_claims} verdicts above are stored as re-checkable certificates (each claim's "
                  "section names its file; the others have no certificate form yet, and their sections say why). ")
    return ("\\section*{How to re-check}\n\\addcontentsline{toc}{section}{How to re-check}\n"
            + stored +
            "The checker is small, uses only the Python standard library and imports nothing else of subcert:\n"
            "\\begin{quote}\\ttfamily\n"
            + f"subcert check {escape(cert_path.rstrip('/') + '/*.cert.json')}\n" +
            "\\end{quote}\n"
            "To re-run the whole audit and every analysis from the scheme and claims files (the reports are "
            "byte-identical across runs on the same inputs):\n"
            "\\begin{quote}\\ttfamily\nmake verify\n\\end{quote}\n")


def _paper_id(report: AuditReport) -> str:
    pid = str(report.paper.get("id") or "paper")
    return re.sub(r"[^A-Za-z0-9._-]", "_", pid) or "paper"


def render_certificate(report: AuditReport, figures: Sequence[Figure] = (), tex_dir: str | None = None,
                       certificates: dict[str, str] | None = None, folder: str | None = None,
                       cert_folder: str | None = None) -> str:
    """The certificate report of ``report`` as a complete LaTeX document (a str).

    Guarantees: a deterministic function of ``report`` and ``figures`` (no dates, no environment); every
    string of the report is escaped or typeset from the safe parser's tree; it needs only packages of
    Debian's texlive-latex-base/-recommended/-extra. Contents: title with the paper's citation, summary
    table (id, location, printed statement, verdict), the schemes, one section per claim (printed and
    corrected statement, verdict, reason, exact evidence, its figures), remaining figures, "How to re-check".
    ``tex_dir``: folder the .tex will be written to (absolute figure paths are made relative to it).
    ``certificates``: claim id -> certificate file name, or "no certificate: reason" (each claim's section
    says which); ``folder``: the certificates folder named in "How to re-check" (default
    reports/<paper id>/certificates); ``cert_folder``: the folder each claim's certificate file is named in,
    relative to the report (default "certificates").
    Raises ValueError for a figure whose path LaTeX cannot take safely.
    """
    paper = report.paper or {}
    title = escape(paper.get("title", "untitled"), True)
    source = escape(paper.get("source", ""), True)
    by_claim: dict[str, list[Figure]] = {}
    loose: list[Figure] = []
    ids = {r.claim.id for r in report.results}
    for f in figures:
        (by_claim.setdefault(f.claim, []) if f.claim in ids else loose).append(f)
    body = [PREAMBLE,
            "\\hypersetup{pdftitle={Audit of " + escape(paper.get("title", "")) + "}}",
            "\\title{Certificate report\\\\[0.4ex]\\large Audit of ``" + title + "''}",
            "\\author{\\parbox{0.9\\linewidth}{\\centering " + (source + "\\\\[0.6ex]" if source else "")
            + "\\normalsize checked by \\texttt{subcert} with exact arithmetic}}",
            "\\date{}",
            "\\begin{document}",
            "\\maketitle",
            "\\begin{abstract}\n"
            "Each printed statement of the paper is decided by exact arithmetic (rational functions over "
            "\\(\\mathbb{Q}\\), real algebraic numbers, rigorous ball enclosures). Verdicts: "
            "\\emph{confirmed} (proved), \\emph{refuted} (an exact witness is given), \\emph{corrected} "
            "(refuted, and the stated correction is proved instead), \\emph{undetermined} (the reason says why). "
            "Conventions: \\(m\\)-ary mask \\(a=(a_i)\\), symbol \\(a(z)=\\sum_i a_i z^i\\), "
            "\\(\\sigma_m(z)=1+z+\\dots+z^{m-1}\\), difference schemes \\(S_n\\) with "
            "\\(\\|(\\tfrac1m S_{n+1})^L\\|_\\infty<1\\Rightarrow C^n\\).\n\\end{abstract}",
            "\\tableofcontents",
            _summary(report),
            _schemes(report)]
    for i, r in enumerate(report.results):
        body.append(_claim_section(i, r, by_claim.get(r.claim.id, []), tex_dir,
                                   None if certificates is None else certificates.get(r.claim.id, ""),
                                   cert_folder or "certificates"))
    if loose:
        body.append("\\section*{Figures}\n\\addcontentsline{toc}{section}{Figures}\n")
        body += [_figure_tex(f, tex_dir) for f in loose]
    body.append(_recheck(folder or f"reports/{_paper_id(report)}/certificates", certificates, len(report.results)))
    body.append("\\end{document}\n")
    return "\n".join(body)


def write_certificate(report: AuditReport, reports_dir: str = "reports", figures: Sequence[Figure] = (),
                      name: str = "certificate.tex") -> str:
    """Write ``reports_dir``/<paper id>/``name`` (atomically: temporary file and rename); return its path.

    The paper id is reduced to ``[A-Za-z0-9._-]`` for the folder name."""
    from ..atomic import write_text_atomic

    out_dir = os.path.join(reports_dir, _paper_id(report))
    path = os.path.join(out_dir, name)
    write_text_atomic(path, render_certificate(report, figures, tex_dir=os.path.abspath(out_dir)))
    return path


def report_from_dict(d: dict) -> AuditReport:
    """An AuditReport from its ``as_dict()`` (e.g. a saved audit.json): ``report_from_dict(r.as_dict())``
    has the same ``as_dict()`` as ``r``. Claim fields (the claims file's check parameters) are not part of the
    JSON and come back empty. Raises InputError on a malformed dictionary."""
    try:
        results = []
        for c in d["claims"]:
            if c["verdict"] not in VERDICTS:
                raise InputError(f"unknown verdict {c['verdict']!r}")
            claim = Claim(c["id"], c["location"], c["statement"], c["kind"], c.get("scheme"), {})
            results.append(ClaimResult(claim, Verdict(c["verdict"], c["reason"], dict(c.get("evidence") or {}),
                                                      c.get("correction"))))
        return AuditReport(dict(d["paper"]), dict(d.get("schemes") or {}), results, dict(d.get("derived") or {}))
    except (KeyError, TypeError) as e:
        raise InputError(f"not an audit report dictionary: missing or bad {e}") from None


# ---------------------------------------------------------------------------------------------------------
# compiling

def _log_errors(log_path: str, limit: int = 12) -> str:
    try:
        with open(log_path, encoding="latin-1") as fh:
            lines = fh.read().splitlines()
    except OSError:
        return ""
    out = []
    for i, line in enumerate(lines):
        if line.startswith("!") or re.match(r"\S+\.tex:\d+: ", line):  # TeX errors, -file-line-error form
            out.extend(lines[i:i + 3])
            if len(out) >= limit:
                break
    return "\n".join(out[:limit])


def _overfull(log_path: str) -> int:
    try:
        with open(log_path, encoding="latin-1") as fh:
            return sum(1 for line in fh if line.startswith("Overfull \\hbox"))
    except OSError:
        return 0


def compile_pdf(tex_path: str, timeout: float = 300) -> tuple[bool, str]:
    """Compile ``tex_path`` to PDF with ``latexmk -pdf -interaction=nonstopmode -halt-on-error`` in its folder.

    Returns (True, "wrote X.pdf (...)") or (False, the reason: TeX missing, the first errors of the log, or the
    timeout). Never raises for TeX failures. Runs with SOURCE_DATE_EPOCH=0, FORCE_SOURCE_DATE=1 (with the
    preamble's \\pdfinfoomitdate and \\pdftrailerid the PDF is byte-identical across runs), ``-norc`` (no
    latexmkrc from the report folder is executed) and TeX's default restricted shell escape. On timeout the
    whole process group is killed.
    """
    tex_path = os.path.abspath(tex_path)
    folder, name = os.path.split(tex_path)
    if shutil.which("latexmk") is None or shutil.which("pdflatex") is None:
        return False, f"TeX is not installed: wrote {tex_path} only"
    env = dict(os.environ, SOURCE_DATE_EPOCH="0", FORCE_SOURCE_DATE="1")
    # TeX's auxiliary files (and its log, which has dates) go to a scratch folder: the report folder then
    # holds only deterministic files, and a failed run leaves no half-written PDF
    build = tempfile.mkdtemp(dir=folder, prefix=".tex-build-")
    try:
        return _latexmk(folder, name, build, env, timeout)
    finally:
        shutil.rmtree(build, ignore_errors=True)


def _run(cmd: list[str], folder: str, env: dict, timeout: float) -> tuple[int | None, bytes]:
    """Run a TeX program in its own process group; (None, b"") on timeout (the whole group is killed)."""
    proc = subprocess.Popen(cmd, cwd=folder, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            stdin=subprocess.DEVNULL, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=max(timeout, 1))
    except subprocess.TimeoutExpired:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.communicate()
        return None, b""
    return proc.returncode, out


def _aux_state(build: str) -> dict:
    """The files a pdflatex pass reads back on the next one (table of contents, labels, bookmarks)."""
    state = {}
    for f in sorted(os.listdir(build)):
        if f.endswith((".aux", ".toc", ".out", ".lof", ".lot")):
            with open(os.path.join(build, f), "rb") as fh:
                state[f] = fh.read()
    return state


def _latexmk(folder: str, name: str, build: str, env: dict, timeout: float) -> tuple[bool, str]:
    import time

    deadline = time.monotonic() + timeout
    cmd = ["latexmk", "-norc", "-pdf", "-interaction=nonstopmode", "-halt-on-error", "-file-line-error",
           f"-outdir={os.path.basename(build)}", name]
    stem = os.path.splitext(name)[0]
    log = os.path.join(build, stem + ".log")
    kept_log = os.path.join(folder, stem + ".log")
    try:
        rc, out = _run(cmd, folder, env, timeout)
        # latexmk decides its reruns from what it saw change; a pass whose .aux/.toc it writes equal to the
        # ones it read is a fixed point, and only that PDF is the same on every machine and every run
        for _ in range(4):
            if rc != 0:
                break
            before = _aux_state(build)
            rc, out = _run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "-file-line-error",
                            f"-output-directory={os.path.basename(build)}", name], folder, env,
                           deadline - time.monotonic())
            if rc == 0 and _aux_state(build) == before:
                break
        else:
            rc, out = 1, b"the table of contents and labels did not settle within 4 extra passes"
    except OSError as e:
        return False, f"cannot run latexmk: {e}"
    if rc is None:
        return False, f"latexmk did not finish within {timeout:g} s"
    built, pdf = os.path.join(build, stem + ".pdf"), os.path.join(folder, stem + ".pdf")
    if rc != 0 or not os.path.exists(built):
        errors = _log_errors(log) or out.decode("utf-8", "replace")[-2000:]
        if os.path.exists(log):
            shutil.copyfile(log, kept_log)
        return False, f"TeX failed (exit {rc}); log: {kept_log}\n{errors}"
    n = _overfull(log)
    os.replace(built, pdf)
    if os.path.exists(kept_log):
        os.unlink(kept_log)  # a log of an earlier failed run
    return True, f"wrote {pdf}" + (f" ({n} overfull lines)" if n else "")
