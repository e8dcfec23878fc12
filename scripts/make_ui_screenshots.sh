#!/usr/bin/env bash
# Regenerates docs/images/ui_*.png: Blender's own UI with the add-on, under a virtual X server.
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
ls "$out"/ui_*.png
