"""panoprep: prepares 3D environments for spherical multi-projection in VR.

The same calls, options and report fields as the `panoprep` program, on
NumPy arrays: load and save meshes, clean and decimate them (with a probe
layout, from where a viewer can be), bake depth maps, render the multiprobe
projection, score silhouettes and images, and check art drops.

    import panoprep
    mesh = panoprep.load("plaza_dense.glb")
    layout = panoprep.Layout.load("plaza.json")
    low, report = panoprep.decimate(mesh, faces=2000, layout=layout, cull=True)

Errors: InputError (a ValueError) names the file and the problem;
UsageError (a ValueError) a bad argument; anything else is a RuntimeError.
Long calls release the GIL, take progress=callable(label, percent), and stop
on Ctrl-C with KeyboardInterrupt.
"""

from ._panoprep import (  # noqa: F401
    InputError,
    Layout,
    Mesh,
    UsageError,
    __version__,
    advise,
    bake_depth,
    check,
    clean,
    decimate,
    load,
    render,
    score,
    silhouette,
    write_sample,
)

__all__ = [
    "InputError",
    "Layout",
    "Mesh",
    "UsageError",
    "__version__",
    "advise",
    "bake_depth",
    "check",
    "clean",
    "decimate",
    "load",
    "render",
    "score",
    "silhouette",
    "write_sample",
]
