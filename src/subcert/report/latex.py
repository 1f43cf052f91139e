"""The LaTeX referee report of an audit: one view of the AuditReport, like its JSON and its text.

Nothing is recomputed here: every number and formula comes from the AuditReport (verdicts, reasons, exact
evidence, corrections; the least changes of :mod:`subcert.claims.corrections`). Strings in the report come from
claims files and papers, i.e. from strangers: every one of them is escaped for LaTeX (:func:`escape`), typeset
as prose with formulas by :func:`prose_tex` / :func:`ascii_math` (which let no LaTeX syntax of the input
through), or, where it is an expression to be normalised, read by the safe parser (:mod:`subcert.exact.expr`,
never ``eval``/``sympify``) and printed by SymPy's LaTeX printer; what does not parse is typeset verbatim
(escaped). The output is deterministic: no dates, stable ordering.

API::

    render_certificate(report, figures=()) -> str          # the whole .tex document
    audit_report(report, reports_dir="reports", figures=()) -> str   # reports/<paper>/certificate.tex
    compile_pdf(tex_path, timeout=300) -> (ok, message)    # pdflatex to its fixed point, deterministic
    report_from_dict(d, claims_path=None) -> AuditReport   # from audit.json (AuditReport.as_dict())
    escape(text) -> str;  prose_tex(text) -> str;  ascii_math(text) -> str | None;  printed_form(text) -> str
    math_display(text) -> str | None;  heading_tex(text) -> str
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Iterable, Sequence

from ..atomic import safe_filename, write_text_atomic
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
    first = toks[0]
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
# prose with formulas: statements, locations and reasons as people write them in ASCII
# ("C^1 for 0.372 < mu3 < 0.3756", "||(1/6) S_2||_inf", "sqrt(72756769) omega") typeset with inline math

_MATH_UNICODE = {"≈": r"\approx ", "≤": r"\le ", "≥": r"\ge ", "≠": r"\ne ", "‖": r"\|", "∞": r"\infty ",
                 "−": "-", "·": r"\cdot ", "×": r"\times ", "±": r"\pm ", "∈": r"\in ", "→": r"\to ",
                 "²": "^{2}", "³": "^{3}"}
_MATH_UNICODE.update({chr(0x3B1 + i): rf"\{g} " for i, g in enumerate(
    "alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi omicron pi rho varsigma sigma tau "
    "upsilon varphi chi psi omega".split()) if g != "omicron"})
_GREEK_TEX = {g: ("varphi" if g == "phi" else g) for g in _GREEK}
_PROSE_WORDS = {"a", "A", "I", "iff", "if", "and", "or", "for", "the", "of", "in", "is", "at", "to", "by", "not",
                "with", "e.g.", "i.e.", "no", "on", "as", "be", "it", "its", "has", "are", "from", "than", "inf"}
_MATHY = re.compile(r"[\^_=<>|*/]|\d|\.\.\.|^[A-Za-z]$|^[A-Za-z]\d+$|^(?:%s)\d*$" % "|".join(_GREEK))
_OPS = {"+", "-", "<", ">", "=", "<=", ">=", "!=", "...", "|", "*", "/", "≈", "≤", "≥", "−", "→", "⇒"}


def _split_word(w: str) -> tuple[str, str, str]:
    """(text before, the core, text after): unbalanced brackets and trailing punctuation stay text."""
    pre = post = ""
    while w and w[0] in "'\"`":
        pre += w[0]
        w = w[1:]
    while w and w[-1] in "'\"" and not re.search(r"[A-Za-z]'+$", w):
        post = w[-1] + post
        w = w[:-1]
    while w and w[-1] in ",;:." and not w.endswith("..."):
        post = w[-1] + post
        w = w[:-1]
    while w.startswith("(") and w.count("(") > w.count(")"):
        pre += "("
        w = w[1:]
    while w.endswith(")") and w.count(")") > w.count("("):
        post = ")" + post
        w = w[:-1]
    while w and w[-1] in ",;:" :
        post = w[-1] + post
        w = w[:-1]
    return pre, w, post


def _is_identifier(w: str) -> bool:
    return bool(re.fullmatch(r"[A-Za-z]\w*(?:\.\w+)*", w)) and len(re.findall(r"[A-Z][a-z]{2,}", w)) >= 2


def _identifier_tex(w: str) -> str:
    """A CamelCase identifier as text that may break before each capital after a lower-case letter or a digit,
    and after a dot (TeX does not hyphenate it)."""
    return r"\allowbreak{}".join(escape(part) for part in re.split(r"(?<=[a-z0-9])(?=[A-Z])|(?<=\.)(?=\w)", w))


def _is_math_word(w: str) -> bool:
    if w.startswith("(") and w.endswith(")") and w.count("(") == 1:
        w = w[1:-1]  # "(symmetry)" is a word in brackets, "(3.1)" a number in brackets
    if not w or w in _PROSE_WORDS:
        return False
    if w in _OPS:
        return True
    if re.fullmatch(r"[A-Za-z]{2,}\(s\)", w):
        return False  # "wedge(s)": a plural, not a function
    if re.fullmatch(r"[A-Za-z]{2,}(?:_[A-Za-z]{2,})+", w):
        return False  # an identifier of the format (snake_case): a word, not a formula
    if re.fullmatch(r"[A-Za-z]{2,}[-']?[A-Za-z]*", w) and w not in _GREEK and not re.fullmatch(
            r"(?:%s)\d*" % "|".join(_GREEK), w):
        return False  # an English word
    if re.fullmatch(r"[A-Za-z]{2,}-\w+|[A-Za-z]+-[A-Za-z]+|\d+-[A-Za-z]{2,}", w):
        return False  # hyphenated words: "one-parameter", "degree-4"
    if re.fullmatch(r"[A-Za-z]{3,}(?:/[A-Za-z]{3,})+", w) and not any(
            re.fullmatch(r"(?:%s)\d*" % "|".join(_GREEK), part) for part in w.split("/")):
        return False  # words joined by slashes: "owner/repository", "and/or"
    if _is_identifier(w):
        return False  # a CamelCase identifier of a program ("DualC2FourPointCurveSubdivision.cubic"), not a product
    return bool(_MATHY.search(w)) or any(ch in w for ch in "()")


def _replace_call(s: str, name: str, build) -> str | None:
    """Replace every ``name(...)`` (balanced) by ``build(inner)``; None on unbalanced parentheses."""
    out, i = [], 0
    pat = re.compile(r"(?<![A-Za-z])" + name + r"\(")
    while True:
        m = pat.search(s, i)
        if not m:
            out.append(s[i:])
            return "".join(out)
        depth, j = 0, m.end() - 1
        while j < len(s):
            depth += {"(": 1, ")": -1}.get(s[j], 0)
            if depth == 0:
                break
            j += 1
        if j >= len(s):
            return None
        out.append(s[i:m.start()] + build(s[m.end():j]))
        i = j + 1


def _double_script(s: str) -> bool:
    """True when a base would get two superscripts or two subscripts (or a prime after a superscript), which
    TeX refuses. Brace groups are collapsed level by level, innermost first, and every level is checked."""
    t = s.replace(r"\{", "").replace(r"\}", "").replace(r"\infty", "#")
    while True:
        for chain in re.finditer(r"(?:\s*(?:[\^_]#|'))+", t):
            sup = sub = False
            for tok in re.findall(r"[\^_']", chain.group()):
                if (tok in "^'" and sup) or (tok == "_" and sub):
                    return True
                sup, sub = sup or tok == "^", sub or tok == "_"
        t2 = re.sub(r"\{[^{}]*\}", "#", t)
        if t2 == t:
            return False
        t = t2


def _braces_ok(s: str) -> bool:
    depth = 0
    t = s.replace(r"\{", "").replace(r"\}", "")
    for ch in t:
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if depth < 0:
            return False
    return depth == 0


def ascii_math(run: str) -> str | None:
    """LaTeX math (without delimiters) for an ASCII formula as people type it, or None when it is not one this
    can typeset safely. Guarantees: the result has no control sequence of the input's (a backslash, ``$``, ``&``,
    ``%``, ``#``, ``~`` in the input give None), balanced braces, and every ``^``/``_`` has an argument."""
    s = run.strip()
    if not s or len(s) > 8000 or re.search(r"[\\$&%#~\x00-\x1f\"`]", s):
        return None
    if re.sub(r"[A-Za-z]'+(?=\()", "", s).count("'"):
        return None  # a quote, not a derivative's prime (a prime after a superscript would stop TeX)
    for ch in set(s):
        if ord(ch) > 126:
            if ch not in _MATH_UNICODE:
                return None
            s = s.replace(ch, _MATH_UNICODE[ch])
    s = re.sub(r"\|\|(.+?)\|\|_inf\b", r"\\|\1\\|_\\infty", s)
    s = s.replace("||", r"\|")
    s = re.sub(r"_inf\b", r"_\\infty", s)
    s = _replace_call(s, "sqrt", lambda inner: r"\sqrt{" + inner + "}")
    if s is None:
        return None
    s = re.sub(r"(?<![A-Za-z\\])(prod|sum)_\{", r"\\\1_{", s)
    s = re.sub(r"(?<![A-Za-z\\])max\{", r"\\max\\{", s)
    # a brace not after ^ or _ (or a command) is a set brace, typeset as such
    out, stack = [], []
    for i, ch in enumerate(s):
        if ch == "{":
            grouping = i > 0 and (s[i - 1] in "^_" or s[i - 1].isalpha() and re.search(r"\\[a-z]+$", s[:i]))
            if s[i - 1:i] == "\\":
                stack.append("set")
                out.append(ch)
                continue
            stack.append("group" if grouping else "set")
            out.append("{" if grouping else r"\{")
        elif ch == "}":
            if not stack:
                return None
            kind = stack.pop()
            if out and out[-1] == "\\":
                out.append("}")
            else:
                out.append("}" if kind == "group" else r"\}")
        else:
            out.append(ch)
    if stack:
        return None
    s = "".join(out)
    s = re.sub(r"\^\(([^()]*)\)", r"^{(\1)}", s)
    s = re.sub(r"_\(([^()]*)\)", r"_{\1}", s)
    s = re.sub(r"([\^_])(-?[A-Za-z0-9]+)", r"\1{\2}", s)
    s = re.sub(r"(?<![A-Za-z\\])(%s)(\d+)(?![A-Za-z])" % "|".join(_GREEK), lambda m: "\\" + _GREEK_TEX[m.group(1)]
               + "_{" + m.group(2) + "}", s)
    s = re.sub(r"(?<![A-Za-z\\])(%s)(?![A-Za-z])" % "|".join(_GREEK), lambda m: "\\" + _GREEK_TEX[m.group(1)] + " ", s)
    s = re.sub(r"(?<![A-Za-z\\])([A-Za-z])(\d+)(?![A-Za-z\d])", r"\1_{\2}", s)
    s = re.sub(r"(?<![A-Za-z\\])(log|exp|min|gcd|deg)(?![A-Za-z])", r"\\\1 ", s)
    s = re.sub(r"(?<![A-Za-z\\])([A-Za-z]{2,})(?![A-Za-z])",
               lambda m: m.group(1) if m.group(1) in ("infty", "sqrt", "prod", "sum", "max") else
               r"\mathrm{" + m.group(1) + "}", s)
    s = s.replace("<=", r"\le ").replace(">=", r"\ge ").replace("!=", r"\ne ").replace("...", r"\dots ")
    s = s.replace("..", r",\dots,")
    s = re.sub(r"(?<=\d)\s*\*\s*(?=\d)", r"\\cdot ", s).replace("*", r"\,")
    # a space between two factors is a product, as printed: a thin space keeps "2 (1+z)" apart from "2(1+z)"
    s = re.sub(r"(?<=[A-Za-z0-9)}|])(?<!\\,) +(?=[A-Za-z0-9(\\|])(?!\\[a-z]*(?:le|ge|ne)\b)", r"\\,", s)
    if not _braces_ok(s) or re.search(r"[\^_](?!\{|\\infty\b)", s) or _double_script(s):
        return None  # TeX would stop on it: leave the formula as text
    return s


def prose_tex(text: Any, clip: int | None = None) -> str:
    """``text`` (ASCII prose with formulas, from a claims file or a verdict) as LaTeX: formulas in inline math
    (:func:`ascii_math`), everything else escaped (:func:`escape`). Guarantees: no LaTeX syntax of the input
    survives outside what ascii_math produces; what it cannot typeset stays text, escaped. ``clip``: at most
    about that many characters of the input (cut at a word, with an ellipsis)."""
    s = " ".join(str(text).split())
    if clip is not None and len(s) > clip:
        s = s[:clip].rsplit(" ", 1)[0] + " …"
    pieces: list[tuple[bool, str, bool]] = []  # (is a formula, source, a space before it)
    for wi, w in enumerate(s.split(" ")):
        pre, core, post = _split_word(w)
        is_core = _is_math_word(core)
        if is_core:  # brackets next to a formula belong to it
            core, pre = pre + core, ""
            k = len(post) - len(post.lstrip(")"))
            core, post = core + post[:k], post[k:]
        first = True
        for is_m, part in ((False, pre), (is_core, core), (False, post)):
            if part:
                pieces.append((is_m, part, first and wi > 0))
                first = False
    out: list[str] = []
    i = 0
    while i < len(pieces):
        is_m, src, space = pieces[i]
        if space:
            out.append(" ")
        if not is_m:
            out.append(_identifier_tex(src) if _is_identifier(src) else escape(src, len(src) > 20))
            i += 1
            continue
        run, j = src, i
        while j + 1 < len(pieces) and pieces[j + 1][0]:  # consecutive formula words are one formula
            j += 1
            run += (" " if pieces[j][2] else "") + pieces[j][1]
        m = ascii_math(run) if re.search(r"[A-Za-z0-9]", run) else None
        out.append(r"\(" + m + r"\)" if m is not None else escape(run, True))
        i = j + 1
    return "".join(out)


def pdf_plain(text: Any, limit: int = 90) -> str:
    """A plain-text version of ``text`` for PDF bookmarks (letters, digits and simple punctuation only)."""
    s = " ".join(str(text).split())
    s = re.sub(r"\|\|(.+?)\|\|_inf\b", r"norm \1", s)
    s = re.sub(r"[^A-Za-z0-9 .,:;()+=/-]", "", s.replace("^", "").replace("_", " "))
    s = " ".join(s.split())
    return s if len(s) <= limit else s[: limit - 3].rsplit(" ", 1)[0] + "..."


def heading_tex(text: Any) -> str:
    r"""A heading (section title, TOC entry) typeset with :func:`prose_tex`, with its plain form for the PDF
    bookmarks: ``\texorpdfstring{typeset}{plain}``."""
    return r"\texorpdfstring{" + prose_tex(text) + "}{" + escape(pdf_plain(text)) + "}"


# ---------------------------------------------------------------------------------------------------------
# small dictionaries of exact values (witness points)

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


def _figure_path(fig: Figure, tex_dir: str | None) -> str:
    """The figure's path as LaTeX gets it (relative to ``tex_dir``); ValueError for characters LaTeX cannot take."""
    path = fig.path
    if tex_dir is not None and os.path.isabs(path):
        path = os.path.relpath(path, tex_dir)
    path = path.replace(os.sep, "/")
    if not _SAFE_PATH.fullmatch(path) or path.startswith("-"):
        raise ValueError(f"figure path {fig.path!r} has characters LaTeX cannot take safely; rename the file")
    if not re.fullmatch(r"[\\a-z0-9.]+", fig.width):
        raise ValueError(f"bad figure width {fig.width!r}")
    return path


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
\usepackage{float}
\usepackage{multicol}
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


def _summary(report: AuditReport) -> str:
    rows = []
    for i, r in enumerate(report.results):
        rows.append(rf"\hyperref[{_claim_label(i)}]{{{_tt(r.claim.id)}}} & {prose_tex(r.claim.location)} & "
                    rf"{prose_tex(r.claim.statement, clip=170)} & {_verdict(r.verdict.verdict)} \\")
    counts = report.counts()
    tally = ", ".join(f"{n} {escape(v)}" for v, n in counts.items())
    head = (r"\textbf{Claim} & \textbf{Location} & \textbf{Printed statement} & \textbf{Verdict} \\")
    return ("\\section*{Summary}\n\\addcontentsline{toc}{section}{Summary}\n"
            f"{len(report.results)} claims: {tally}.\n\n"
            "{\\small\\sloppy\n"
            "\\begin{longtable}{@{}>{\\raggedright\\arraybackslash}p{0.15\\linewidth}"
            ">{\\raggedright\\arraybackslash}p{0.17\\linewidth}"
            ">{\\raggedright\\arraybackslash}p{0.46\\linewidth}l@{}}\n"
            "\\toprule\n" + head + "\n\\midrule\n\\endfirsthead\n"
            "\\toprule\n" + head + "\n\\midrule\n\\endhead\n"
            "\\bottomrule\n\\endfoot\n" + "\n".join(rows) + "\n\\end{longtable}\n}\n")


def _has_words(text: str) -> bool:
    """True when ``text`` has an English word (prose, not a formula; the connectives are split off before)."""
    words = re.findall(r"(?<![\\\w])[A-Za-z]{2,}(?![\w(])", text)
    return sum(1 for w in words if w not in _GREEK and w not in ("sqrt", "max", "inf", "log")) >= 1


def printed_form(text: str) -> str:
    """A formula in its printed form (terms, factors and their order as written, :func:`ascii_math`), set as
    its own paragraph of inline math that breaks at operators; formulas joined by "and", "or", "for" keep the
    words; anything else is prose (:func:`prose_tex`)."""
    text = " ".join(str(text).split())
    parts = re.split(r" (and|or|for) ", text)
    maths = [None if _has_words(p) else ascii_math(p) for p in parts[::2]]
    if all(m is not None for m in maths):
        body = "".join(r"\(" + maths[k // 2] + r"\)" if k % 2 == 0 else r"\quad " + parts[k] + r"\quad "
                       for k in range(len(parts)))
    else:
        body = prose_tex(text)
    return "\\begin{quote}\\raggedright\n" + body + "\n\\end{quote}"


def _formula_block(text: str | None) -> str:
    """Formulas separated by '; ', each in its printed form (:func:`printed_form`)."""
    if not text:
        return ""
    return "\n".join(printed_form(p) for p in str(text).split("; ") if p.strip())


def _errata(report: AuditReport, ids: dict[str, int]) -> str:
    from ..claims.corrections import errata

    items = errata(report.results)
    if not items:
        return ("\\section*{Errata}\n\\addcontentsline{toc}{section}{Errata}\n"
                "No statement was refuted or corrected.\n")
    out = ["\\section*{Errata}\n\\addcontentsline{toc}{section}{Errata}\n"
           f"{len(items)} printed statements are false as printed. Each is given as printed, with the least change "
           "that makes it true (proved in the section named), in the paper's notation.\n"]
    for e in items:
        ref = rf"\hyperref[{_claim_label(ids[e.claim_id])}]{{{_tt(e.claim_id)}}}" if e.claim_id in ids else _tt(e.claim_id)
        block = [rf"\subsection*{{{heading_tex(e.location)} \normalfont\small({ref})}}", r"{\sloppy\begin{description}",
                 r"\item[Printed] " + (_formula_block(e.printed) if e.printed else prose_tex(e.location)),
                 rf"\item[{'Change' if e.verdict == 'corrected' else 'Refuted'}] {prose_tex(e.change)}"
                 + (" (re-checked exactly)" if e.verified else "") + "."]
        if e.corrected:
            block.append(r"\item[Corrected] " + _formula_block(e.corrected))
        block.append(r"\end{description}}")
        out.append("\n".join(block))
    return "\n".join(out) + "\n"


def _scheme_tex(sid: str, path: str, report: AuditReport) -> str:
    ctx = report.context
    s = getattr(ctx, "schemes", {}).get(sid) if ctx is not None else None
    lines = [rf"\subsection*{{Scheme {escape(sid)}}}"]
    if s is None:
        lines.append(rf"File {_tt(path)}.")
        return "\n".join(lines)
    first, last = s.support()
    params = ", ".join(_latex_name(p) for p in s.params)
    lines.append(rf"{escape(s.name, True)} (file {_tt(path)}). Arity \(m = {s.arity}\), mask support "
                 rf"\([{first}, {last}]\)" + (rf", parameters \({params}\)" if params else "") + ". Symbol:")
    sym = math_display("a(z) = " + str(s.symbol.to_ratfunc()))
    lines.append(sym if sym is not None else _tt(str(s.symbol.to_ratfunc())))
    coeffs = [math_inline(str(c), 30) for c in s.mask()]
    if len(coeffs) <= 40 and all(coeffs):
        lines.append(rf"Mask \((a_{{{first}}}, \dots, a_{{{last}}})\) = (" + ", ".join(coeffs) + ").")
    else:
        lines.append(r"The mask \(a_i\) is the list of coefficients of \(z^i\) in \(a(z)\).")
    d = report.derived.get(sid) if isinstance(report.derived, dict) else None
    if isinstance(d, dict) and "effective_parameters" in d:
        inv = d.get("invariant")
        m = math_inline(str(inv), 60) if inv else None
        lines.append(f"Effective parameters: {escape(d['effective_parameters'])}"
                     + (("; the mask depends on them only through " + (m or _tt(inv))) if inv else "") + ".")
    return "\n".join(lines)


def _schemes(report: AuditReport) -> str:
    if not report.schemes:
        return ""
    return ("\\section*{Schemes}\n\\addcontentsline{toc}{section}{Schemes}\n"
            "Conventions: \\(p^{k+1}_i = \\sum_j a_{i-mj}\\, p^k_j\\), symbol \\(a(z) = \\sum_i a_i z^i\\), "
            "\\(\\sigma_m(z) = 1 + z + \\dots + z^{m-1}\\), \\(\\tau = a'(1)/m\\); smoothness \\(C^n\\) by the "
            "criterion \\(\\|(\\tfrac1m S_{n+1})^L\\|_\\infty < 1\\) on the difference scheme \\(S_{n+1}\\), or by "
            "certified bounds on the H\\\"older exponent.\n"
            + "\n".join(_scheme_tex(sid, path, report) for sid, path in sorted(report.schemes.items())) + "\n")


# ---- the printed statement, typeset from the claim's machine-readable fields ------------------------------

def _printed_from_fields(c: Claim) -> str | None:
    """Display math for what the claim's fields say (the checked form of the statement), or None."""
    f = c.fields or {}
    try:
        if c.kind in ("boundary",) and isinstance(f.get("branches"), list):
            rows = []
            for b in f["branches"]:
                where = ", ".join(str(w) for w in b.get("where", []))
                rows.append(printed_form(str(b.get("curve", "")) + (" for " + where if where else "")))
            return "\n".join(rows)
        if c.kind == "region" and isinstance(f.get("any_of"), list):
            rows = [printed_form(" and ".join(_chain([str(x) for x in branch]))) for branch in f["any_of"]]
            return (f"\\(C^{{{escape(f.get('smoothness', 'n'))}}}\\) on the union of\n" + "\n".join(rows))
        if c.kind == "example_interval" and isinstance(f.get("interval"), list):
            at = ", ".join(f"{k} = {v}" for k, v in (f.get("at") or {}).items())
            chain = f"{f['interval'][0]} < {f.get('param', 'x')} < {f['interval'][1]}"
            d = math_inline(chain, 60)
            return (rf"\(C^{{{escape(f.get('smoothness', 'n'))}}}\) for {d or escape(chain)}"
                    + (f" at {prose_tex(at)}" if at else "") + ".")
        if c.kind == "value" and isinstance(f.get("expected"), (str, int)) and f.get("quantity"):
            q = str(f["quantity"])
            lhs = {"symbol": "a(z)", "tau": "tau", "derivative": f"a^({f.get('order', 'k')})(1)/m"}.get(q)
            if lhs is None:
                return rf"{escape(q.replace('_', ' '))} \(=\) " + (math_inline(str(f["expected"]), 60)
                                                                 or _tt(f["expected"])) + "."
            return printed_form(f"{lhs} = " + " ".join(str(f["expected"]).split()))
        if c.kind == "divides" and isinstance(f.get("factor"), str):
            d = math_inline(f["factor"], 80)
            return (d + r" divides \(a(z)\)" + (f" at {prose_tex(f['at'])}" if f.get("at") else "") + ".") if d else None
        if c.kind == "derivatives" and isinstance(f.get("values"), list):
            parts = []
            for k, v in f["values"]:
                mv = math_inline(str(v), 30)
                if mv is None:
                    return None
                parts.append(rf"\(a^{{({int(k)})}}(1)/m = {mv[2:-2]}\)")
            return ", ".join(parts) + "."
    except (TypeError, ValueError, KeyError, AttributeError):
        return None
    return None


def _chain(conds: list[str]) -> list[str]:
    """``["x < a", "b < y", "y < c"]`` as ``["x < a", "b < y < c"]`` (chained where two conditions share y)."""
    out: list[str] = []
    for cond in conds:
        if out and " < " in cond and " < " in out[-1]:
            left, _, right = cond.partition(" < ")
            if out[-1].rsplit(" < ", 1)[1].strip() == left.strip():
                out[-1] = out[-1] + " < " + right
                continue
        out.append(cond)
    return out


def _witness_tex(c: Claim, v: Verdict, arity: int | None) -> str:
    """The deciding numbers of a refutation: the exact witness point and the value there."""
    ev = v.evidence or {}
    cx, val = ev.get("counterexample"), ev.get("value")
    if not isinstance(cx, dict) or not cx or v.verdict not in ("refuted", "corrected"):
        return ""
    pt = _inline_dict({k: x for k, x in cx.items() if isinstance(x, (str, int))})
    if pt is None:
        return ""
    s = "Witness: " + pt
    if isinstance(val, str) and (mv := math_inline(val, 40)) is not None:
        approx = ""
        try:
            approx = rf" \(\approx {float(Fraction(val)):.6g}\)"
        except (ValueError, ZeroDivisionError):
            pass
        if c.kind in ("region", "boundary", "example_interval") and "smoothness" in (c.fields or {}):
            n, L = int(c.fields["smoothness"]), int(c.fields.get("L", 1))
            m = arity if arity else "m"
            s += (rf", where \(\|(\tfrac1{{{m}}} S_{{{n + 1}}})^{{{L}}}\|_\infty = {mv[2:-2]}\){approx}, "
                  r"so the criterion fails there")
        else:
            s += f", where the value is {mv}{approx}"
    return s + "."


def _interval_tex(iv: dict, var: str) -> str | None:
    """``lo < var < hi`` for an exact interval of the evidence ({lower, upper: {exact, float}}), with decimals."""
    lo, hi = iv.get("lower"), iv.get("upper")
    ends = []
    for e in (lo, hi):
        if not isinstance(e, dict) or not isinstance(e.get("exact"), str):
            return None
        m = ascii_math(e["exact"])
        if m is None:
            return None
        ends.append((m, e.get("float")))
    approx = ", ".join(f"{x:.6g}" for _, x in ends if isinstance(x, float))
    return (rf"\({ends[0][0]} < {var} < {ends[1][0]}\)"
            + (rf" (\(\approx\) {approx})" if approx and len(ends) == 2 else ""))


def _region_numbers(c: Claim, v: Verdict) -> str:
    """The exact criterion region a region claim was decided against (one parameter, or t of a pencil)."""
    ev = v.evidence or {}
    crit = ev.get("criterion")
    if c.kind != "region" or not isinstance(crit, str):
        return ""
    if isinstance(ev.get("certified_t_region"), list):
        ivs, var = ev["certified_t_region"], "t"
        inv = ev.get("invariant")
        where = (r", where \(t = " + ascii_math(inv) + r"\)") if isinstance(inv, str) and ascii_math(inv) else ""
    elif isinstance(ev.get("certified"), list):
        ivs, var, where = ev["certified"], None, ""
        params = [k for k in ((c.fields or {}).get("param"),) if k] or re.findall(r"[A-Za-z]\w*", " ".join(
            str(x) for x in (c.fields or {}).get("condition", [])))[:1]
        var = ascii_math(params[0]) if params else None
    else:
        return ""
    if var is None:
        return ""
    parts = [t for t in (_interval_tex(iv, var) for iv in ivs if isinstance(iv, dict)) if t]
    if not parts or len(parts) > 4:
        return ""
    return (" The exact region where " + prose_tex(crit) + " is " + " or ".join(parts) + where + ".")


def _claim_section(i: int, r: ClaimResult, figs: list[Figure], tex_dir: str | None, cert: str | None = None,
                   cert_folder: str = "certificates", arity: int | None = None, err=None,
                   checked: str | None = None) -> str:
    c, v = r.claim, r.verdict
    tid = r"\texttt{" + escape(c.id) + "}"
    head = r"\texorpdfstring{" + tid + ": " + prose_tex(c.location) + "}{" + escape(pdf_plain(c.id + ": " + c.location)) + "}"
    parts = [rf"\section[{head}]{{{head}}}\label{{{_claim_label(i)}}}",
             "{\\sloppy",
             "\\begin{description}"]
    typeset = _printed_from_fields(c)
    parts.append(r"\item[Printed] " + (typeset if typeset is not None else prose_tex(c.statement)))
    parts.append(r"\item[Transcribed] {\small\ttfamily " + escape(c.statement, True) + "}")
    parts.append(rf"\item[Verdict] {_verdict(v.verdict)}" + (rf" \quad(scheme {_tt(c.scheme)})" if c.scheme else ""))
    proof = prose_tex(v.reason)
    wit = _witness_tex(c, v, arity)
    parts.append(r"\item[" + ("Proof" if v.verdict != "undetermined" else "Why") + "] " + proof
                 + (". " if not proof.endswith(".") else " ") + wit + _region_numbers(c, v))
    if v.correction is not None:
        if err is not None and err.corrected and err.change != v.correction:
            parts.append(r"\item[Correction] " + prose_tex(err.change) + "\n" + _formula_block(err.corrected))
        else:
            parts.append(rf"\item[Correction] {_correction_tex(v.correction)}")
    if c.note:
        parts.append(rf"\item[Note] {prose_tex(c.note)}")
    if cert:
        if cert.startswith("no certificate"):
            parts.append(rf"\item[Certificate] none ({prose_tex(cert[len('no certificate: '):])})")
        else:
            parts.append(rf"\item[Certificate] {_tt(cert_folder.rstrip('/') + '/' + cert)}")
            if checked:
                parts.append(r"\item[Checked] " + prose_tex(checked))
    parts.append("\\end{description}")
    parts.append("}")
    if figs:
        parts.append(_figure_group_tex(figs, tex_dir, c.id))
    return "\n".join(parts) + "\n"


def _correction_tex(corr: str) -> str:
    """The audit's correction: a formula displayed (typeset), else prose with its formulas typeset."""
    disp = math_display(corr)
    if disp is None and ": " in corr:
        head, _, tail = corr.rpartition(": ")
        d2 = math_display(tail)
        if d2 is not None:
            return prose_tex(head) + ":\n" + d2
    return disp if disp is not None else prose_tex(corr)


def _figure_group_tex(figs: Sequence[Figure], tex_dir: str | None, cid: str) -> str:
    """The figures of one claim side by side, in place (float H), each with its own caption line."""
    cells = []
    for k, fig in enumerate(figs):
        path = _figure_path(fig, tex_dir)
        label = f"({chr(ord('a') + k)}) " if len(figs) > 1 else ""
        cells.append("\\begin{minipage}[t]{0.42\\linewidth}\\centering\n"
                     f"\\includegraphics[width=\\linewidth]{{{path}}}\\par\n"
                     f"{{\\footnotesize {label}{prose_tex(fig.caption)}\\par}}\n\\end{{minipage}}")
    body = ""
    for k, cell in enumerate(cells):
        body += cell + ("\\hfill\n" if k % 2 == 0 and k + 1 < len(cells) else "\n\\par\\medskip\n")
    caption = f"Figures of {escape(cid)}" if len(figs) > 1 else f"Figure of {escape(cid)}"
    return "\\begin{figure}[H]\n\\centering\n" + body + f"\\caption{{{caption}}}\n\\end{{figure}}\n"


def _recheck(cert_path: str, certificates: dict[str, str] | None = None, n_claims: int = 0) -> str:
    if certificates is None:
        stored = "The results of the exact arithmetic can be stored as re-checkable certificates. "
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
            "The full exact evidence of every verdict (isolating intervals, minimal polynomials, certified "
            "areas, residue classes) is in the audit's JSON (\\texttt{subcert audit CLAIMS --json FILE}); the "
            "whole audit is re-run from the scheme and claims files with \\texttt{subcert audit} or, for the "
            "papers of the repository, \\texttt{make verify} (the reports are byte-identical across runs on "
            "the same inputs).\n")


def _paper_id(report: AuditReport) -> str:
    pid = str(report.paper.get("id") or "paper")
    return safe_filename(pid)


def render_certificate(report: AuditReport, figures: Sequence[Figure] = (), tex_dir: str | None = None,
                       certificates: dict[str, str] | None = None, folder: str | None = None,
                       cert_folder: str | None = None, checked: dict[str, str] | None = None) -> str:
    """The referee report of ``report`` as a complete LaTeX document (a str).

    Guarantees: a deterministic function of ``report`` and ``figures`` (no dates, no environment); every
    string of the report is escaped, typeset from the safe parser's tree, or typeset by :func:`prose_tex`
    (which lets no LaTeX syntax of its input through); it needs only packages of Debian's
    texlive-latex-base/-recommended/-extra. Contents: title block with the paper's citation, summary table
    (id, location, typeset statement, verdict), Errata (every refuted or corrected statement: printed, the
    least change, corrected; :mod:`subcert.claims.corrections`), the schemes (symbol typeset, mask), one
    section per claim (printed statement typeset from the claim's fields with the transcription verbatim,
    verdict, proof with the deciding numbers, correction, its figures in place, its certificate), remaining
    figures, "How to re-check". The raw evidence is not typeset: it stays in the audit's JSON.
    ``tex_dir``: folder the .tex will be written to (absolute figure paths are made relative to it).
    ``certificates``: claim id -> certificate file name, or "no certificate: reason" (each claim's section
    says which); ``folder``: the certificates folder named in "How to re-check" (default
    reports/<paper id>/certificates); ``cert_folder``: the folder each claim's certificate file is named in,
    relative to the report (default "certificates"); ``checked``: claim id -> the statement the trusted checker
    verified of that certificate (printed beside it).
    Raises ValueError for a figure whose path LaTeX cannot take safely.
    """
    from ..claims.corrections import errata

    paper = report.paper or {}
    title = prose_tex(paper.get("title", "untitled"))
    source = escape(paper.get("source", ""), True)
    by_claim: dict[str, list[Figure]] = {}
    loose: list[Figure] = []
    ids = {r.claim.id: i for i, r in enumerate(report.results)}
    for f in figures:
        (by_claim.setdefault(f.claim, []) if f.claim in ids else loose).append(f)
    for f in figures:  # every path is checked, also of figures that are not shown
        _figure_path(f, tex_dir)
    counts = report.counts()
    tally = ", ".join(f"{n} {v}" for v, n in counts.items() if n)
    ctx = report.context
    errs = {e.claim_id: e for e in errata(report.results)}
    body = [PREAMBLE,
            "\\hypersetup{pdftitle={Referee report: " + escape(pdf_plain(paper.get("title", ""), 200)) + "}}",
            "\\title{Referee report\\\\[0.4ex]\\large on the claims of ``" + title + "''}",
            "\\author{\\parbox{0.9\\linewidth}{\\centering " + (source + "\\\\[0.6ex]" if source else "")
            + "\\normalsize every statement checked by \\texttt{subcert} with exact arithmetic}}",
            "\\date{}",
            "\\begin{document}",
            "\\maketitle",
            "\\begin{abstract}\n"
            f"The paper's {len(report.results)} checkable statements were transcribed and each was decided by "
            f"exact arithmetic (rational functions over \\(\\mathbb{{Q}}\\), real algebraic numbers, rigorous ball "
            f"enclosures): {escape(tally)}. \\emph{{Confirmed}}: proved; \\emph{{refuted}}: false, with an exact "
            "witness; \\emph{corrected}: false as printed, and the least change that makes it true is proved "
            "instead; \\emph{undetermined}: not decided, for the reason given. The Errata list every false "
            "statement in the paper's notation, ready to send to the authors; each claim's section gives the "
            "proof and, where one exists, the certificate an independent checker re-checks.\n\\end{abstract}",
            "{\\small\\begin{multicols}{2}\\tableofcontents\\end{multicols}}",
            _summary(report),
            _errata(report, ids),
            _schemes(report)]
    for i, r in enumerate(report.results):
        s = getattr(ctx, "schemes", {}).get(r.claim.scheme) if ctx is not None and r.claim.scheme else None
        body.append(_claim_section(i, r, by_claim.get(r.claim.id, []), tex_dir,
                                   None if certificates is None else certificates.get(r.claim.id, ""),
                                   cert_folder or "certificates", arity=getattr(s, "arity", None),
                                   err=errs.get(r.claim.id),
                                   checked=None if checked is None else checked.get(r.claim.id)))
    if loose:
        body.append("\\section*{Further figures}\n\\addcontentsline{toc}{section}{Further figures}\n")
        body += [_figure_group_tex([f], tex_dir, f.caption[:40]) for f in loose]
    body.append(_recheck(folder or f"reports/{_paper_id(report)}/certificates", certificates, len(report.results)))
    body.append("\\end{document}\n")
    return "\n".join(body)


def audit_report(report: AuditReport, reports_dir: str = "reports", figures: Sequence[Figure] = (),
                 name: str = "certificate.tex") -> str:
    """Write ``reports_dir``/<paper id>/``name`` (atomically: temporary file and rename); return its path.

    The paper id is reduced to ``[A-Za-z0-9._-]`` for the folder name (atomic.safe_filename)."""
    out_dir = os.path.join(reports_dir, _paper_id(report))
    path = os.path.join(out_dir, name)
    write_text_atomic(path, render_certificate(report, figures, tex_dir=os.path.abspath(out_dir)))
    return path


def report_from_dict(d: dict, claims_path: str | None = None) -> AuditReport:
    """An AuditReport from its ``as_dict()`` (e.g. a saved audit.json): ``report_from_dict(r.as_dict())``
    has the same ``as_dict()`` as ``r``. Claim fields (the claims file's check parameters) are not part of the
    JSON: they come back empty, or, with ``claims_path``, are read from that claims file (matched by claim id;
    its schemes are loaded so that the report can typeset them). Raises InputError on a malformed dictionary
    or claims file."""
    try:
        results = []
        for c in d["claims"]:
            if c["verdict"] not in VERDICTS:
                raise InputError(f"unknown verdict {c['verdict']!r}")
            claim = Claim(c["id"], c["location"], c["statement"], c["kind"], c.get("scheme"), {})
            results.append(ClaimResult(claim, Verdict(c["verdict"], c["reason"], dict(c.get("evidence") or {}),
                                                      c.get("correction"))))
        rep = AuditReport(dict(d["paper"]), dict(d.get("schemes") or {}), results, dict(d.get("derived") or {}))
    except (KeyError, TypeError) as e:
        raise InputError(f"not an audit report dictionary: missing or bad {e}") from None
    if claims_path is not None:
        from types import SimpleNamespace

        from ..claims.checks import KINDS
        from ..claims.io import load_claims

        cf = load_claims(claims_path, KINDS)
        by_id = {c.id: c for c in cf.claims}
        rep.results = [ClaimResult(by_id.get(r.claim.id, r.claim), r.verdict) for r in rep.results]
        rep.context = SimpleNamespace(schemes=cf.schemes)
    return rep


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


MAX_TEX_PASSES = 5  # pdflatex passes before the auxiliary files are declared not to settle


def compile_pdf(tex_path: str, timeout: float = 300) -> tuple[bool, str]:
    """Compile ``tex_path`` to PDF with ``pdflatex -interaction=nonstopmode -halt-on-error`` in its folder, pass
    after pass until a pass writes the auxiliary files (.aux, .toc, .out, .lof, .lot) it read: at most
    MAX_TEX_PASSES passes (the reports need no BibTeX or index, so pdflatex alone is the whole build).

    Returns (True, "wrote X.pdf (...)") or (False, the reason: TeX missing, the first errors of the log, the
    auxiliary files not settling, or the timeout, which bounds all passes together). Never raises for TeX
    failures. Runs with SOURCE_DATE_EPOCH=0, FORCE_SOURCE_DATE=1 (with the preamble's \\pdfinfoomitdate and
    \\pdftrailerid the PDF is byte-identical across runs) and TeX's default restricted shell escape. On timeout
    the whole process group is killed.
    """
    tex_path = os.path.abspath(tex_path)
    folder, name = os.path.split(tex_path)
    if shutil.which("pdflatex") is None:
        return False, f"TeX is not installed: wrote {tex_path} only"
    env = dict(os.environ, SOURCE_DATE_EPOCH="0", FORCE_SOURCE_DATE="1")
    # TeX's auxiliary files (and its log, which has dates) go to a scratch folder: the report folder then
    # holds only deterministic files, and a failed run leaves no half-written PDF
    build = tempfile.mkdtemp(dir=folder, prefix=".tex-build-")
    try:
        return _pdflatex(folder, name, build, env, timeout)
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


def _pdflatex(folder: str, name: str, build: str, env: dict, timeout: float) -> tuple[bool, str]:
    deadline = time.monotonic() + timeout
    cmd = ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "-file-line-error",
           f"-output-directory={os.path.basename(build)}", name]
    stem = os.path.splitext(name)[0]
    log = os.path.join(build, stem + ".log")
    kept_log = os.path.join(folder, stem + ".log")
    try:
        # a pass that writes the .aux/.toc/.out files equal to the ones it read is a fixed point, and only that
        # PDF is the same on every machine and every run: pass until one is (a table of contents and labels
        # settle in two or three passes)
        for _ in range(MAX_TEX_PASSES):
            before = _aux_state(build)
            rc, out = _run(cmd, folder, env, deadline - time.monotonic())
            if rc != 0 or _aux_state(build) == before:
                break
        else:
            rc, out = 1, f"the table of contents and labels did not settle within {MAX_TEX_PASSES} passes".encode()
    except OSError as e:
        return False, f"cannot run pdflatex: {e}"
    if rc is None:
        return False, f"pdflatex did not finish within {timeout:g} s"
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
