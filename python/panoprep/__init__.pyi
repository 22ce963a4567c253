from typing import Any, Callable, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

Progress = Optional[Callable[[str, int], None]]

class InputError(ValueError): ...
class UsageError(ValueError): ...

class Mesh:
    def __init__(self, positions: npt.ArrayLike, faces: npt.ArrayLike) -> None: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def faces(self) -> npt.NDArray[np.uint32]: ...
    @property
    def vertex_count(self) -> int: ...
    @property
    def face_count(self) -> int: ...
    def info(self) -> dict[str, Any]: ...
    def save(self, path: str) -> None: ...
    def copy(self) -> Mesh: ...
    def scaled_and_moved(self, scale: float = 1.0, offset: Tuple[float, float, float] = (0, 0, 0)) -> Mesh: ...

class Layout:
    @staticmethod
    def load(path: str) -> Layout: ...
    @staticmethod
    def from_dict(layout: dict[str, Any]) -> Layout: ...
    def to_dict(self) -> dict[str, Any]: ...
    def save(self, path: str) -> None: ...
    def scaled_and_moved(self, scale: float = 1.0, offset: Tuple[float, float, float] = (0, 0, 0)) -> Layout: ...
    @property
    def probe_names(self) -> list[str]: ...
    @property
    def views(self) -> list[Tuple[float, float, float]]: ...

def load(path: str) -> Mesh: ...
def clean(mesh: Mesh, weld_tolerance: float = 1e-6) -> Tuple[Mesh, dict[str, Any]]: ...
def decimate(
    mesh: Mesh,
    *,
    faces: int = 0,
    ratio: float = 0.0,
    max_error_deg: float = -1.0,
    layout: Optional[Layout] = None,
    cull: Optional[bool] = None,
    cull_samples: int = 8,
    cull_ring: int = 0,
    provenance: bool = False,
    progress: Progress = None,
) -> Tuple[Mesh, dict[str, Any]]: ...
def bake_depth(
    mesh: Mesh,
    layout: Layout,
    out_dir: str,
    *,
    kind: str = "latlong",
    res: int = 0,
    encoding: str = "f32",
    progress: Progress = None,
) -> Layout: ...
def render(
    mesh: Mesh,
    layout: Layout,
    *,
    at: Optional[Sequence[float]] = None,
    probe: Optional[str] = None,
    width: int = 2048,
    camera: str = "equirect",
    height: int = 0,
    fov: float = 90.0,
    yaw: float = 0.0,
    pitch: float = 0.0,
    mode: str = "shaded",
    visibility: str = "depth",
    spp: int = 1,
    blend: int = 1,
    filter: str = "footprint",
    exclude: Sequence[str] = (),
    depth_res: int = 2048,
) -> npt.NDArray[np.float32]: ...
def silhouette(
    dense: Mesh,
    simple: Mesh,
    layout: Layout,
    *,
    width: int = 1024,
    walk_samples: int = 0,
    pieces: int = 0,
    images: str = "",
    contour_tolerance_deg: float = 0.5,
    chamfer_cap_deg: float = 2.0,
    progress: Progress = None,
) -> dict[str, Any]: ...
def score(
    mesh: Mesh,
    layout: Layout,
    *,
    leave_one_out: bool = False,
    visibility: str = "depth",
    blend: int = 1,
    images: str = "",
    progress: Progress = None,
) -> dict[str, Any]: ...
def check(manifest: str, *, shard: str = "1/1", report_dir: str = "", progress: Progress = None) -> dict[str, Any]: ...
def advise(
    mesh: Mesh, layout: Layout, *, dense: Optional[Mesh] = None, progress: Progress = None
) -> dict[str, Any]: ...
def write_sample(dir: str, *, detail: float = 1.0, reference_width: int = 1024) -> Tuple[str, str, str, str]: ...
