"""The pure frame pipeline: a FrameSnapshot in, pixels out. No bpy here (see README.md)."""
