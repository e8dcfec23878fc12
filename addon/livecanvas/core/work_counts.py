"""How many times each expensive step that a frame should find already done has run: planning
a PAINTERLY, MOSAIC or CONTOUR layout, reading or hashing a Blender image, sampling a reference
at the particles, building the paper, loading a brush texture, uploading the viewport's texture.

A drag or a scrub should run none of them but the upload (tests count them: blender_tests/
test_interactive.py). Counting costs a dictionary update per step, nothing per pixel.
"""
from collections import Counter

_counts = Counter()


def note(step):
    _counts[step] += 1


def counts():
    """{step: times run} since the last reset."""
    return dict(_counts)


def reset():
    _counts.clear()
