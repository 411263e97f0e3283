"""The one error of the placement methods."""

__all__ = ["PlacementError"]


class PlacementError(ValueError):
    """A method cannot place these poles on this system; the message is one line."""
