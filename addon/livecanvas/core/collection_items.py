"""What the remove operators share (pure Python, no bpy): which item of a collection an
`index` property names, and which item is active once it is gone."""


def index_to_remove(operator, collection, default, what):
    """The item `operator.index` names (-1: `default`, the active or last one), or None after
    reporting an ERROR that names the missing `what` (e.g. "no handle 7")."""
    index = default if operator.index < 0 else operator.index
    if not 0 <= index < len(collection):
        operator.report({"ERROR"}, f"no {what} {index}")
        return None
    return index


def active_after_removal(active, removed, remaining):
    """The active index once item `removed` is gone: the item that was active stays active
    (moved down by one when an earlier item went), the one before a removed active item
    takes over, and it stays within the `remaining` items."""
    if removed < active or (removed == active and active > 0):
        active -= 1
    return max(0, min(active, remaining - 1))
