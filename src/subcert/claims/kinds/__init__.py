"""The claim kinds: each check returns the verdict *and* its certificate steps, computed together.

One module per claim kind, or per small group of closely related kinds (the structural quantities of a
``value`` claim). Each check decides its claim with exact arithmetic and, from the very objects it has just
computed, builds the steps of :mod:`subcert.certify.writer` that re-prove the verdict, carried by the verdict
as a :class:`~subcert.claims.model.Proof` (the way a DRAT-emitting solver writes its proof while it searches):
a certificate cannot disagree with the verdict it certifies, because nothing recomputes the case split
afterwards. The builders refuse a false statement (ValueError), so a step is never written that the
trusted checker (certify/check.py) would reject. Importing this package imports the modules of the registered
kinds, which registers them (claims/registry.py); claims.checks imports it.

Floats appear only to propose candidate witness points; a witness is accepted only after the printed
condition is decided rigorously at the rational point and the criterion is evaluated exactly there.
"""

from . import (boundary, derivatives, design_families, divides, effective_parameters, example_interval,
               holder_order, interpolatory, lemma24_lhs, max_reproduction, no_solution, norm_classes,
               point_in_regions, prescribed_values, region, regularity, reproduction_rule, rules, smoothness, value)

__all__ = ["boundary", "derivatives", "design_families", "divides", "effective_parameters", "example_interval",
           "holder_order", "interpolatory", "lemma24_lhs", "max_reproduction", "no_solution", "norm_classes",
           "point_in_regions", "prescribed_values", "region", "regularity", "reproduction_rule", "rules",
           "smoothness", "value"]
