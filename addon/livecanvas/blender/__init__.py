"""Everything that touches bpy (see README.md): the render engine, the snapshot, the live
deformation, properties, operators, panels and the version compatibility modules."""
from . import (engine, fold_overlay, invalidation, live_deform, memory, onion_skin, preferences, properties, render_state,
               saved_version, ui)
from .operators import (bake, draw_region, feature_lines, handles, mesh_from_image, mesh_from_region, pose_keys,
                        morph, morph_points, preflight, region_boolean, scissors, timing, view_transform)
from .operators import references as reference_operators

# Registration order: properties before the operators and panels that use them.
_modules = (preferences, properties, mesh_from_region, draw_region, mesh_from_image, scissors, morph, morph_points, region_boolean, handles, feature_lines,
            timing, pose_keys, bake, reference_operators, view_transform, render_state, invalidation, live_deform, memory, onion_skin, fold_overlay,
            saved_version, preflight, engine, ui)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
