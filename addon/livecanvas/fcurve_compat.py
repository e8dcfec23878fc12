"""F-curve access behind one helper: Blender 5.0 moved an Action's F-curves into layers,
strips and channel bags, and removed `Action.fcurves`."""


def action_fcurves(action):
    """Every F-curve of an action, on Blender 3.x–4.x and on 5.x's layered actions."""
    if action is None:
        return []
    if hasattr(action, "layers") and len(getattr(action, "layers", ())) > 0:
        curves = []
        for layer in action.layers:
            for strip in layer.strips:
                for bag in getattr(strip, "channelbags", ()):
                    curves.extend(bag.fcurves)
        return curves
    return list(getattr(action, "fcurves", ()))


def object_fcurves(obj):
    data = obj.animation_data
    return action_fcurves(data.action if data else None)
