"""Certificates: ``writer`` builds and writes them (producer side, FLINT), ``assemble`` makes them of analyses,
regions, Hölder bounds and audit verdicts; ``check`` re-checks them with the Python standard library only and
imports nothing else from subcert. See docs/certificates.md."""
