"""frame/cache.py: bounded in bytes and entries, least recently used first out, one clear."""
import numpy as np

from livecanvas.frame import cache


def test_the_oldest_unused_entries_go_first_when_the_bytes_run_out():
    c = cache.BoundedCache("test bytes", max_bytes=3000)
    for key in "abc":
        c.put(key, np.zeros(1000, np.uint8))
    assert c.bytes == 3000 and len(c) == 3
    c.get("a")  # a is used again: b is now the oldest
    c.put("d", np.zeros(1000, np.uint8))
    assert "b" not in c and all(k in c for k in "acd") and c.bytes == 3000


def test_a_value_larger_than_the_cache_is_returned_but_not_kept():
    c = cache.BoundedCache("test large", max_bytes=100)
    value = np.zeros(1000, np.uint8)
    assert c.put("big", value) is value and "big" not in c and c.bytes == 0


def test_entries_are_bounded_too_and_sizes_follow_nested_arrays():
    c = cache.BoundedCache("test entries", max_bytes=1 << 20, max_entries=2)
    c.put(1, {"a": np.zeros(10, np.float64), "b": [np.zeros(5, np.float32)]})
    assert c.bytes == 80 + 20 + 2 * 64
    c.put(2, "x")
    c.put(3, "y")
    assert len(c) == 2 and 1 not in c


def test_replacing_an_entry_counts_its_bytes_once():
    c = cache.BoundedCache("test replace", max_bytes=1 << 20)
    c.put("k", np.zeros(100, np.uint8))
    c.put("k", np.zeros(300, np.uint8))
    assert c.bytes == 300 and c.pop("k").nbytes == 300 and c.bytes == 0


def test_clear_all_empties_every_cache():
    a = cache.BoundedCache("test a", max_bytes=1 << 20)
    b = cache.BoundedCache("test b", max_bytes=1 << 20)
    a.put(1, np.zeros(8))
    b.put(2, np.zeros(8))
    cache.clear_all()
    assert len(a) == len(b) == 0 and a.bytes == b.bytes == 0
    assert ("test a", 0, 0) in cache.caches()
