import os
import shutil
import subprocess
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


def _fresh_blender(script, scripts_dir):
    """Runs `script` in a new Blender whose user scripts and config are empty temp folders."""
    env = dict(os.environ, BLENDER_USER_SCRIPTS=scripts_dir, BLENDER_USER_CONFIG=harness.tmp_dir())
    return subprocess.run(harness.blender_command() + ["-b", "--factory-startup", "--python-exit-code", "1",
                           "--python-expr", script], env=env, capture_output=True, text=True)


def test_installable_zip_installs_enables_and_meshes():
    zip_path = os.environ["LIVECANVAS_ZIP"]
    script = (
        "import bpy, addon_utils\n"
        f"bpy.ops.preferences.addon_install(filepath={zip_path!r})\n"
        "addon_utils.enable('livecanvas', default_set=True, handle_error=lambda e: (_ for _ in ()).throw(e))\n"
        "bpy.ops.curve.primitive_bezier_circle_add(radius=1)\n"
        "assert bpy.ops.livecanvas.mesh_from_region() == {'FINISHED'}\n"
        "print('ZIP-OK', len(bpy.context.active_object.data.vertices))\n")
    proc = _fresh_blender(script, harness.tmp_dir())
    assert proc.returncode == 0 and "ZIP-OK" in proc.stdout, proc.stdout[-3000:] + proc.stderr[-3000:]


def test_missing_native_module_is_a_readable_error():
    import livecanvas

    scripts = harness.tmp_dir()
    target = os.path.join(scripts, "addons", "livecanvas")
    shutil.copytree(os.path.dirname(livecanvas.__file__), target,
                    ignore=shutil.ignore_patterns("livecanvas_native*", "__pycache__"))
    script = (
        "import bpy, addon_utils\n"
        "addon_utils.enable('livecanvas', default_set=True)\n"
        "bpy.ops.curve.primitive_bezier_circle_add(radius=1)\n"
        "try:\n"
        "    bpy.ops.livecanvas.mesh_from_region()\n"
        "except RuntimeError as e:\n"
        "    print('REPORTED:', e)\n")
    proc = _fresh_blender(script, scripts)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "REPORTED: Error: 'BezierCircle': the LiveCanvas native library could not be loaded" in proc.stdout, proc.stdout[-3000:]


harness.run(globals())
