"""Which frames get an onion-skin ghost, and how strongly each is drawn (Grease Pencil's rules)."""


def ghost_frames(current, mode, before, after, step=1, keys=()):
    """[(frame, is_before, distance)] nearest first on each side. mode: "FRAMES" (every `step`
    frames), "KEYFRAMES" or "SELECTED" (the given key frames, sorted)."""
    if mode == "FRAMES":
        return ([(current - step * d, True, d) for d in range(1, before + 1)] +
                [(current + step * d, False, d) for d in range(1, after + 1)])
    earlier = [k for k in keys if k < current][::-1][:before]
    later = [k for k in keys if k > current][:after]
    return ([(k, True, d + 1) for d, k in enumerate(earlier)] + [(k, False, d + 1) for d, k in enumerate(later)])


def ghost_opacity(opacity, distance, count, fade):
    """The nearest ghost at `opacity`; with fade, each further one less, the last at a share of
    1 / count of it."""
    if not fade or count <= 1:
        return opacity
    return opacity * (1.0 - (distance - 1) / count)
