"""Exceptions with messages a user can act on: each names the file or key and the reason."""

from __future__ import annotations


class CloudsigError(Exception):
    """Base class of every error cloudsig raises on purpose."""


class BadInputError(CloudsigError):
    """An input file (mesh or cloud) cannot be used; the message names it and says why."""

    def __init__(self, source: str, reason: str) -> None:
        self.source = str(source)
        self.reason = reason
        super().__init__(f"{self.source}: {reason}")


class ConfigError(CloudsigError):
    """A configuration value is wrong; the message names the key and what is allowed."""

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        super().__init__(f"config key '{key}': {message}")


class BadObjectsError(CloudsigError):
    """Objects of one batch could not be used (``on_bad_object: fail``); names each and why."""

    def __init__(self, failures: list[tuple[str, str]]) -> None:
        self.failures = list(failures)
        listed = "; ".join(f"{object_id}: {message}" for object_id, message in self.failures)
        super().__init__(f"{len(self.failures)} bad object(s): {listed}")
