"""Frames rendered from saved snapshots by the pure pipeline, without Blender, are the bytes
Blender rendered when it saved them (scripts/make_snapshot_fixtures.py wrote both)."""
import hashlib
import json
import os

import numpy as np
import pytest

from livecanvas.frame import cache, render, snapshot_file
from livecanvas.frame.snapshot import Settings

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "snapshots")
with open(os.path.join(HERE, "expected.json")) as f:
    EXPECTED = json.load(f)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_a_saved_snapshot_renders_the_bytes_blender_rendered(name):
    cache.clear_all()
    pixels = render.render_pixels(snapshot_file.load(os.path.join(HERE, name)))
    assert list(pixels.shape) == EXPECTED[name]["shape"]
    assert pixels[:, :, 3].min() == 1.0, "the paper is opaque"
    assert hashlib.sha256(np.ascontiguousarray(pixels).tobytes()).hexdigest() == EXPECTED[name]["sha256"]


def test_kept_results_do_not_change_a_frame():
    path = os.path.join(HERE, "brush.npz")
    cache.clear_all()
    first = render.render_pixels(snapshot_file.load(path)).copy()
    again = render.render_pixels(snapshot_file.load(path))  # particles, samples, textures kept
    assert np.array_equal(first, again)


def test_another_handle_pose_is_another_frame_and_the_same_pose_the_same_frame():
    snapshot = snapshot_file.load(os.path.join(HERE, "brush.npz"))
    base = render.render_pixels(snapshot).copy()
    moved = snapshot.objects[0].deformation
    moved.affines = moved.affines.copy()
    moved.affines[1, 1, 2] += 0.2  # the tail handle up by 0.2 units
    changed = render.render_pixels(snapshot).copy()
    assert (changed != base).any(axis=2).sum() > 500
    moved.affines[1, 1, 2] -= 0.2
    assert np.array_equal(render.render_pixels(snapshot), base)


def test_a_snapshot_saves_and_loads_unchanged(tmp_path):
    snapshot = snapshot_file.load(os.path.join(HERE, "painterly.npz"))
    path = tmp_path / "again.npz"
    snapshot_file.save(snapshot, str(path))
    again = snapshot_file.load(str(path))
    assert again.objects[0].settings == snapshot.objects[0].settings
    assert again.objects[0].deformation.signature == snapshot.objects[0].deformation.signature
    assert np.array_equal(render.render_pixels(again), render.render_pixels(snapshot))


def test_settings_read_back_as_they_were_saved():
    s = Settings(style="DOTS", color=(1.0, 0.5, 0.0, 1.0), passes=[Settings(count=3)], image=None, passes_none=[])
    again = Settings.from_dict(s.to_dict())
    assert again == s and again.color == (1.0, 0.5, 0.0, 1.0) and again.passes[0].count == 3


def test_a_snapshot_of_another_format_is_refused(tmp_path):
    snapshot = snapshot_file.load(os.path.join(HERE, "mosaic.npz"))
    path = tmp_path / "old.npz"
    snapshot_file.save(snapshot, str(path))
    with np.load(str(path)) as data:
        arrays = dict(data)
    header = json.loads(arrays["header"].tobytes())
    header["format"] = 99
    arrays["header"] = np.frombuffer(json.dumps(header).encode(), np.uint8)
    np.savez(str(path), **arrays)
    with pytest.raises(ValueError, match="format 99"):
        snapshot_file.load(str(path))


def test_painterly_colours_kept_for_a_drag_are_remade_when_their_settings_change():
    path = os.path.join(HERE, "painterly.npz")
    cache.clear_all()
    snapshot = snapshot_file.load(path)
    first = render.render_pixels(snapshot).copy()
    assert np.array_equal(render.render_pixels(snapshot), first)  # the strokes' colours kept
    stroke = snapshot.objects[0].settings.stroke
    opacity = stroke.opacity
    stroke.opacity = 0.5 * opacity
    fainter = render.render_pixels(snapshot).copy()
    assert (fainter != first).any(axis=2).sum() > 1000
    stroke.opacity = opacity
    assert np.array_equal(render.render_pixels(snapshot), first)
    cache.clear_all()
    assert np.array_equal(render.render_pixels(snapshot_file.load(path)), first)  # the same as made afresh


@pytest.mark.parametrize("want_index", [False, True])
def test_a_frame_drawn_into_kept_buffers_holding_garbage_is_the_frame_drawn_fresh(want_index):
    # Kept buffers hold the last frame: the first stamps, dots, lines or strokes drawn clear it
    # as they draw (blank), tiles nothing reaches included; faces and blends clear it first.
    # NaN never equals itself, so any pixel left uncleared fails the comparison.
    from livecanvas.frame.buffers import FrameBuffers

    buffers = FrameBuffers()
    for name in ("brush.npz", "mosaic.npz", "painterly.npz", "brush.npz"):
        snapshot = snapshot_file.load(os.path.join(HERE, name))
        fresh = render.render_layers(snapshot, want_index=want_index)
        for slot in ("strokes", "object"):
            buffers.get(slot, fresh.layers.strokes.shape).fill(np.nan)
        kept = render.render_layers(snapshot, want_index=want_index, buffers=buffers)
        assert kept.layers.strokes is buffers.get("strokes", fresh.layers.strokes.shape)
        assert np.array_equal(kept.layers.strokes, fresh.layers.strokes), name
        if want_index:
            assert np.array_equal(kept.layers.index, fresh.layers.index), name
