"""Certificates: ``writer`` builds and writes them (producer side, FLINT); ``check`` re-checks them with the
Python standard library only and imports nothing else from subcert. See docs/certificates.md."""
