"""Claims of papers, their audit, and the verdicts: claims files, one check per claim kind, the audit (one
AuditReport, many views), and the least change to a printed formula in the paper's form (corrections.py)."""

# Importing the package registers every claim kind: checks.py imports kinds/, whose modules register them
# (claims/registry.py).
from . import checks

__all__ = ["checks"]
