"""`subcert report SCHEME --tables/--figures` for authors: any L, closed forms next to decimals, file names that
carry the scheme and the parameters, and a clear error (nothing written) for figures of a family without --at."""

from __future__ import annotations

import os
import re
from fractions import Fraction

from subcert.cli import main

from .conftest import LITERATURE

DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
DD4 = os.path.join(LITERATURE, "dubuc-deslauriers-4point.toml")
DD6 = os.path.join(LITERATURE, "dubuc-deslauriers-6point.toml")


def _dlg_mask(w: Fraction) -> tuple[int, list[Fraction]]:
    """The 4-point scheme's mask a_{-3..3} (Dyn, Levin, Gregory 1987), written out independently."""
    return -3, [-w, Fraction(0), Fraction(1, 2) + w, Fraction(1), Fraction(1, 2) + w, Fraction(0), -w]


def _norm_first_difference(first: int, a: list[Fraction], L: int) -> Fraction:
    """||(1/2 S_1)^L||_inf by brute force: b = a/(1+z) by long division, the iterated symbol
    b(z) b(z^2) ... b(z^(2^(L-1))), then the largest sum of |coefficients| over a residue class mod 2^L."""
    b, rem = [], list(a)
    for i in range(len(a) - 1):
        c = rem[i]
        b.append(c)
        rem[i + 1] -= c
    assert rem[-1] == 0
    prod = {0: Fraction(1)}
    for j in range(L):
        new: dict[int, Fraction] = {}
        for e, c in prod.items():
            for i, bi in enumerate(b):
                new[e + (first + i) * 2**j] = new.get(e + (first + i) * 2**j, Fraction(0)) + c * bi
        prod = new
    M = 2**L
    return max(sum(abs(c) for e, c in prod.items() if e % M == r) for r in range(M))


def test_norm_table_for_any_L_with_closed_forms_and_decimals(tmp_path, capsys):
    out = tmp_path / "t"
    assert main(["report", DLG, "--tables", str(out), "--at", "w=1/16", "--L", "1,3", "--L", "5"]) == 0
    norms = (out / "norms.tex").read_text()
    assert r"\(L = 1\) & \(L = 3\) & \(L = 5\) \\" in norms and r"\(L = 2\)" not in norms
    first, a = _dlg_mask(Fraction(1, 16))
    row = next(line for line in norms.splitlines() if line.startswith(r"\(S_{1}\)"))
    for L in (1, 3, 5):
        v = _norm_first_difference(first, a, L)
        assert rf"\(\frac{{{v.numerator}}}{{{v.denominator}}}^{{\ast}}\) \(\approx {float(v):.6g}\)" in row, (L, v)
    region = (out / "region.tex").read_text()
    assert r"\(C^{0}\) & 5 &" in region  # the region table follows the same L


def test_bad_L_is_an_input_error(tmp_path, capsys):
    for bad in ("0", "9", "1,x", ""):
        assert main(["report", DD4, "--tables", str(tmp_path / "t"), "--L", bad]) == 2
        err = capsys.readouterr().err
        assert "key '--L'" in err and err.count("\n") == 1
    assert not (tmp_path / "t").exists()


def test_holder_table_gives_the_closed_form(tmp_path, capsys):
    assert main(["report", DD6, "--tables", str(tmp_path)]) == 0
    holder = (tmp_path / "holder.tex").read_text()
    assert r"\(\log _{2}(64/9)\)" in holder  # alpha = log_2(64/9) (Daubechies-Lagarias; Rioul)
    lo, hi = re.findall(r"\\\(\\frac\{(\d+)\}\{(\d+)\}\\\)", holder)[:2]
    import math

    alpha = math.log2(64 / 9)  # for the test only: the exact bounds must enclose it
    assert Fraction(int(lo[0]), int(lo[1])) <= alpha + 1e-12 and alpha - 1e-12 <= Fraction(int(hi[0]), int(hi[1]))


def test_figure_names_carry_the_scheme_and_the_parameters(tmp_path, capsys):
    figs = tmp_path / "f"
    assert main(["report", DD4, "--figures", str(figs)]) == 0
    assert main(["report", DLG, "--figures", str(figs), "--at", "w=1/16"]) == 0
    assert main(["report", DLG, "--figures", str(figs), "--at", "w=-1/32"]) == 0
    names = sorted(os.listdir(figs))
    assert "limit-dubuc-deslauriers-4point.pdf" in names
    assert "limit-dyn-levin-gregory-4point-family-w1_16.pdf" in names
    assert "limit-dyn-levin-gregory-4point-family-wm1_32.pdf" in names
    assert not any(n.startswith("limit-scheme") for n in names)


def test_figures_of_a_family_need_a_member_and_nothing_is_written(tmp_path, capsys):
    t, f = tmp_path / "t", tmp_path / "f"
    assert main(["report", DLG, "--tables", str(t), "--figures", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "key '--at'" in err and "fix w with --at" in err and "Traceback" not in err
    assert not t.exists() and not f.exists()
