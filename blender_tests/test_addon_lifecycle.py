import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import addon_utils  # noqa: E402
import bpy  # noqa: E402
import harness  # noqa: E402


def engine_selectable():
    """Whether Render Properties offers LiveCanvas (the engine enum only lists registered engines)."""
    scene = bpy.context.scene
    try:
        scene.render.engine = "LIVECANVAS"
    except TypeError:
        return False
    scene.render.engine = "BLENDER_WORKBENCH"
    return True


def test_enable_disable_enable_in_one_process():
    assert engine_selectable()
    assert hasattr(bpy.ops.livecanvas, "mesh_from_region")
    addon_utils.disable("livecanvas", default_set=True)
    assert not engine_selectable()
    assert not hasattr(bpy.types.Object, "livecanvas")
    addon_utils.enable("livecanvas", default_set=True, handle_error=harness._raise)
    assert engine_selectable()
    assert hasattr(bpy.types.Object, "livecanvas")


def test_engine_is_labelled_and_settings_live_on_id_data():
    cls = next(c for c in bpy.types.RenderEngine.__subclasses__() if c.bl_idname == "LIVECANVAS")
    assert cls.bl_label == "LiveCanvas"
    scene = bpy.context.scene
    assert len(scene.livecanvas.paper_color) == 3
    obj = bpy.data.objects.new("M", bpy.data.meshes.new("M"))
    assert obj.livecanvas.is_region is False


def test_native_module_loads_and_bl_info_and_manifest_agree():
    import tomllib

    import livecanvas
    from livecanvas import engine

    lc = engine.native()
    assert lc.__version__ == "0.1.0"
    path = os.path.join(os.path.dirname(livecanvas.__file__), "blender_manifest.toml")
    with open(path, "rb") as f:
        manifest = tomllib.load(f)
    assert manifest["id"] == "livecanvas" and manifest["type"] == "add-on"
    assert tuple(int(x) for x in manifest["version"].split(".")) == livecanvas.bl_info["version"]
    assert livecanvas.bl_info["blender"] == (3, 4, 0)


harness.run(globals())
