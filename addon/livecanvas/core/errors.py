"""The one exception type the add-on shows to users as a clear report message."""


class LiveCanvasError(Exception):
    """A problem with the user's data or settings, worded for the user."""
