#!/usr/bin/env python3
"""Can Flamenco (Blender's farm manager, written in Go) be fetched here? `make test-farm` asks
before it would build Flamenco's Manager and Worker; docs/farm.md records the answer on the
development machines (the Go module proxy refuses every Flamenco path). Prints what the go
command says for each module path tried; exits 0 when one is served, 1 when none is."""
import os
import shutil
import subprocess
import sys
import tempfile

PATHS = ("projects.blender.org/studio/flamenco", "git.blender.org/flamenco")


def main():
    go = shutil.which("go") or ("/usr/local/go/bin/go" if os.path.exists("/usr/local/go/bin/go") else None)
    if go is None:
        print("Flamenco: no Go toolchain on this machine")
        return 1
    served = False
    with tempfile.TemporaryDirectory() as folder:
        env = dict(os.environ, GOFLAGS="-mod=mod", GOPATH=os.path.join(folder, "gopath"),
                   GOMODCACHE=os.path.join(folder, "modcache"))
        for path in PATHS:
            proc = subprocess.run([go, "list", "-m", "-versions", path], capture_output=True, text=True, env=env,
                                  cwd=folder, timeout=120)
            answer = (proc.stdout + proc.stderr).strip().splitlines()
            print(f"{path}: {answer[-1] if answer else proc.returncode}")
            served = served or (proc.returncode == 0 and len((proc.stdout or "").split()) > 1)
    if not served:
        print("Flamenco cannot be fetched here, so the Flamenco farm test cannot run (docs/farm.md); "
              "the farm tests without a manager (blender_tests/test_farm.py) ran above")
    return 0 if served else 1


if __name__ == "__main__":
    sys.exit(main())
