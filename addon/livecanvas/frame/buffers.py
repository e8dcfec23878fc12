"""Frame-sized float32 arrays kept from one frame to the next of a render.

Each lives in an anonymous memory map of its own rather than where numpy would put it: kept in
one of Blender's large allocator blocks, it would share an arena with Blender's render result
and slow Blender's own copies, and a map of its own goes back to the OS the moment it is
dropped, whatever the allocator does (docs/benchmarks.md, "kept frames").
"""
import mmap

import numpy as np

_all = []


def mapped_array(shape):
    """A zero-filled float32 array in an anonymous memory map of its own."""
    count = int(np.prod(shape))
    return np.frombuffer(mmap.mmap(-1, max(4, 4 * count)), np.float32, count).reshape(shape)


class FrameBuffers:
    """Named frame-sized arrays, reused while their shape stays. A buffer handed out is
    overwritten by the next frame, so whoever holds these owns the frames' lifetime (one render
    at a time). blender/memory.py gives them back a while after the last render."""

    def __init__(self):
        self._arrays = {}
        _all.append(self)

    def clear(self):
        self._arrays.clear()

    def get(self, slot, shape, zero=False):
        array = self._arrays.get(slot)
        if array is None or array.shape != shape:
            self._arrays.pop(slot, None)  # the old one goes back before the new one is taken
            array = self._arrays[slot] = mapped_array(shape)
        if zero:
            array.fill(0.0)
        return array


def release_all():
    """Drops every kept frame buffer (memory maps: the OS gets them back at once)."""
    for buffers in _all:
        buffers.clear()
