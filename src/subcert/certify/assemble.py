"""Assembly of certificates: the results subcert computes, turned into re-checkable certificates.

Each function here decides nothing: it takes one computed result (an
:class:`~subcert.analysis.analyze.Analysis`, a :class:`~subcert.analysis.regularity.HolderResult`, a
:class:`~subcert.analysis.region1d.Region1D`, or a verdict of ``subcert audit`` with the steps its check built)
and returns a certificate (``writer.certificate(...)``) whose ``subject.statement`` says what the result says and
whose steps are exactly the data that re-check it -- or a falsy :class:`NoCertificate` with a short reason when
that result has no checkable form yet. The steps are built by ``writer``'s builders, which
recompute every statement with FLINT and refuse false ones; so it never returns a certificate that the
independent checker (``check.py``) rejects (the test suite re-checks every one).

Guarantees (what a produced certificate proves, once ``check.py`` accepts it):
- ``analysis_certificate``: the exact multiplicity of σ_m (numeric: divides / not_divides; family: identical
  divisibility and non-divisibility at one rational point, hence generically), a(1), the sum rules, τ, the
  values a^(j)(1) of the reproduction conditions, and (numeric schemes) every norm ‖(1/m S_n)^L‖∞ the analysis
  computed whose check is cheap, each compared with 1.
- ``regularity_certificate``: the bounds on ρ (hence on α = k − 1 − log_m ρ) that the engine's certificate
  states, where check.py has a step for them (real spectral brackets, invariant polytopes, norms of products).
- ``region_certificate``: the norm criterion on every bounded interval of an exact one-parameter region whose
  ends are of degree <= 2 (the criterion *holds* there; maximality of the region is not certified).
- ``claim_certificate`` / ``audit_certificates``: the audit verdicts, with the steps their check built (every kind
  of claims/kinds/: the verdict's ``proof``, whose guarantees those modules state).
- undetermined verdicts (``claim_certificate``): what the check tried, as steps that hold and decide nothing (the
  kinds of PARTIAL_KINDS, their modules say which), or no steps where nothing with a step form was computed (the
  statement says so). check.py accepts such a certificate only as undetermined, and only when its steps
  discharge neither the confirmed nor the refuted obligation of the claim.
"""

from __future__ import annotations

import copy
import os
from dataclasses import dataclass
from fractions import Fraction
from typing import Iterable

from flint import fmpq_poly

from ..claims.kinds.common import CHECK_BUDGET_OPS  # noqa: F401 - public here too (__all__)
from ..claims.kinds.common import F as _F
from ..claims.kinds.common import norm_ops as _norm_ops
from ..claims.kinds.common import numeric_mask as _numeric_mask
from ..claims.kinds.common import rel as _rel
from ..claims.kinds.holder import holder_steps
from . import check as C
from . import writer as W
from .kernel import MAX_BYTES

__all__ = [
    "NoCertificate",
    "analysis_certificate",
    "regularity_certificate",
    "region_certificate",
    "claim_certificate",
    "audit_certificates",
    "repo_root",
    "CHECK_BUDGET_OPS",
]

# undetermined verdicts: the checks of these kinds certify what was tried (steps that hold and decide nothing)
PARTIAL_KINDS = ("norm_classes", "smoothness", "regularity", "holder_order", "interpolatory", "region",
                 "example_interval", "value")
# undetermined verdicts of these kinds, where no step was produced, get a certificate without steps: the checker's
# obligations of these kinds rest on steps (or, reproduction_rule, on the witness schemes it reads itself), so it
# finds neither verdict discharged and reads the certificate as undetermined
STEPLESS_KINDS = ("smoothness", "regularity", "holder_order", "interpolatory", "region",
                  "example_interval", "prescribed_values", "boundary", "reproduction_rule", "max_reproduction",
                  "no_solution", "point_in_regions")

@dataclass(frozen=True)
class NoCertificate:
    """No certificate for this result: ``reason`` says why. Falsy, so ``if cert:`` tests for a certificate."""

    reason: str

    def __bool__(self) -> bool:
        return False

    def __str__(self) -> str:
        return self.reason


# ---- provenance --------------------------------------------------------------------------------------------

def repo_root(path: str) -> str:
    """The nearest ancestor folder of ``path`` holding pyproject.toml or .git (else the file's folder): input
    paths are recorded relative to it, so certificates are byte-identical wherever the repository is cloned."""
    start = os.path.dirname(os.path.abspath(path))
    d = start
    while True:
        if os.path.exists(os.path.join(d, "pyproject.toml")) or os.path.exists(os.path.join(d, ".git")):
            return d
        parent = os.path.dirname(d)
        if parent == d:
            return start
        d = parent


def _inputs(paths: Iterable[str | None]) -> list[dict]:
    seen: list[str] = []
    for p in paths:
        if p and os.path.isfile(p):
            p = os.path.normpath(os.path.abspath(p))
            if p not in seen:
                seen.append(p)
    if not seen:
        return []
    return W.inputs(seen, repo_root(seen[0]))


# ---- small exact helpers -----------------------------------------------------------------------------------

def _fmt(x) -> str:
    return str(_F(x)) if not hasattr(x, "num") else str(x)


# ---- 1. `subcert analyze` ----------------------------------------------------------------------------------

def analysis_certificate(scheme, analysis, path: str | None = None) -> dict | NoCertificate:
    """The certificate of ``analyze(scheme)`` (subject kind "analysis", verdict "holds").

    Numeric scheme: divides σ_m^k and not_divides σ_m^(k+1) (k = analysis.sigma_multiplicity), a(1), the sum
    rules, τ and a^(j)(1) for the reproduction conditions (value steps with the scheme's shift), and each norm
    ‖(1/m S_n)^L‖∞ of ``analysis.norms`` with relation "<" 1 or ">=" 1, except those whose check would cost the
    checker more than about a second (:data:`CHECK_BUDGET_OPS`; the statement lists them).
    Family: family_divides σ_m^k, not_divides σ_m^(k+1) at one rational point (so not identically), and the
    family values a(1), τ, the sum rules and a^(j)(1) as identities; norms of families are not certified.
    ``path`` is the scheme file (recorded with its SHA-256; default ``scheme.path``)."""
    path = path or getattr(scheme, "path", None)
    m, k = scheme.arity, analysis.sigma_multiplicity
    name = scheme.name or "the scheme"
    steps: list[dict] = []
    said: list[str] = []
    if not scheme.is_parametric:
        mask, shift = _numeric_mask(scheme)
        if k >= 1:
            steps.append(W.divides_step(mask, m, k))
        steps.append(W.not_divides_step(mask, m, k + 1))
        said.append(f"sigma_{m}^{k} || a(z) exactly (generation degree {k - 1})")
        a1 = analysis.a_at_1.constant_value()
        steps.append(W.value_step("mask_at_one", mask, m, shift=shift, value=a1))
        sums = [c.constant_value() for c in analysis.subsymbol_sums]
        steps.append(W.value_step("sum_rule", mask, m, shift=shift, value=sums))
        tau = analysis.tau.constant_value()
        steps.append(W.value_step("tau", mask, m, shift=shift, value=tau))
        said.append(f"a(1) = {_fmt(a1)}, sub-symbol sums [{', '.join(_fmt(c) for c in sums)}] (sum rules "
                    f"{'hold' if analysis.sum_rules else 'fail'}), tau = {_fmt(tau)}")
        ders = []
        for j, lhs, _rhs in analysis.reproduction_conditions:
            v = lhs.constant_value() * m
            steps.append(W.value_step("derivative_at_one", mask, m, k=j, shift=shift, value=v))
            ders.append(f"a^({j})(1) = {_fmt(v)}")
        if ders:
            said.append("; ".join(ders) + f" (with the multiplicity: reproduction degree "
                        f"{analysis.reproduction_degree}, Conti-Hormann)")
        norms, skipped = [], []
        for f in analysis.norms:
            if _norm_ops(len(mask), m, f.n, f.L) > CHECK_BUDGET_OPS:
                skipped.append(f"(n, L) = ({f.n}, {f.L})")
                continue
            v = f.value()
            steps.append(W.norm_step(mask, m, f.n, f.L, _rel(v), 1))
            norms.append(f"||(1/{m} S_{f.n})^{f.L}||_inf = {_fmt(v)} {_rel(v)} 1")
        if norms:
            said.append("; ".join(norms))
        if analysis.continuity_witness:
            n_, L_ = analysis.continuity_witness
            said.append(f"so C^{n_ - 1} by Dyn's criterion (n = {n_}, L = {L_})")
        if skipped:
            said.append("not certified (the check would take the checker over ~1 s): the norms at "
                        + ", ".join(skipped))
    else:
        fam, shift = W.family_from_laurent(scheme.symbol)
        if k >= 1:
            steps.append(W.family_divides_step(fam, m, k))
        pt = _non_dividing_point(fam, m, k + 1)
        if pt is not None:
            steps.append({**W.not_divides_step(fam, m, k + 1, point=pt),
                          "note": f"sigma_{m}^{k + 1} does not divide a(z) at this point, so not identically"})
            said.append(f"sigma_{m}^{k} divides a(z) identically and sigma_{m}^{k + 1} does not (generation degree "
                        f"{k - 1}, generically)")
        else:
            said.append(f"sigma_{m}^{k} divides a(z) identically")
        steps.append(W.family_value_step("mask_at_one", fam, m, analysis.a_at_1, shift=shift))
        for r, c in enumerate(analysis.subsymbol_sums):
            steps.append(W.family_value_step("sum_rule", fam, m, c, residue=r, shift=shift))
        steps.append(W.family_value_step("tau", fam, m, analysis.tau, shift=shift))
        said.append(f"identically in {', '.join(scheme.params)}: a(1) = {analysis.a_at_1}, the sub-symbol sums "
                    f"(sum rules {'hold' if analysis.sum_rules else 'fail'}), tau = {analysis.tau}")
        ders = []
        for j, lhs, _rhs in analysis.reproduction_conditions:
            v = lhs * m
            steps.append(W.family_value_step("derivative_at_one", fam, m, v, k=j, shift=shift))
            ders.append(f"a^({j})(1) = {v}")
        if ders:
            said.append("; ".join(ders) + f" (reproduction degree {analysis.reproduction_degree} generically)")
        said.append("norms of the family are not certified")
    statement = f"{name} ({m}-ary): " + "; ".join(said)
    return _sized(W.certificate(W.subject("analysis", name, statement, "holds"), _inputs([path]), steps))


def _non_dividing_point(fam: W.Family, m: int, n: int) -> dict | None:
    """A small rational point where the family is defined and σ_m^n does not divide its mask."""
    vals = [Fraction(1, 3), Fraction(-2, 7), Fraction(5, 11), Fraction(3, 2), Fraction(-7, 5), Fraction(2, 13)]
    for i in range(len(vals)):
        pt = {v: vals[(i + j) % len(vals)] + j for j, v in enumerate(fam.vars)}
        try:
            a = fam.at(pt)
        except ValueError:
            continue
        p = fmpq_poly(a)
        if p != 0 and divmod(p, fmpq_poly([1] * m) ** n)[1] != 0:
            return pt
    return None


# ---- 2. Hölder regularity ------------------------------------------------------------------------------------

def regularity_certificate(scheme, result, path: str | None = None) -> dict | NoCertificate:
    """The certificate of ``holder_exponent(scheme)`` (subject kind "regularity", verdict "holds").

    Conventions are the engine's (regularity.py): the mask from its first nonzero coefficient, d = m^(k−1)
    a/σ_m^k, N = max(1, ceil(s/(m − 1))), (T_e)_ij = d_(m i − j + e): so the steps use size N and offset 0, and the
    producer checks that the writer's matrices equal the engine's. Lower bound of ρ (→ α ≤ upper):
    spectral_lower for a "real" bracket (a bracket [λ, λ] on a rational eigenvalue is widened to a one-sided one);
    the engine's "complex" (second compound) and "arb" lower bounds have no checker step: omitted, and the
    statement says that only the lower bound of α is certified. Upper bound of ρ (→ α ≥ lower): polytope_upper
    from the engine's vertices and (dense) combinations, or norms_upper (max row sums of all products of one
    length; if the engine's ρ bound came from column sums and does not hold for rows, a ρ bound and α bound are
    recomputed from the row sums and the statement gives those). Non-convergent schemes: not_divides σ_m or the
    value a(1) ≠ m."""
    path = path or getattr(scheme, "path", None)
    name = getattr(scheme, "name", None) or result.label or "the scheme"
    point = getattr(scheme, "point", None) or {}
    if point:  # the checker reads the point from the id: "NAME at p=v, q=v" (exact values)
        name = f"{name} at " + ", ".join(f"{k}={W.num(_F(v))}" for k, v in sorted(point.items()))
    cert = result.certificate
    m, k = cert["m"], cert["k"]
    mask = [_F(c) for c in cert["mask"]]
    if not result.convergent:
        if k == 0:
            step = W.not_divides_step(mask, m, 1)
            why = f"sigma_{m} does not divide a(z): no sum rules"
        else:
            step = W.value_step("mask_at_one", mask, m, value=sum(mask))
            why = f"a(1) = {sum(mask)} != {m}"
        return W.certificate(W.subject("regularity", name, f"{name}: {why}, so the scheme does not converge "
                                       "(no Hölder exponent)", "holds"), _inputs([path]), [step])
    hs = holder_steps(result)
    if not hs.steps:
        return NoCertificate("neither bound of the engine's certificate has a checker step")
    statement = f"{name} ({m}-ary, sigma_{m}^{k} || a): " + hs.summary()
    return _sized(W.certificate(W.subject("regularity", name, statement, "holds"), _inputs([path]), hs.steps))


# ---- 3. one-parameter regions ------------------------------------------------------------------------------

def region_certificate(scheme, region, path: str | None = None, n: int | None = None,
                       L: int | None = None) -> dict | NoCertificate:
    """The certificate of ``region_1d(scheme, n, L, window)`` (subject kind "region", verdict "holds"): one
    criterion_on_interval step per bounded interval of the exact region, i.e. ‖(1/m S_(n+1))^L‖∞ < 1 (so C^n)
    on each open interval. ``n`` is the smoothness as passed to region_1d (region.n = n + 1 is the difference
    order; passing the difference order itself is accepted too). Intervals unbounded on a side, or with an end of
    degree > 2 (not of the form u + v·sqrt(r)), are skipped and listed in the statement."""
    path = path or getattr(scheme, "path", None)
    if L is not None and L != region.L:
        raise ValueError(f"the region is for L = {region.L}, not {L}")
    if n is not None and region.n not in (n, n + 1):
        raise ValueError(f"the region is for S_{region.n} (C^{region.n - 1}), not C^{n}")
    m = scheme.arity
    fam, _ = W.family_from_laurent(scheme.symbol)
    if len(fam.vars) != 1:
        return NoCertificate("a one-parameter region needs a family with one parameter")
    p = fam.vars[0]
    steps, done, skipped = [], [], []
    for iv in region.intervals:
        shown = f"({_end(iv.lower, '-oo')}, {_end(iv.upper, 'oo')})"
        if iv.lower is None or iv.upper is None:
            skipped.append(f"{shown}: unbounded")
            continue
        if iv.lower.degree > 2 or iv.upper.degree > 2:
            skipped.append(f"{shown}: an end of degree > 2 cannot be written as u + v*sqrt(r)")
            continue
        try:
            steps.append(W.criterion_interval_step(fam, m, region.n, region.L, iv.lower, iv.upper))
        except W.CriterionFails as exc:  # not expected for an exact region; never write a failing step
            skipped.append(f"{shown}: no proof found ({exc})")
            continue
        done.append(shown)
    name = scheme.name or "the family"
    if not steps:
        return NoCertificate("no bounded interval with ends of degree <= 2 to certify"
                             + (f" ({'; '.join(skipped)})" if skipped else ""))
    statement = (f"{name}: ||(1/{m} S_{region.n})^{region.L}||_inf < 1, so C^{region.n - 1} by Dyn's criterion, "
                 f"for every {p} in " + " and in ".join(done))
    if skipped:
        statement += "; not certified: " + "; ".join(skipped)
    return _sized(W.certificate(W.subject("region", f"{name}-C{region.n - 1}-L{region.L}", statement, "holds"),
                                _inputs([path]), steps))


def _end(e, inf: str) -> str:
    if e is None:
        return inf
    try:
        return e.closed_form()
    except Exception:  # noqa: BLE001 - only a label
        return str(e)


# ---- 4. audit verdicts ---------------------------------------------------------------------------------------

def audit_certificates(report, claims_path: str) -> dict[str, dict | NoCertificate]:
    """{claim id: certificate or NoCertificate(reason)} for every verdict of an audit report (in order)."""
    return {r.claim.id: claim_certificate(r, report, claims_path) for r in report.results}


def claim_certificate(result, report, claims_path: str) -> dict | NoCertificate:
    """The certificate of one audit verdict (subject kind "audit-claim", id = the claim id, statement = the
    printed statement and the verdict's correction, verdict = the audit's), or NoCertificate(reason).

    ``result`` is a ClaimResult of ``report`` (an AuditReport, whose ``schemes`` name the scheme files);
    ``claims_path`` the claims file, recorded with the scheme files the claim uses. The steps
    are the ones the verdict carries (``verdict.proof``, built by the check of its kind in claims/kinds/ from the
    objects that decided it). An undetermined verdict of a PARTIAL_KINDS kind certifies what was tried; of a
    STEPLESS_KINDS kind without steps produced, it is a certificate without steps whose statement says why; of
    another kind (the checker computes those itself) it has none."""
    claim, verdict = result.claim, result.verdict
    undetermined = verdict.verdict == "undetermined"
    if undetermined and claim.kind not in PARTIAL_KINDS + STEPLESS_KINDS:
        return NoCertificate("the verdict is undetermined, and the checker decides this kind itself from the claims "
                             "and scheme files (a certificate could not print undetermined)")
    proof = verdict.proof
    if undetermined and claim.kind not in PARTIAL_KINDS:
        why = "nothing with a step form was computed"
    elif proof is None:  # a verdict the audit made of an exception the check raised
        why = "the check built no certificate steps for this verdict"
    else:
        why = proof.reason
    if why is None:  # the certificate never shares a step dict with the verdict
        steps, used, scope = copy.deepcopy(list(proof.steps)), proof.schemes, proof.scope
    elif undetermined and claim.kind in STEPLESS_KINDS:
        steps, used, scope = [], _named_schemes(claim), f"undetermined: {verdict.reason}; no steps: {why}"
    else:
        return NoCertificate(why)
    statement = claim.statement
    if verdict.correction:
        statement += f" -- correction: {verdict.correction}"
    if scope is not None:  # what the steps certify
        statement += f" [{scope}]"
    folder = os.path.dirname(os.path.abspath(claims_path))
    files = [claims_path] + [os.path.join(folder, report.schemes[sid]) for sid in used if sid in report.schemes]
    try:  # steps that do not support the verdict are a defect of the kind's check: reported, not fatal
        cert = W.certificate(W.subject("audit-claim", claim.id, statement, verdict.verdict, claims=claims_path),
                             _inputs(files), steps)
    except ValueError as exc:
        return NoCertificate(f"the steps do not support the verdict ({exc})")
    return _sized(cert)


def _sized(cert: dict) -> dict | NoCertificate:
    """The certificate, or NoCertificate when the checker would refuse it as malformed, for one of its resource
    limits above all (its size, MAX_BYTES, or a limit of a step, read by the checker itself on the steps as
    stated): not written at all, and why."""
    text = W.dumps(cert)
    if len(text.encode()) > MAX_BYTES:
        return NoCertificate(f"the certificate would be {len(text.encode()):,} bytes, above the checker's limit "
                             f"MAX_BYTES = {MAX_BYTES:,}")
    try:  # a limit exceeded, or (a defect of the kind's steps) a field the checker refuses
        C.verify(C.parse(text), None)
    except C.Malformed as exc:
        return NoCertificate(f"the checker would refuse it: {exc}")
    return cert


def _named_schemes(claim) -> list:
    """The scheme ids a claim names (its scheme, the `against` and `witnesses` schemes): a certificate's inputs."""
    f = claim.fields
    return [x for x in [claim.scheme, f.get("against"), *f.get("witnesses", [])] if isinstance(x, str)]
