"""The JSON view of an Analysis (`subcert analyze --json`)."""

from __future__ import annotations

import math

from flint import fmpq

from ..analysis.analyze import Analysis, subsymbols
from ..exact.ratfunc import RatFunc

FLOAT_DIGITS = 17


def exact_str(x) -> str:
    """An exact value as a string the safe parser reads back ("1/2", "-3", or a rational function)."""
    if isinstance(x, RatFunc) and x.is_constant():
        x = x.constant_value()
    return str(x)


def cond_str(ring, poly) -> str:
    """A polynomial condition poly = 0, printed as the primitive integer polynomial (sign normalised)."""
    return str(ring.primitive(poly)[1])


def float_str(q: fmpq) -> str:
    """A decimal approximation for people (never used to decide anything): 17 significant digits.

    The digits are those mpmath's ``nstr(mpf(p) / q, 17)`` prints at 80 bits (the numerator rounded to 80 bits,
    the quotient rounded to nearest, then the digits), reproduced in integer arithmetic so that printing a
    number does not load mpmath; a number beyond 2^±3500 is left to mpmath itself."""
    p, d = int(q.p), int(q.q)
    if p == 0:
        return "0.0"
    sign = "-" if p < 0 else ""
    man, exp = _round_bits(abs(p), 1, _PREC)
    man, exp = _round_bits(man << exp, d, _PREC)
    bc = man.bit_length()
    if abs(exp + bc) > 3500:
        from mpmath import mp, mpf

        with mp.workprec(_PREC):
            return mp.nstr(mpf(p) / d, FLOAT_DIGITS)
    return sign + _digits_str(man, exp, bc, FLOAT_DIGITS)


_PREC = 80


def _round_bits(num: int, den: int, prec: int) -> tuple[int, int]:
    """(m, e) with m·2^e = num/den (both > 0) rounded to ``prec`` significant bits, to nearest with ties to
    even, and m odd: mpmath's normalised mpf of the quotient."""
    e = num.bit_length() - den.bit_length() - prec
    while True:
        n, D = (num, den << e) if e >= 0 else (num << -e, den)
        m, r = divmod(n, D)
        if m >> prec:
            e += 1
        elif not m >> (prec - 1):
            e -= 1
        else:
            break
    if 2 * r > D or (2 * r == D and m & 1):
        m += 1
    while not m & 1:
        m >>= 1
        e += 1
    return m, e


_LOG2_10 = math.log(10, 2)


def _digits_str(man: int, exp: int, bc: int, dps: int) -> str:
    """mpmath's ``to_str`` of the positive binary number man·2^exp (bc the bit length of man) with ``dps``
    digits: dps + 3 digits truncated, then rounded half up on the next digit, fixed point for a leading digit
    at 10^k with min(−dps//3, −5) < k < dps, else scientific; trailing zeros stripped."""
    bitprec = int((dps + 3) * _LOG2_10) + 10
    fixprec = max(bitprec - exp - bc, 0)
    fixdps = int(fixprec / _LOG2_10 + 0.5)
    off = exp + fixprec
    sf = man << off if off >= 0 else man >> -off
    digits = str(sf * 10**fixdps >> fixprec)
    exponent = len(digits) - fixdps - 1
    if len(digits) > dps and digits[dps] in "56789":
        digits = digits[:dps]
        i = dps - 1
        while i >= 0 and digits[i] == "9":
            i -= 1
        if i >= 0:
            digits = digits[:i] + str(int(digits[i]) + 1) + "0" * (dps - i - 1)
        else:
            digits = "1" + "0" * (dps - 1)
            exponent += 1
    else:
        digits = digits[:dps]
    if min(-(dps // 3), -5) < exponent < dps:
        if exponent < 0:
            digits = "0" * -exponent + digits
            split = 1
        else:
            split = exponent + 1
            if split > dps:
                digits += "0" * (split - dps)
        exponent = 0
    else:
        split = 1
    digits = (digits[:split] + "." + digits[split:]).rstrip("0")
    if digits[-1] == ".":
        digits += "0"
    if exponent == 0:
        return digits
    return digits + ("e+" if exponent > 0 else "e") + str(exponent)


def _num(q: fmpq):
    return float(float_str(q))


def analysis_dict(an: Analysis) -> dict:
    s = an.scheme
    out = {
        "name": s.name,
        "arity": s.arity,
        "parameters": list(s.params),
        "at": {k: str(v) for k, v in s.point.items()},
        "generic": an.is_generic,
        "support": list(an.support),
        "mask": [exact_str(c) for c in s.mask()],
        "sum_rules": an.sum_rules,
        "a_at_1": exact_str(an.a_at_1),
        "subsymbols": [None if x is None else str(x.to_ratfunc()) for x in subsymbols(s)],
        "subsymbol_sums": [exact_str(x) for x in an.subsymbol_sums],
        "sigma_multiplicity": an.sigma_multiplicity,
        "cyclotomic_multiplicities": {str(d): mu.k for d, mu in an.cyclotomic.items()},
        "tau": exact_str(an.tau),
        "generation_degree": an.generation_degree,
        "reproduction_degree": an.reproduction_degree,
        "symmetry": an.symmetry,
        "interpolatory": an.interpolatory,
        "interpolatory_reason": an.interpolatory_reason,
        "continuity_proved": an.continuity_proved,
        "continuity_witness": (None if an.continuity_witness is None
                               else {"n": an.continuity_witness[0], "L": an.continuity_witness[1]}),
        "max_L": an.max_L,
        "norms": [_norm(f) for f in an.norms],
    }
    if an.lattice is not None and an.lattice.values is not None:
        T = an.lattice.T
        out["phi_lattice"] = {"T": T, "values": {_frac(j, T): exact_str(v) for j, v in
                                                 zip(an.lattice.indices, an.lattice.values)}}
    if an.is_generic:
        out["continuity_proved"] = None
        out["continuity_note"] = ("depends on the parameters: the norms below are exact formulas; "
                                  "use --at to decide at a point, or `subcert region`")
        out["poles"] = [cond_str(s.ring, p) for p in an.poles]
        out["exceptional"] = [
            {"quantity": e.quantity, "generic": e.generic, "changes_to": e.changes_to,
             "where_all_vanish": [cond_str(s.ring, p) for p in e.polynomials],
             "common_factor": None if e.common_factor is None else cond_str(s.ring, e.common_factor)}
            for e in an.exceptional
        ]
    return out


def _frac(j: int, T: int) -> str:
    from fractions import Fraction

    return str(Fraction(j, T))


def _norm(f) -> dict:
    d = {"n": f.n, "L": f.L, "residue_classes": f.modulus}
    if f.is_numeric():
        v = f.value()
        d.update(exact=str(v), float=_num(v), less_than_one=bool(v < 1))
    else:
        d.update(exact=f.to_str(), float=None, denominator=str(f.den),
                 classes=[{"residues": list(c.residues), "numerators": [str(t) for t in c.numerators]}
                          for c in f.classes])
    return d
