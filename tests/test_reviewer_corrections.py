"""Corrections in the paper's form (subcert.claims.corrections): the minimal change to the printed formula,
found and re-checked exactly, and refused where it does not hold."""

from __future__ import annotations

from fractions import Fraction

from hypothesis import given
from hypothesis import strategies as st

from subcert.claims.corrections import erratum, errata, insert_denominator_factor, number_changes
from subcert.claims.corrections import _term_fix as term_fix
from subcert.claims.model import Claim, ClaimResult, Verdict

PRINTED_TERM = "2813902848*mu3^2 + 256*mu3*(-4601408 + 10580321*omega) + 15*(2695936 + 42072096*omega^2 - 43318144*omega)"


def _r(kind, fields, verdict, evidence=None, correction=None, statement="s", cid="c"):
    return ClaimResult(Claim(cid, "Sec. 1", statement, kind, "f", fields),
                       Verdict(verdict, "reason", evidence or {}, correction))


def test_a_transposed_digit_in_a_printed_term_is_found_and_checked():
    # he2025, norm-S1: the omega^2 coefficient of this numerator is 631081035 = 15 * 42072069
    assert term_fix(PRINTED_TERM, "omega^2", Fraction(631081440), Fraction(631081035)) == (
        "42072096", "42072069", PRINTED_TERM.replace("42072096", "42072069"))
    # the constant term: 15 * 2695936 = 40439040; one literal fixes it
    old, new, fixed = term_fix(PRINTED_TERM, "1", Fraction(40439040), Fraction(40439055))
    assert (old, new) == ("2695936", "2695937")
    # refused: the printed coefficient named is not this term's (another term of the class is meant)
    assert term_fix(PRINTED_TERM, "omega^2", Fraction(631081441), Fraction(631081035)) is None
    # refused: no single integer moves omega^2 by 1 (it comes as 15 * c)
    assert term_fix(PRINTED_TERM, "omega^2", Fraction(631081440), Fraction(631081441)) is None


def test_norm_erratum_names_the_digit_in_the_printed_term():
    msg = ("in the printed term 32*(19721295*omega^2 + 84642568*omega*mu3 - 20305380*omega + 87934464*mu3^2 - "
           "36811264*mu3 + 1263720): omega^2: printed 631081440, exact 631081035")
    r = _r("norm_classes", {"classes": [{"scale": "1/10368", "terms": [[1, PRINTED_TERM]]}]}, "corrected",
           {"differences": [{"terms": [msg]}]}, correction="max{...}")
    e = erratum(r)
    assert e.verified and "42072096 should read 42072069" in e.change
    assert e.printed == PRINTED_TERM and e.corrected == PRINTED_TERM.replace("42072096", "42072069")


def test_a_missing_denominator_factor_is_inserted_in_the_printed_form():
    expected = "-1/(16*z^3*(1 + w)) * (1+z)^4"
    r = _r("value", {"quantity": "symbol", "expected": expected}, "corrected",
           {"printed_over_actual": "2*w - 1"}, correction="a(z) = ...",
           statement="a(z) = -1/(16 z^3 (1 + w)) (1+z)^4")
    e = erratum(r)
    assert e.verified and "lacks the factor (2*w - 1)" in e.change
    assert e.printed == "a(z) = -1/(16 z^3 (1 + w)) (1+z)^4"
    assert e.corrected == "a(z) = -1/(16 z^3 (1 + w) (2*w - 1)) (1+z)^4"
    assert insert_denominator_factor(expected, "2*w - 1") == "-1/(16*z^3*(1 + w)*(2*w - 1)) * (1+z)^4"
    assert insert_denominator_factor("(1+z)^2", "w") is None  # no denominator: nothing to insert into


def test_a_factor_that_is_not_the_ratio_is_not_inserted():
    """The insertion is re-checked: printed = corrected * R exactly. A wrong R falls back to the audit's text."""
    r = _r("value", {"quantity": "symbol", "expected": "-1/(16*z^3*(1 + w)) * (1+z)^4"}, "corrected",
           {"printed_over_actual": "w/0"}, correction="a(z) = (the audit's formula)")
    e = erratum(r)
    assert not e.verified and e.change == "a(z) = (the audit's formula)"


def test_rounded_decimals_and_family_signs():
    r = _r("example_interval", {"interval": ["0.372", "0.3756"]}, "corrected",
           correction="0.3721 < mu3 < 0.3755 (the exact interval rounded inward to 4 digits)")
    e = erratum(r)
    assert e.change.startswith("the lower end 0.372 should read 0.3721; the upper end 0.3756 should read 0.3755")
    assert (e.printed, e.corrected) == ("0.372 < mu3 < 0.3756", "0.3721 < mu3 < 0.3755")
    f = _r("design_families", {}, "corrected", {"families": [{"family": "1", "correction": "omega = -2 (printed 2)"},
                                                             {"family": "3"}]})
    assert erratum(f).change == "solution 1): omega = 2 should read omega = -2"


def test_a_product_factor_off_by_one_symbol():
    r = _r("reproduction_rule", {"factor": "tau - 1"}, "corrected",
           correction="a^(k)(1) = m * prod_{l=0}^{k-1} (tau - l), k = 0..d",
           statement="S_a reproduces iff a^(k)(1) = m prod_{l=0}^{k-1} (tau - 1), k = 0..d")
    e = erratum(r)
    assert e.change == "the factor (tau - 1) should read (tau - l)"
    assert e.corrected == "a^(k)(1) = m prod_{l=0}^{k-1} (tau - l)"


def test_only_refuted_and_corrected_claims_have_errata():
    ok = _r("value", {}, "confirmed", cid="a")
    und = _r("value", {}, "undetermined", cid="b")
    bad = _r("value", {}, "refuted", cid="c")
    assert [e.claim_id for e in errata([ok, und, bad])] == ["c"]
    assert erratum(bad).change == "false as printed: reason" and erratum(bad).corrected is None


@given(st.integers(1, 10**9), st.integers(1, 10**9), st.integers(1, 10**9))
def test_number_changes_both_ways(a, b, c):
    p = f"mu3 = ({a} + sqrt({b}))/{c}"
    assert number_changes(p, p) is None  # nothing changed: not a correction
    assert number_changes(p, f"mu3 = ({a} + sqrt({b}))/{c + 1}") == [(str(c), str(c + 1))]
    assert number_changes(p, f"mu3 = ({a} - sqrt({b}))/{c}") is None  # a sign is not a digit
    assert number_changes(p, f"mu3 = ({a + 1} + sqrt({b + 1}))/{c + 1}") is None  # three changes: not minimal
