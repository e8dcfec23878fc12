"""Several `blender -b shot.blend -a` processes on one shot, as a render farm without a manager
runs them: they share one output folder through Blender's Placeholders and No Overwrite
settings, so each frame is claimed by the first process to reach it."""
import os
import re
import signal
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import harness  # noqa: E402
from harness import circle_curve, make_active, ortho_camera  # noqa: E402

FRAMES = 12
SAVED = re.compile(r"Saved: '([^']+)'")


def _save_shot(directory):
    """A 12-frame BRUSH shot at 320 x 240, PNG without the metadata that changes between runs
    (date and render time), saved as directory/shot.blend."""
    ortho_camera(4.0, size=(320, 240))
    scene = bpy.context.scene
    src = circle_curve("Ball_src", 0.8, splines=[(0, 0, 0.8, 64)])
    make_active(src)
    assert bpy.ops.livecanvas.mesh_from_region(density=60) == {"FINISHED"}
    ball = bpy.context.active_object
    ball.name = "Ball"
    src.hide_render = True
    ball.livecanvas.style = "BRUSH"
    ball.livecanvas.particle_passes.clear()
    assert bpy.ops.livecanvas.particle_pass_add(count=20000, seed=5) == {"FINISHED"}
    for frame, x in ((1, -1.0), (FRAMES, 1.0)):
        ball.location.x = x
        ball.keyframe_insert("location", index=0, frame=frame)
    scene.frame_start, scene.frame_end = 1, FRAMES
    render = scene.render
    render.image_settings.file_format = "PNG"
    render.use_stamp_date = False
    render.use_stamp_render_time = False
    render.use_placeholder = True
    render.use_overwrite = False
    path = os.path.join(directory, "shot.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    return path


# Prints a line as each frame starts drawing, after Blender has made its placeholder.
ANNOUNCE = ("import bpy; bpy.app.handlers.render_pre.append("
            "lambda scene, *rest: print('DRAWING', scene.frame_current, flush=True))")


# Holds a process until `count` processes have reached it (a file each in `folder`), as a
# farm's workers are all running when a shot is given to them. Without it, one process that
# loads faster than the others can draw the whole 12-frame shot before they start (seen in a
# fresh-clone make test: frames saved by each process [0, 0, 12]).
BARRIER = """import os, time
folder, count = {folder!r}, {count}
open(os.path.join(folder, str(os.getpid())), "w").close()
waited = time.monotonic()
while len(os.listdir(folder)) < count and time.monotonic() - waited < 120:
    time.sleep(0.005)
"""


def _start(blend, output, announce=False, barrier=None):
    python = ["--python-expr", ANNOUNCE] if announce else []
    if barrier is not None:
        os.makedirs(barrier[0], exist_ok=True)
        python += ["--python-expr", BARRIER.format(folder=barrier[0], count=barrier[1])]
    return subprocess.Popen(harness.blender_command() + ["-b", blend] + python + ["-o", output, "-a"],
                            env=harness.farm_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def _frames(folder):
    return {name: open(os.path.join(folder, name), "rb").read() for name in sorted(os.listdir(folder))}


def _single_run(directory, blend):
    reference = os.path.join(directory, "single")
    proc = subprocess.run(harness.blender_command() + ["-b", blend, "-o", os.path.join(reference, "f_####"), "-a"],
                          env=harness.farm_env(), capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:]
    frames = _frames(reference)
    assert sorted(frames) == [f"f_{n:04d}.png" for n in range(1, FRAMES + 1)], sorted(frames)
    assert len(set(frames.values())) == FRAMES, "the ball does not move"
    return frames


def test_three_processes_on_one_folder_render_every_frame_with_the_bytes_of_one_process():
    directory = harness.tmp_dir()
    blend = _save_shot(directory)
    single = _single_run(directory, blend)
    shared = os.path.join(directory, "shared")
    barrier = (os.path.join(directory, "started"), 3)
    procs = [_start(blend, os.path.join(shared, "f_####"), barrier=barrier) for _ in range(3)]
    logs = [proc.communicate()[0] for proc in procs]
    assert [proc.returncode for proc in procs] == [0, 0, 0], [log[-2000:] for log in logs]
    saved = [os.path.basename(path) for log in logs for path in SAVED.findall(log)]
    by_process = [len(SAVED.findall(log)) for log in logs]
    twice = sorted(name for name in set(saved) if saved.count(name) > 1)
    print(f"  frames saved by each process: {by_process}; drawn by two processes: {twice or 'none'}")
    # Blender claims a frame by checking for its file and then creating it, two steps apart by
    # microseconds, and identical processes run in lockstep: now and then two reach one frame
    # inside that window and both draw it (seen once in CI, frame 4). That costs time,
    # not a frame: both write the same bytes, which the comparison below proves.
    assert sorted(set(saved)) == sorted(single), f"every frame must be saved: {sorted(saved)}"
    assert sum(1 for n in by_process if n) >= 2, f"the processes did not share the shot: {by_process}"
    assert _frames(shared) == single, "a frame differs from the single-process render"


def test_a_process_killed_mid_frame_leaves_only_its_placeholder_and_a_rerun_completes_the_shot():
    directory = harness.tmp_dir()
    blend = _save_shot(directory)
    single = _single_run(directory, blend)
    shared = os.path.join(directory, "shared")
    output = os.path.join(shared, "f_####")
    victim = _start(blend, output, announce=True)
    started = 0
    for line in victim.stdout:  # killed while drawing its third frame
        started += line.startswith("DRAWING ")
        if started == 3:
            victim.send_signal(signal.SIGKILL)
            break
    assert started == 3, "the process ended before its third frame"
    victim.communicate()
    empty = sorted(name for name, data in _frames(shared).items() if not data)
    assert len(empty) == 1, f"the killed process should leave the frame it was drawing as one empty placeholder: {empty}"
    # The other processes skip a placeholder, so the shot is finished, short of that frame...
    survivor = _start(blend, output)
    log = survivor.communicate()[0]
    assert survivor.returncode == 0, log[-2000:]
    frames = _frames(shared)
    assert sorted(frames) == sorted(single)
    assert [name for name, data in frames.items() if not data] == empty
    assert all(frames[name] == single[name] for name in frames if name not in empty)
    # ...and the recovery of docs/farm.md (delete the empty files, render again) completes it.
    for name in empty:
        os.remove(os.path.join(shared, name))
    rerun = _start(blend, output)
    log = rerun.communicate()[0]
    assert rerun.returncode == 0, log[-2000:]
    assert [os.path.basename(p) for p in SAVED.findall(log)] == empty
    assert _frames(shared) == single, "the completed shot differs from the single-process render"


harness.run(globals())
