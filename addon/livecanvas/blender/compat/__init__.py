"""Where Blender versions differ: each module hides one difference behind one function."""
