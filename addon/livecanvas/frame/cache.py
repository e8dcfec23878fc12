"""One bounded cache for everything the pipeline keeps between frames (particles, samples,
plans, textures, paper, deformers, images): least recently used entries go first once the
cache holds more than its bytes (or entries), and `clear_all` empties every cache at once.

Keys say what a value was made from (content digests, settings), so a data change makes a new
key rather than a stale hit. What cannot be seen in a key (a file load, an undo, the add-on
being disabled) goes through the one invalidation path: blender/invalidation.py calls
`clear_all`.
"""
from collections import OrderedDict

import numpy as np

_all = []


def size_of(value):
    """Bytes a cached value holds: numpy arrays (views count their base once), and what dicts,
    lists and tuples hold; other objects count as small, unless they say `nbytes`."""
    if isinstance(value, np.ndarray):
        return int(value.nbytes)
    if isinstance(value, dict):
        return sum(size_of(v) for v in value.values()) + 64
    if isinstance(value, (list, tuple)):
        return sum(size_of(v) for v in value) + 64
    nbytes = getattr(value, "nbytes", None)
    if isinstance(nbytes, int):
        return nbytes
    return 64


class BoundedCache:
    """A dict-like cache bounded in bytes (and, where given, in entries)."""

    def __init__(self, name, max_bytes, max_entries=None, size=size_of):
        self.name, self.max_bytes, self.max_entries, self._size = name, int(max_bytes), max_entries, size
        self._entries = OrderedDict()  # key → (value, bytes)
        self.bytes = 0
        _all.append(self)

    def __len__(self):
        return len(self._entries)

    def __contains__(self, key):
        return key in self._entries

    def get(self, key, default=None):
        entry = self._entries.get(key)
        if entry is None:
            return default
        self._entries.move_to_end(key)
        return entry[0]

    def put(self, key, value):
        """Keeps value under key and returns it. Older entries go first to make room; a value
        larger than the whole cache is returned without being kept."""
        self.pop(key)
        nbytes = self._size(value)
        if nbytes > self.max_bytes:
            return value
        while self._entries and (self.bytes + nbytes > self.max_bytes or
                                 (self.max_entries is not None and len(self._entries) >= self.max_entries)):
            _, (_, dropped) = self._entries.popitem(last=False)
            self.bytes -= dropped
        self._entries[key] = (value, nbytes)
        self.bytes += nbytes
        return value

    def values(self):
        return [value for value, _ in self._entries.values()]

    def pop(self, key):
        entry = self._entries.pop(key, None)
        if entry is not None:
            self.bytes -= entry[1]
            return entry[0]
        return None

    def clear(self):
        self._entries.clear()
        self.bytes = 0


def clear_all():
    for cache in _all:
        cache.clear()


def caches():
    """(name, entries, bytes) of every cache, for diagnostics and tests."""
    return [(c.name, len(c), c.bytes) for c in _all]
