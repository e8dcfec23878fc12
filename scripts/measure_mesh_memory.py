#!/usr/bin/env python3
"""The native meshing's peak memory per vertex (docs/reliability.md, "Memory limits"): a disc of
radius 10 meshed with a vertex budget in a fresh process, its peak resident growth divided by
the vertex count.

    /usr/bin/python3 scripts/measure_mesh_memory.py --build build 100000 400000
"""
import argparse
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ONE = """
import resource, sys
import numpy as np
sys.path.insert(0, {addons!r})
from livecanvas import native
lc = native.module()  # loaded before the start figure: the library's own size is not the mesh's
t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
loop = np.stack([np.cos(t), np.sin(t)], 1) * 10
start = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
result = lc.mesh_region([loop], vertex_budget={budget}, lloyd_iterations=2)
grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - start
print(len(result["vertices"]), grown * 1024 / len(result["vertices"]))
"""


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("budgets", nargs="*", type=int, default=[100000, 400000])
    args = parser.parse_args()
    addons = os.path.abspath(os.path.join(args.build, "blender_scripts", "addons"))
    for budget in args.budgets:  # one process each: the peak is the process's own
        out = subprocess.run([sys.executable, "-c", ONE.format(addons=addons, budget=budget)], check=True,
                             capture_output=True, text=True).stdout.split()
        print(f"vertex budget {budget:,}: {int(out[0]):,} vertices, {float(out[1]):.0f} bytes per vertex at peak")


if __name__ == "__main__":
    main()
