"""Which build made a frame: the add-on's version and the identity of its native library, for
the metadata of every rendered frame and for the preflight. No bpy here."""
import functools
import hashlib
import os
import re
import sys

from . import native


@functools.lru_cache(maxsize=None)
def addon_version():
    """The add-on's release as "0.1.0": bl_info's for a legacy add-on (the build writes VERSION
    there), the manifest's for an extension (Blender 4.2+ takes bl_info away from those). Read
    from the loaded package, not imported: the package imports everything below it."""
    package = sys.modules[__name__.rsplit(".", 1)[0]]
    info = getattr(package, "bl_info", None)
    if info is not None:
        return ".".join(str(part) for part in info["version"])
    with open(os.path.join(os.path.dirname(os.path.abspath(package.__file__)), "blender_manifest.toml")) as f:
        match = re.search(r'^version\s*=\s*"([^"]+)"', f.read(), re.M)
    return match.group(1) if match else "unknown"


@functools.lru_cache(maxsize=None)
def native_build_id():
    """The first 16 hex digits of the SHA-256 of the loaded native library file: two workers
    share it exactly when they run the same binary, whoever compiled it and whenever."""
    path = native.module().__file__
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()[:16]


def frame_metadata():
    """(field, value) pairs every rendered frame carries in its file's metadata."""
    return (("LiveCanvas Version", addon_version()),
            ("LiveCanvas Native", f"{native.module().__version__} build {native_build_id()}"))
