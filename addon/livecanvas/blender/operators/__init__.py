"""Operators: the scripting API (see docs/scripting.md). Each has undo, progress for long work,
and reports problems in words instead of tracebacks."""
