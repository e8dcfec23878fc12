#!/usr/bin/env bash
# Regenerates docs/images/ui_*.png and quickstart_*.png: Blender's own UI with the add-on, under a virtual X server.
# Needs xvfb (scripts/setup.sh installs it). Usage: make_ui_screenshots.sh BUILD OUT
set -euo pipefail
build=$(realpath "$1"); out=$(realpath -m "$2"); root=$(dirname "$(realpath "$0")")/..
mkdir -p "$out"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export BLENDER_USER_SCRIPTS="$build/blender_scripts" BLENDER_USER_CONFIG="$tmp/config"
blender=${BLENDER:-blender}
"$blender" -b --factory-startup --python-exit-code 1 --python "$root/scripts/ui_screenshot_scene.py" -- "$tmp/ui.blend" >/dev/null
"$blender" -b --python-expr "import addon_utils, bpy; addon_utils.enable('livecanvas', default_set=True); bpy.ops.wm.save_userpref()" >/dev/null
# Opening a file skips the splash screen.
timeout 300 xvfb-run -a -s "-screen 0 1400x1000x24" "$blender" "$tmp/ui.blend" --python "$root/scripts/ui_screenshot_take.py" -- "$out" >/dev/null 2>&1
# The README's Quickstart from the factory startup scene, and the intelligent scissors, as a user
# does them (real clicks with xdotool where a tool needs the mouse).
"$blender" -b --factory-startup --python-expr "import bpy; bpy.ops.wm.save_as_mainfile(filepath='$tmp/start.blend')" >/dev/null
timeout 300 xvfb-run -a -s "-screen 0 1400x1000x24" "$blender" "$tmp/start.blend" --python "$root/scripts/ui_quickstart.py" -- "$out" >/dev/null 2>&1
# Picking a morph's corresponding points on two images, clicked.
timeout 300 xvfb-run -a -s "-screen 0 1400x1000x24" "$blender" "$tmp/start.blend" --python "$root/scripts/ui_morph_points.py" -- "$out" >/dev/null 2>&1
ls "$out"/ui_*.png "$out"/quickstart_*.png
# Screenshots are mostly flat UI colours: 256 of them keep every label legible at a third of the bytes.
/usr/bin/python3 - "$out" <<'PY'
import glob, os, sys
from PIL import Image
for path in glob.glob(os.path.join(sys.argv[1], "quickstart_*.png")) + glob.glob(os.path.join(sys.argv[1], "ui_*.png")):
    Image.open(path).convert("RGB").quantize(256, method=Image.Quantize.MEDIANCUT).save(path, optimize=True)
PY
