"""Error classes, one per area, so callers can catch what they can handle."""

from __future__ import annotations


class MotoabsError(Exception):
    """Base class of every error the package raises on purpose."""


class ConfigError(MotoabsError, ValueError):
    """A configuration value or scenario choice is missing, mistyped or out of range.

    The message is one line that names the field and what is accepted.
    """


class BagError(MotoabsError):
    """A bag cannot be written or read as a rosbag2 MCAP bag."""


class IdentifyError(MotoabsError, ValueError):
    """Points or a tyre cannot be identified from the input given (no sensor topics, too few
    points, a malformed CSV). Bad input: the CLI exits 2 and writes nothing."""
