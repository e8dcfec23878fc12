"""The intelligent scissors on a photograph: a coin of scikit-image's coins.png (Debian's
python3-skimage ships it; scripts/setup.sh installs it), traced from six seeds, agrees with a
careful threshold segmentation of the same coin."""
import os

import numpy as np
import pytest
from scipy import ndimage

from livecanvas import livecanvas_native as lc

COINS = "/usr/lib/python3/dist-packages/skimage/data/coins.png"


def coins():
    from PIL import Image  # python3-pil, a dependency of python3-skimage
    grey = np.asarray(Image.open(COINS), dtype=np.float32) / 255.0
    return np.ascontiguousarray(grey[::-1])  # row 0 at the bottom, as Blender stores pixels


def threshold_segmentation(grey, centre):
    """The coin around `centre` (x, y): Otsu's threshold of the image, holes filled, the
    connected piece that holds the centre."""
    counts, edges = np.histogram(grey, bins=256, range=(0.0, 1.0))
    levels = (edges[:-1] + edges[1:]) / 2
    best, threshold = -1.0, 0.5
    for k in range(1, 256):
        w0, w1 = counts[:k].sum(), counts[k:].sum()
        if w0 == 0 or w1 == 0:
            continue
        m0 = (counts[:k] * levels[:k]).sum() / w0
        m1 = (counts[k:] * levels[k:]).sum() / w1
        between = w0 * w1 * (m0 - m1) ** 2
        if between > best:
            best, threshold = between, levels[k]
    mask = ndimage.binary_opening(grey > threshold, iterations=1)
    mask = ndimage.binary_fill_holes(mask)
    labels, _ = ndimage.label(mask)
    label = labels[int(centre[1]), int(centre[0])]
    assert label > 0, "the centre is on the coin"
    return labels == label


def rasterise(loop, shape):
    """Pixels whose centres the closed loop (P, 2) encloses (even-odd)."""
    h, w = shape
    ys = np.arange(h) + 0.5
    inside = np.zeros(shape, dtype=bool)
    a, b = loop, np.roll(loop, -1, axis=0)
    xs = np.arange(w) + 0.5
    for row, y in enumerate(ys):
        crossing = (a[:, 1] <= y) != (b[:, 1] <= y)
        if not crossing.any():
            continue
        t = (y - a[crossing, 1]) / (b[crossing, 1] - a[crossing, 1])
        x_at = np.sort(a[crossing, 0] + t * (b[crossing, 0] - a[crossing, 0]))
        inside[row] = (np.searchsorted(x_at, xs) % 2) == 1
    return inside


@pytest.mark.skipif(not os.path.exists(COINS), reason="python3-skimage is not installed (make setup installs it)")
@pytest.mark.parametrize("centre", [(334.0, 259.0), (346.0, 117.0), (152.0, 175.0)])
def test_a_traced_coin_agrees_with_a_threshold_segmentation(centre):
    grey = coins()
    truth = threshold_segmentation(grey, centre)
    ys, xs = np.nonzero(truth)
    cx, cy = xs.mean() + 0.5, ys.mean() + 0.5
    # Six seeds where the segmented coin's edge crosses rays from its centre, as a user would
    # click on the coin's rim.
    seeds = []
    for angle in np.linspace(0.0, 2 * np.pi, 6, endpoint=False) + 0.2:
        r = 0.0
        while truth[int(cy + (r + 1) * np.sin(angle)), int(cx + (r + 1) * np.cos(angle))]:
            r += 1.0
        seeds.append((cx + r * np.cos(angle), cy + r * np.sin(angle)))
    loop = lc.scissors_loop(lc.ScissorsImage(grey), np.array(seeds))
    traced = rasterise(loop, grey.shape)
    overlap = (traced & truth).sum() / (traced | truth).sum()
    area_ratio = traced.sum() / truth.sum()
    assert overlap > 0.94, (overlap, area_ratio)
    assert abs(area_ratio - 1.0) < 0.04, area_ratio
