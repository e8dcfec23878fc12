"""F-curve access behind one helper. Blender 4.4 made actions layered and slotted (one action
can animate several data-blocks, each through its slot) and 5.0 removed `Action.fcurves`:
F-curves now live in layers › strips › channel bags, one bag per slot."""

def action_fcurves(action, slot=None):
    """The F-curves of an action: of one slot where a slot is given, else of all of them, on
    Blender 3.x–4.x's flat actions and on 4.4+'s layered ones."""
    if action is None:
        return []
    layers = getattr(action, "layers", ())
    if len(layers) == 0:  # a flat action (before 4.4, or 4.4+ holding legacy data)
        return list(getattr(action, "fcurves", ()))
    curves = []
    for layer in layers:
        for strip in layer.strips:
            if slot is not None:
                bag = strip.channelbag(slot)
                curves.extend(bag.fcurves if bag is not None else ())
            else:
                for bag in strip.channelbags:
                    curves.extend(bag.fcurves)
    return curves

def animated_fcurves(id_data):
    """The F-curves animating one data-block (an object, a shape-key block): its action's,
    through the data-block's own slot where actions have slots."""
    data = getattr(id_data, "animation_data", None)
    if data is None:
        return []
    return action_fcurves(data.action, getattr(data, "action_slot", None))
