"""Pure-Python half of the add-on: never imports bpy, so it runs and is tested with plain pytest.

The bpy side reads Blender data with foreach_get into numpy arrays and hands them to these
functions; they return numpy arrays that go back with foreach_set.
"""
