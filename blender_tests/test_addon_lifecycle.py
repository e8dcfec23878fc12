import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import addon_utils  # noqa: E402
import bpy  # noqa: E402
import harness  # noqa: E402
import numpy as np  # noqa: E402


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
    cls = next(c for c in bpy.types.RenderEngine.__subclasses__() if getattr(c, "bl_idname", None) == "LIVECANVAS")
    assert cls.bl_label == "LiveCanvas"
    scene = bpy.context.scene
    assert len(scene.livecanvas.paper_color) == 3
    obj = bpy.data.objects.new("M", bpy.data.meshes.new("M"))
    assert obj.livecanvas.is_region is False


def test_extension_zip_installs_through_blender_and_renders_a_frame():
    if bpy.app.version < (4, 2, 0):
        harness.skip("Blender 3.4 has no extensions (4.2+); its legacy zip is tested above")
    folder = harness.tmp_dir()
    out = os.path.join(folder, "frame.exr")
    script = (
        "import bpy, numpy as np\n"
        f"assert bpy.ops.extensions.package_install_files(filepath={os.environ['LIVECANVAS_EXTENSION_ZIP']!r}, "
        "repo='user_default', enable_on_install=True) == {'FINISHED'}\n"
        "print('ENABLED', [m for m in bpy.context.preferences.addons.keys() if 'livecanvas' in m])\n"
        "bpy.ops.wm.read_homefile(use_empty=True)\n"
        "bpy.ops.curve.primitive_bezier_circle_add(radius=1)\n"
        "assert bpy.ops.livecanvas.mesh_from_region() == {'FINISHED'}\n"
        "scene = bpy.context.scene\n"
        "camera = bpy.data.objects.new('Camera', bpy.data.cameras.new('Camera'))\n"
        "camera.data.type, camera.data.ortho_scale, camera.location = 'ORTHO', 4.0, (0, 0, 10)\n"
        "scene.collection.objects.link(camera)\n"
        "scene.camera, scene.render.engine = camera, 'LIVECANVAS'\n"
        "scene.render.resolution_x = scene.render.resolution_y = 100\n"
        "scene.render.resolution_percentage, scene.render.film_transparent = 100, True\n"
        "scene.render.image_settings.file_format = 'OPEN_EXR'\n"
        f"scene.render.filepath = {out!r}\n"
        "bpy.ops.render.render(write_still=True)\n")
    env = dict(os.environ, BLENDER_USER_SCRIPTS=harness.tmp_dir(), BLENDER_USER_CONFIG=harness.tmp_dir(),
               BLENDER_USER_EXTENSIONS=os.path.join(folder, "extensions"))
    proc = subprocess.run(harness.blender_command() + ["-b", "--factory-startup", "--python-exit-code", "1",
                                                       "--python-expr", script], env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "ENABLED ['bl_ext.user_default.livecanvas']" in proc.stdout, proc.stdout[-3000:]
    image = bpy.data.images.load(out)
    px = np.empty(100 * 100 * 4, np.float32)
    image.pixels.foreach_get(px)
    alpha = px.reshape(100, 100, 4)[:, :, 3]
    # A disc of radius 1 in a 4-unit frame covers pi/16 of it.
    assert abs(alpha.mean() - np.pi / 16) < 0.01, alpha.mean()
    # The frame names the release that drew it, read from the manifest (an extension has no bl_info).
    with open(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "VERSION")) as f:
        version = f.read().strip()
    with open(out, "rb") as f:
        header = f.read(4096)
    assert b"LiveCanvas Version\0string\0" + len(version).to_bytes(4, "little") + version.encode() in header, header[:600]


def test_native_module_loads_and_bl_info_and_manifest_agree():
    import tomllib

    import livecanvas
    from livecanvas import native

    with open(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "VERSION")) as f:
        version = f.read().strip()  # the one place the release number is typed
    lc = native.module()
    assert lc.__version__ == version
    assert livecanvas.bl_info["version"] == tuple(int(x) for x in version.split("."))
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


def _addon_copy(rename_native=None):
    """A copy of the built add-on in a fresh user scripts folder, without its native module, or
    with the module renamed to `rename_native` (as a build for another Python would be named)."""
    import livecanvas

    scripts = harness.tmp_dir()
    source = os.path.dirname(livecanvas.__file__)
    target = os.path.join(scripts, "addons", "livecanvas")
    shutil.copytree(source, target, ignore=shutil.ignore_patterns("livecanvas_native*", "__pycache__"))
    if rename_native:
        built = [name for name in os.listdir(source) if name.startswith("livecanvas_native")]
        shutil.copy(os.path.join(source, built[0]), os.path.join(target, rename_native))
    return scripts


_REPORT_SCRIPT = (
    "import bpy, addon_utils\n"
    "addon_utils.enable('livecanvas', default_set=True)\n"
    "try:\n"
    "    bpy.context.scene.render.engine = 'LIVECANVAS'\n"
    "    print('ENGINE: registered')\n"
    "except TypeError:\n"
    "    print('ENGINE: not registered')\n"
    "import livecanvas.native\n"
    "print('PREFERENCES-SAY', livecanvas.native.problem())\n"
    "bpy.ops.curve.primitive_bezier_circle_add(radius=1)\n"
    "try:\n"
    "    bpy.ops.livecanvas.mesh_from_region()\n"
    "except RuntimeError as e:\n"
    "    print('REPORTED:', e)\n")


def test_missing_native_module_is_a_readable_error():
    proc = _fresh_blender(_REPORT_SCRIPT, _addon_copy())
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout + proc.stderr
    assert re.search(r"REPORTED: Error: '\w+Circle': the LiveCanvas native library could not be loaded", out), out[-3000:]
    assert "ENGINE: not registered" in out, "an engine that cannot draw was registered"
    assert "Traceback" not in out, out[-3000:]


def test_native_module_of_another_python_names_both_versions():
    here = "%d.%d" % sys.version_info[:2]
    other = "3.13" if here != "3.13" else "3.11"
    suffix = f"cpython-{other.replace('.', '')}-x86_64-linux-gnu.so"
    proc = _fresh_blender(_REPORT_SCRIPT, _addon_copy(rename_native=f"livecanvas_native.{suffix}"))
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout + proc.stderr
    sentence = (f"the LiveCanvas native library was built for Python {other}, but this Blender runs Python {here}; "
                f"install the LiveCanvas zip built for Python {here}")
    assert f"LiveCanvas: {sentence}; the LiveCanvas render engine is not available" in out, out[-3000:]
    assert f"PREFERENCES-SAY {sentence}" in out, out[-3000:]
    assert "ENGINE: not registered" in out, "an engine that cannot draw was registered"
    assert "REPORTED: Error:" in out and sentence in out.split("REPORTED:", 1)[1], out[-3000:]
    assert "Traceback" not in out, out[-3000:]


harness.run(globals())
