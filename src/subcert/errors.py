"""Errors a user sees. Every message names the file, the key and the reason."""

from __future__ import annotations


class SubcertError(Exception):
    """Base class of the errors the CLI reports with exit code 2 and no traceback."""


class InputError(SubcertError):
    """Bad input: a malformed or hostile file, an unknown key, a wrong type, an unparsable expression.

    ``file`` and ``key`` locate the problem (either may be None when not known); ``reason`` says what is wrong.
    """

    def __init__(self, reason: str, *, file: str | None = None, key: str | None = None):
        self.reason = reason
        self.file = file
        self.key = key
        super().__init__(self.message())

    def message(self) -> str:
        where = []
        if self.file:
            where.append(str(self.file))
        if self.key:
            where.append(f"key '{self.key}'")
        return (": ".join(where) + ": " if where else "") + self.reason

    def located(self, *, file: str | None = None, key: str | None = None) -> "InputError":
        """The same error with the file and key filled in where they were unknown."""
        return type(self)(self.reason, file=self.file or file, key=self.key or key)


class OutputError(InputError):
    """A file that cannot be written where the user asked (a missing or read-only folder, a directory in the
    way, a FIFO without a reader). ``file`` is the path; ``key`` the option or key that named it."""


class DomainError(SubcertError):
    """A mathematically undefined request: a pole of the family, a difference scheme that does not exist."""


class ResourceError(SubcertError):
    """A request whose result would exceed the memory or size limits (e.g. an iterated mask at a large L)."""
