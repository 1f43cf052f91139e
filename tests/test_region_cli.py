"""`subcert region`: the JSON contract, the exact literature regions, bad input."""

import json
import os
import random
from fractions import Fraction as F
from types import SimpleNamespace

import pytest
from flint import fmpq, fmpq_poly, fmpz_mpoly_ctx

from subcert.analysis.region import PointLocator, region_2d_exact
from subcert.cli import main
from subcert.errors import InputError
from subcert.exact.algebraic import real_roots
from subcert.scheme import load_scheme

from .conftest import LITERATURE, PROOFS

DLG = os.path.join(LITERATURE, "dyn-levin-gregory-4point-family.toml")
HIDS = os.path.join(LITERATURE, "hassan-ivrissimtzis-dodgson-sabin-ternary-4point-family.toml")
HE = os.path.join(PROOFS, "he2025", "scheme-normalised.toml")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_contract_and_literature_region(capsys):
    code, out, _ = run(capsys, "region", DLG, "--smoothness", "1", "--L", "2", "--json", "--window=-1:1")
    d = json.loads(out)
    assert code == 0 and {"param", "smoothness", "L", "window", "intervals"} <= set(d)
    assert d["param"] == "w" and d["smoothness"] == 1 and d["L"] == 2 and d["window"] == ["-1", "1"]
    (iv,) = d["intervals"]
    assert iv["lower"]["exact"] == "0" and iv["upper"]["exact"] == "(-1 + sqrt(5))/8"


def test_window_edge_is_marked(capsys):
    code, out, _ = run(capsys, "region", HIDS, "--smoothness", "2", "--json", "--window", "1/10:1/2")
    (iv,) = json.loads(out)["intervals"]
    assert iv["lower"] == {"exact": "1/10", "float": 0.1, "window_edge": True}
    assert iv["upper"]["exact"] == "1/9"


def test_paper_line_omega_3_over_1000(capsys):
    code, out, _ = run(capsys, "region", HE, "--smoothness", "2", "--at", "omega=3/1000", "--json")
    d = json.loads(out)
    (iv,) = d["intervals"]
    assert 0.37333 < iv["lower"]["float"] < 0.37334 and 0.37345 < iv["upper"]["float"] < 0.37346
    assert len(d["poles"]) == 2


def test_plot_writes_pdf_and_png(tmp_path, capsys):
    stem = tmp_path / "fig"
    code, out, _ = run(capsys, "region", DLG, "--smoothness", "1", "--L", "2", "--window=-1:1", "--plot", str(stem))
    assert code == 0
    assert (tmp_path / "fig.pdf").stat().st_size > 1000 and (tmp_path / "fig.png").stat().st_size > 1000


def test_two_parameter_boxes(capsys):
    code, out, _ = run(capsys, "region", HE, "--smoothness", "0", "--box", "omega=0:1", "--box", "mu3=0:1",
                       "--json", "--max-seconds", "30")
    d = json.loads(out)
    assert code == 0 and d["areas"]["total"]["exact"] == "1"
    a = d["areas"]
    assert float(a["undecided_area"]["exact"].split("/")[0]) / float(a["undecided_area"]["exact"].split("/")[1]) < 0.01


@pytest.mark.parametrize("argv,needle", [
    (["--smoothness", "3"], "C^3 needs sigma_2(z)^4 | a(z)"),
    (["--smoothness", "1", "--window", "1:1"], "empty window"),
    (["--smoothness", "1", "--window", "1"], "expected LO:HI"),
    (["--smoothness", "1", "--param", "q"], "unknown or fixed parameter 'q'"),
    (["--smoothness", "1", "--box", "w=0:1"], "two free parameters"),
])
def test_bad_region_requests(argv, needle, capsys):
    code, out, err = run(capsys, "region", DLG, *argv)
    assert code == 2 and needle in err and out == "", err


def test_two_free_parameters_need_boxes_or_at(capsys):
    code, _, err = run(capsys, "region", HE, "--smoothness", "0")
    assert code == 2 and "exactly one free parameter" in err


@pytest.mark.parametrize("n", [0, 2])
def test_two_parameter_exact_and_boxes_agree_on_the_paper_family(capsys, n):
    """The exact decomposition and the independent box search report the same region."""
    code, out, _ = run(capsys, "region", HE, "--smoothness", str(n), "--box", "omega=-10:10", "--box", "mu3=-10:10",
                       "--method", "both", "--json", "--max-seconds", "60")
    d = json.loads(out)
    assert code == 0 and d["agreement"]["agree"] and d["agreement"]["points_checked"] > 2000
    assert d["exact"]["method"].startswith("cylindrical") and d["exact"]["counts"]["inside_sectors"] > 0
    assert d["boxes"]["areas"]["undecided_area"]["float"] / 400 <= 0.001 + 1e-12


def test_agreement_finds_a_disagreement():
    """agreement() both ways: boxes that match the region agree; a wrong box, or a point that an inside and an
    outside box share, is a disagreement."""
    from fractions import Fraction as F
    from types import SimpleNamespace

    from subcert.analysis.region import agreement

    asked = []
    exact = SimpleNamespace(contains=lambda p: asked.append(p) or p[0] < 1)  # the region x < 1
    left, right = ((F(0), F(1, 2)), (F(0), F(1))), ((F(1, 2), F(9, 10)), (F(0), F(1)))
    far = ((F(2), F(3)), (F(0), F(1)))
    good = agreement(exact, SimpleNamespace(inside=[left, right], outside=[far]))
    assert good["agree"] and good["points_checked"] == len(asked) == 15  # corners and centre of each box
    bad = agreement(exact, SimpleNamespace(inside=[left, far], outside=[]))
    assert not bad["agree"] and F(bad["first_disagreement"][0]) >= 1
    touching = ((F(1, 2), F(1)), (F(0), F(1)))  # "outside", but it shares the corners (1/2, 0), (1/2, 1) with left
    both = agreement(SimpleNamespace(contains=lambda p: True), SimpleNamespace(inside=[left], outside=[touching]))
    assert not both["agree"]


# ---- the fast point location of the agreement check, against the plain one --------------------------------


class _WrongOnRoots(PointLocator):
    """A deliberately wrong locator: it treats a point on a section as just below it."""

    def section_cmp(self, section, xq, yq, at=None):
        c = super().section_cmp(section, xq, yq, at)
        return 1 if c == 0 else c


class _WrongIndex(PointLocator):
    """A deliberately wrong locator: it compares with the other root of a section (an error where there is
    none)."""

    def section_cmp(self, section, xq, yq, at=None):
        return super().section_cmp(SimpleNamespace(poly=section.poly, index=1 - section.index)
                                   if section.index < 2 else section, xq, yq, at)


def _answer(f, *args):
    try:
        return f(*args)
    except IndexError:  # a wrong locator may ask for a root that does not exist
        return "error"


def _mismatches(fast, plain, points) -> list:
    """The points where ``fast`` does not give plain's answer (an IndexError counts as a wrong answer)."""
    return [p for p in points if _answer(fast, p) != plain(p)]


def test_quadratic_section_comparison_matches_isolated_roots():
    """section_cmp against the isolated real roots (real_roots, cmp_rational) of random integer quadratics and
    lines in (x, y) at random rational x, with y random, on a root, at the vertex, at a double root; and both
    deliberately wrong comparisons disagree with it somewhere."""
    rng = random.Random(7)
    ctx = fmpz_mpoly_ctx.get(("x", "y"), "lex")
    xg, yg = ctx.gens()
    cases = []
    for trial in range(400):
        xq = fmpq(rng.randint(-40, 40), rng.randint(1, 9))
        r0, r1 = fmpq(rng.randint(-30, 30), rng.randint(1, 5)), fmpq(rng.randint(-30, 30), rng.randint(1, 5))
        shape = trial % 4
        if shape == 0:  # rational roots r0 + x, r1 - x at every x (sometimes a double root)
            p = (yg * int(r0.q) - int(r0.p) - xg * int(r0.q)) * (yg * int(r1.q) - int(r1.p) + xg * int(r1.q))
        elif shape == 1:  # random quadratic
            p = sum(rng.randint(-9, 9) * xg**a * yg**b for a in range(3) for b in range(3 - a)) + rng.randint(1, 9) * yg**2
        elif shape == 2:  # a double root y = r0 over every x
            p = (yg * int(r0.q) - int(r0.p)) ** 2 + 0 * xg
        else:  # a line
            p = rng.randint(1, 9) * yg - rng.randint(-9, 9) * xg - rng.randint(-9, 9)
        d = {b: 0 for b in range(3)}
        for (a, b), c in p.to_dict().items():
            d[int(b)] += int(c) * xq ** int(a)
        gq = fmpq_poly([d[0], d[1], d[2]])
        roots = real_roots(gq.numer())
        ys = [fmpq(rng.randint(-400, 400), rng.randint(1, 12)) for _ in range(3)]
        ys += [r.lo for r in roots if r.is_rational()]
        if gq.degree() == 2:
            ys.append(-gq.coeffs()[1] / (2 * gq.coeffs()[2]))
        for k in range(len(roots)):
            for y in ys:
                cases.append((SimpleNamespace(poly=p, index=k), xq, y, roots[k].cmp_rational(y)))
    assert len(cases) > 2000
    assert sum(1 for *_, want in cases if want == 0) > 100  # many points exactly on a root

    def wrong(loc):
        return [c for c in cases if _answer(loc.section_cmp, c[0], c[1], c[2]) != c[3]]

    loc = PointLocator(SimpleNamespace())
    assert wrong(loc) == []
    assert wrong(_WrongOnRoots(SimpleNamespace())) and wrong(_WrongIndex(SimpleNamespace()))


def _test_points(ex, rng) -> list:
    """Rational points of the box of ``ex``: random ones, a grid (points sharing x and y), the window edges and
    corners, the vertical lines over the rational critical values, and points exactly on the arcs of the
    sections linear in y (rational there)."""
    (x0, x1), (y0, y1) = ((F(int(a.p), int(a.q)), F(int(b.p), int(b.q))) for a, b in ex.box)
    wx, wy = x1 - x0, y1 - y0
    pts = [(x0 + wx * F(rng.randint(0, 10**4), 10**4 + rng.randint(0, 99)),
            y0 + wy * F(rng.randint(0, 10**4), 10**4 + rng.randint(0, 99))) for _ in range(150)]
    pts += [(x0 + wx * F(i, 11), y0 + wy * F(j, 8)) for i in range(12) for j in range(9)]
    pts += [(x, y0 + wy * F(rng.randint(0, 70), 70)) for x in (x0, x1) for _ in range(10)]
    pts += [(x0 + wx * F(rng.randint(0, 70), 70), y) for y in (y0, y1) for _ in range(10)]
    pts += [(c.lo, y0 + wy * F(rng.randint(0, 70), 70)) for c in ex.critical if c.is_rational()]
    for col in ex.columns:
        for s in col.sections:
            if s.poly.degrees()[1] != 1:
                continue
            d = s.poly.to_dict()
            for _ in range(5):  # a rational x of the column, the section's (rational) y there
                x = col.sample_x + fmpq(rng.randint(-50, 50), 10**6)
                if not (col.lower.cmp_rational(x) < 0 < col.upper.cmp_rational(x)):
                    continue
                c0 = sum(int(c) * x ** int(a) for (a, b), c in d.items() if b == 0)
                c1 = sum(int(c) * x ** int(a) for (a, b), c in d.items() if b == 1)
                y = -fmpq(c0) / c1
                if y0 <= F(int(y.p), int(y.q)) <= y1:
                    pts.append((x, y))
    return pts


@pytest.mark.parametrize("n", [0, 2])
def test_point_locator_matches_plain_location(n):
    """PointLocator.contains == ExactRegion2D.contains on the paper's family, on the box [-10, 10]^2 and on a
    narrow box whose lower edge crosses the region (so that points on a section and in the sector beside it can
    differ): the points of _test_points; the two deliberately wrong locators disagree with the plain one."""
    scheme = load_scheme(HE)
    rng = random.Random(n)
    wide, _ = region_2d_exact(scheme, n, 1, ((F(-10), F(10)), (F(-10), F(10))))
    col = next(c for c in wide.columns if any(c.sectors))
    xs, ys = col.samples[col.sectors.index(True)]  # a rational point of an open inside sector
    xs, ys = F(int(xs.p), int(xs.q)), F(int(ys.p), int(ys.q))
    narrow, _ = region_2d_exact(scheme, n, 1, ((xs - F(1, 10**4), xs + F(1, 10**4)), (ys, F(10))))
    wrong = {"on roots": 0, "index": 0}
    for ex in (wide, narrow):
        pts = _test_points(ex, rng)
        assert len(pts) > 300
        plain = ex.contains
        assert _mismatches(PointLocator(ex).contains, plain, pts) == []
        wrong["on roots"] += len(_mismatches(_WrongOnRoots(ex).contains, plain, pts))
        wrong["index"] += len(_mismatches(_WrongIndex(ex).contains, plain, pts))
    assert narrow.contains((xs, ys)) and not narrow.contains((xs, F(10)))
    assert all(wrong.values()), wrong


def test_point_locator_errors_are_the_plain_ones():
    """Outside the box, or a float coordinate: the same InputError as ExactRegion2D.contains."""
    ex, _ = region_2d_exact(load_scheme(HE), 0, 1, ((F(0), F(1)), (F(0), F(1))))
    for bad in ((F(2), F(1, 2)), (0.5, F(1, 2))):
        with pytest.raises(InputError) as plain:
            ex.contains(bad)
        with pytest.raises(InputError) as fast:
            PointLocator(ex).contains(bad)
        assert str(fast.value) == str(plain.value)
