"""balloon: deformable balloon envelopes on verified triangle meshes.

The Python face of the C++ library (docs/python.md):

- ``check(mesh, **options)``: the report of ``balloon check --json MESH`` as a dict;
- ``import_mesh(path)``: ``(V, F)`` numpy arrays through balloon's import policy;
- ``load_scene(path)``, ``parse_scene(text)``, ``default_scene()``: scenes (``Scene``), with
  ``Scene.to_json()``, ``Scene.to_dict()`` and ``Scene.with_changes({...})``;
- ``Simulation(scene)``: a one-body scene's simulation, stepped from Python;
- ``equilibrium(scene)``: the static solver, as ``balloon equilibrium --json``.

Errors are raised as ``Error`` (a ``RuntimeError``) or its subclasses ``InvalidInput`` (also a
``ValueError``), ``OutOfModelRange`` (an ``InvalidInput``), ``IoError`` (also an ``OSError``) and
``SolverDiverged``, each with the C++ library's message.
"""

import json as _json

from . import _balloon
from ._balloon import (  # noqa: F401  (re-exported)
    Error,
    InvalidInput,
    IoError,
    OutOfModelRange,
    Scene,
    Simulation,
    SolverDiverged,
    __version__,
    default_scene,
    load_scene,
    parse_scene,
)

__all__ = [
    "Error", "InvalidInput", "OutOfModelRange", "IoError", "SolverDiverged",
    "Scene", "Simulation", "check", "import_mesh", "default_scene", "load_scene", "parse_scene",
    "load_scene_json", "equilibrium", "__version__",
]


def check(mesh, *, radius=1.0, weld=True, weld_tolerance=0.0, repair=None, keep_largest=False,
          reader="auto", max_faces=20_000_000, self_intersections=True, threads="auto"):
    """Validate an envelope and measure it: the dict ``balloon check --json MESH`` prints.

    ``mesh`` is a mesh file (OBJ, PLY, STL, OFF natively; glTF and the rest through assimp) or
    ``"icosphere:LEVEL"`` (0..7). The options are the command's flags: ``radius`` (--radius, of
    an icosphere), ``weld=False`` (--no-weld), ``weld_tolerance`` (--weld-tolerance),
    ``repair`` ("degenerate", "stitch", "all", a comma-separated string or a list: --repair),
    ``keep_largest`` (--keep-largest), ``reader`` ("auto", "native", "assimp": --reader),
    ``max_faces`` (--max-faces), ``self_intersections=False`` (--no-self-intersections) and
    ``threads`` ("auto", "sequential", "parallel": --sequential, --parallel).

    A defective mesh is no error: ``result["valid"]`` is False and ``result["defects"]`` says
    what is wrong. Raises IoError for a file that cannot be read, InvalidInput for a bad spec
    or option.
    """
    return _balloon.check(mesh, radius=radius, weld=weld, weld_tolerance=weld_tolerance, repair=repair,
                          keep_largest=keep_largest, reader=reader, max_faces=max_faces,
                          self_intersections=self_intersections, threads=threads)


def import_mesh(path, *, weld=True, weld_tolerance=0.0, repair=None, keep_largest=False, reader="auto",
                max_faces=20_000_000, require_valid=False):
    """Read a mesh file through balloon's import policy: ``(V, F)``.

    ``V`` is a #V x 3 float64 array of positions, ``F`` a #F x 3 int32 array of vertex indices
    (outward-oriented where the importer could orient the mesh). The steps are those of
    ``balloon check`` and of scenes: read, triangulate, weld, repairs when asked, orientation,
    ``keep_largest`` when asked (options as for ``check``). The mesh is returned valid or not
    (``check(path)`` says what is wrong), unless ``require_valid`` is True: then a mesh that is
    not a valid envelope raises InvalidInput with the importer's account (each defect and the
    option that would fix it). Raises IoError for a file that cannot be read.
    """
    return _balloon.import_mesh(path, weld=weld, weld_tolerance=weld_tolerance, repair=repair,
                                keep_largest=keep_largest, reader=reader, max_faces=max_faces,
                                require_valid=require_valid)


def load_scene_json(text, name="<string>", base_dir=""):
    """A scene from JSON text (the same as ``parse_scene``)."""
    return parse_scene(text, name, base_dir)


def equilibrium(scene=None, *, out=None):
    """The static equilibrium of a one-body scene (default: the default scene) at its fill.

    Returns the dict ``balloon equilibrium SCENE --json`` prints: volume, rest_volume, stretch,
    gauge, pressure, max_stretch, converged, iterations, moles, ambient_pressure, analytic_gauge
    (the thin-sphere law of the material at that stretch; None where it is not defined),
    rest_radius, rest_radius_from, gradient_norm, force_scale, scene, mesh, vertices, material.
    With ``out`` (a directory, created if missing) it also writes equilibrium.ply (or .obj) and
    equilibrium.json there, as the command does, and the dict has ``output``, the mesh's path.
    Raises InvalidInput for a scene with bodies, SolverDiverged when no equilibrium is found.
    """
    return _balloon.equilibrium(scene, out=out)


def _scene_to_dict(self):
    """The scene as a dict (``json.loads(scene.to_json())``): every key, as resolved."""
    return _json.loads(self.to_json())


def _merge(base, changes):
    out = dict(base)
    for key, value in changes.items():
        if value is None:
            out.pop(key, None)
        elif isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def _scene_with_changes(self, changes):
    """A new scene: this one with ``changes`` (a dict of scene keys, nested as in the file) merged in.

    Nested dicts merge key by key; any other value replaces the key; ``None`` removes it (so its
    default applies). E.g. ``scene.with_changes({"solver": {"dt": 1e-3, "duration": 0.5}})``, or
    to fill by moles: ``{"gas": {"fill": {"overpressure": None, "moles": 2.0}}}``. The result is
    parsed again, so a bad key or value raises InvalidInput naming it; mesh paths stay relative
    to the same ``base_dir``.
    """
    if not isinstance(changes, dict):
        raise TypeError("with_changes takes a dict of scene keys, e.g. {'solver': {'dt': 0.001}}")
    merged = _merge(self.to_dict(), changes)
    return parse_scene(_json.dumps(merged), self.name, self.base_dir)


Scene.to_dict = _scene_to_dict
Scene.with_changes = _scene_with_changes
