"""The MeshLab bridge: the same quadric edge-collapse decimation and Loop subdivision run in
pymeshlab and in grainkit on the same input, with both meshes, their descriptors and their
Hausdorff errors to the input; and MeshLab `.mlx` filter scripts that reproduce a grainkit
decimation or subdivision in MeshLab (Filters → Show current filter script → Open script).

Hausdorff errors of both results are measured by grainkit's sampler (MeshLab's vertex
sampling plus `face_samples` area-uniform samples) against the input, so they compare."""
import os
import tempfile
from xml.sax.saxutils import quoteattr

import numpy as np

from . import Mesh

# grainkit option → (MeshLab filter parameter, pymeshlab keyword, MeshLab type).
_DECIMATION = [
    ("quality_threshold", "QualityThr", "qualitythr", "RichFloat"),
    ("preserve_boundary", "PreserveBoundary", "preserveboundary", "RichBool"),
    ("boundary_weight", "BoundaryWeight", "boundaryweight", "RichFloat"),
    ("preserve_normal", "PreserveNormal", "preservenormal", "RichBool"),
    ("preserve_topology", "PreserveTopology", "preservetopology", "RichBool"),
    ("optimal_placement", "OptimalPlacement", "optimalplacement", "RichBool"),
    ("planar_quadric", "PlanarQuadric", "planarquadric", "RichBool"),
    ("planar_weight", "PlanarWeight", "planarweight", "RichFloat"),
]
_DEFAULTS = {"quality_threshold": 0.3, "preserve_boundary": False, "boundary_weight": 1.0,
             "preserve_normal": False, "preserve_topology": False, "optimal_placement": True,
             "planar_quadric": False, "planar_weight": 0.001}
DECIMATION_FILTER = "Simplification: Quadric Edge Collapse Decimation"
LOOP_FILTER = "Subdivision Surfaces: Loop"


def _options(options):
    unknown = set(options) - set(_DEFAULTS)
    if unknown:
        raise ValueError(f"unknown decimation options {sorted(unknown)}; known: {sorted(_DEFAULTS)}")
    return {**_DEFAULTS, **options}


def _value(v):
    return ("true" if v else "false") if isinstance(v, bool) else repr(v)


def _param(name, kind, value, **extra):
    more = "".join(f" {k}={quoteattr(_value(v))}" for k, v in extra.items())
    return f"  <Param name={quoteattr(name)} type={quoteattr(kind)} value={quoteattr(_value(value))}{more}/>\n"


def _write_script(path, filters):
    text = "<!DOCTYPE FilterScript>\n<FilterScript>\n"
    for name, params in filters:
        text += f" <filter name={quoteattr(name)}>\n" + "".join(params) + " </filter>\n"
    text += "</FilterScript>\n"
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=d, suffix=".mlx.tmp")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    return path


def decimation_script(path, faces, **options):
    """A MeshLab filter script (.mlx) doing what `Mesh.decimate(faces, preset="quality", fit_iterations=0,
    **options)` does: MeshLab's quadric edge collapse with the same parameters (grainkit's
    default fit to the input surface has no MeshLab equivalent)."""
    o = _options(options)
    params = [_param("TargetFaceNum", "RichInt", int(faces)), _param("TargetPerc", "RichFloat", 0.0)]
    params += [_param(ml, kind, o[gk]) for gk, ml, _, kind in _DECIMATION]
    params += [_param("QualityWeight", "RichBool", False), _param("AutoClean", "RichBool", True),
               _param("Selected", "RichBool", False)]
    return _write_script(path, [(DECIMATION_FILTER, params)])


def subdivision_script(path, iterations=1, threshold=0.0, mesh=None):
    """A MeshLab filter script (.mlx) doing what `Mesh.subdivide_loop(iterations, threshold)`
    does: Loop weights, `threshold` an absolute edge length (0: uniform). MeshLab reads an
    absolute threshold only with its slider range (min, max): max is `mesh`'s bounding-box
    diagonal when given (as MeshLab writes it), else 10 × the threshold."""
    t = float(threshold)
    if mesh is not None:
        v = mesh.vertices
        top = float(np.linalg.norm(v.max(0) - v.min(0)))
    else:
        top = 10.0 * t if t > 0 else 1.0
    params = [_param("LoopWeight", "RichEnum", 0, enum_cardinality=3, enum_val0="Loop",
                     enum_val1="Enhance regularity", enum_val2="Enhance continuity"),
              _param("Iterations", "RichInt", int(iterations)),
              _param("Threshold", "RichAbsPerc", t, min=0.0, max=max(top, t)),
              _param("Selected", "RichBool", False)]
    return _write_script(path, [(LOOP_FILTER, params)])


def _meshset(mesh):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=mesh.vertices, face_matrix=mesh.faces.astype(np.int32)))
    return ms


def _from_meshset(ms):
    m = ms.current_mesh()
    return Mesh.from_arrays(m.vertex_matrix(), m.face_matrix())


def _describe(mesh, reference, face_samples, seed):
    h = mesh.hausdorff(reference, face_samples=face_samples, seed=seed)
    return {"mesh": mesh, "faces": len(mesh), "descriptors": mesh.descriptors(),
            "hausdorff": h["symmetric"], "hausdorff_relative": h["symmetric"] / h["diagonal"]}


def compare_decimation(mesh, faces, fit_iterations=None, face_samples=20000, seed=1, **options):
    """Decimates `mesh` to `faces` in pymeshlab and in grainkit with the same options
    (`fit_iterations=None`: grainkit's default; 0: MeshLab's algorithm alone, its greedy order
    without the fit). Returns
    {"meshlab": r, "grainkit": r, "ratio": grainkit/meshlab Hausdorff}, each r with mesh, faces,
    descriptors and the Hausdorff distance to the input (absolute and / diagonal)."""
    o = _options(options)
    ms = _meshset(mesh)
    ms.meshing_decimation_quadric_edge_collapse(
        targetfacenum=int(faces), **{py: o[gk] for gk, _, py, _ in _DECIMATION})
    extra = {} if fit_iterations is None else {"fit_iterations": fit_iterations}
    preset = "quality" if fit_iterations == 0 else "default"
    gk, result = mesh.decimate(faces, preset=preset, **o, **extra)
    out = {"meshlab": _describe(_from_meshset(ms), mesh, face_samples, seed),
           "grainkit": _describe(gk, mesh, face_samples, seed)}
    out["grainkit"]["result"] = result
    out["ratio"] = out["grainkit"]["hausdorff"] / out["meshlab"]["hausdorff"]
    return out


def compare_subdivision(mesh, iterations=1, threshold=0.0, face_samples=0, seed=1):
    """Loop subdivision of `mesh` in pymeshlab and grainkit (same weights, iterations and
    absolute edge threshold). Returns {"meshlab": r, "grainkit": r, "max_vertex_distance":
    largest distance from a vertex to the nearest of the other mesh's, or None when the vertex
    counts differ}, each r as in compare_decimation (Hausdorff to the input)."""
    import pymeshlab

    ms = _meshset(mesh)
    th = pymeshlab.PercentageValue(0.0) if threshold == 0 else pymeshlab.PureValue(float(threshold))
    ms.meshing_surface_subdivision_loop(loopweight="Loop", iterations=int(iterations), threshold=th)
    ml = _from_meshset(ms)
    gk = mesh.subdivide_loop(iterations, threshold)
    out = {"meshlab": _describe(ml, mesh, face_samples, seed), "grainkit": _describe(gk, mesh, face_samples, seed),
           "max_vertex_distance": _vertex_distance(ml.vertices, gk.vertices)}
    return out


def _vertex_distance(a, b):
    """Largest distance from a vertex of either set to the nearest of the other (the two
    libraries number new vertices differently), or None when the counts differ."""
    from scipy.spatial import cKDTree

    if a.shape != b.shape:
        return None
    return float(max(cKDTree(b).query(a)[0].max(), cKDTree(a).query(b)[0].max()))
