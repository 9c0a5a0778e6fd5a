"""grainkit: real grains from 3D scans to DEM-ready polyhedra (Python binding of the C ABI).

Arrays are numpy: points and vertices (n, 3) float64, faces (m, 3) uint32, radii (n, d)
float64; lengths are in the mesh's own units throughout (the built-in grains are in mm). Every failure raises `grainkit.Error` with the library's message and status name.
Handles (`Mesh`, `PodModel`, `Sampler`, `GenerationStudy`, `Polyhedron`, `Scene`,
`PipelineRun`) free their C object when collected."""
import os

import numpy as np

from ._native import CONSTANTS, ffi, lib

__all__ = [
    "Error", "Mesh", "PodModel", "Sampler", "Polyhedron", "version", "convex_hull", "alpha_shape",
    "delaunay", "reconstruct_scan", "sphere_directions", "local_features", "ks_2samp",
    "contact", "contact_plane", "prepare_grain", "compression_options", "compress", "export_lmgc90",
    "Scene", "deposit", "lmgc90_options", "read_lmgc90", "run_lmgc90", "describe_population", "ks_table",
    "meshing_chain", "GenerationStudy", "GenerationCell", "pipeline", "pipeline_options", "PipelineRun",
    "CONSTANTS",
]


class Error(RuntimeError):
    """A grainkit call failed: `status` is the gk_status name, the message gk_last_error()."""

    def __init__(self, status, message):
        super().__init__(f"{status}: {message}")
        self.status = status


def _check(status):
    if status != 0:
        name = ffi.string(lib.gk_status_name(status)).decode()
        raise Error(name, ffi.string(lib.gk_last_error()).decode())


def _doubles(a, cols=None, name="array"):
    a = np.ascontiguousarray(a, dtype=np.float64)
    if cols is not None:
        a = a.reshape(-1, cols) if a.size else a.reshape(0, cols)
    return a


def _ptr(a, ctype="double *"):
    return ffi.cast(ctype, ffi.from_buffer(a)) if a.size else ffi.NULL


def _struct(s):
    """A cffi struct as a dict (arrays as lists)."""
    out = {}
    for name, field in ffi.typeof(s).fields:
        v = getattr(s, name)
        if field.type.kind == "array":
            v = list(v)
        elif field.type.kind == "struct":
            v = _struct(v)
        out[name] = v
    return out


def _path(p):
    return os.fsencode(os.fspath(p))


def version():
    """The library's version string."""
    return ffi.string(lib.gk_version()).decode()


class Mesh:
    """A triangle mesh (gk_mesh)."""

    def __init__(self, handle):
        self._h = ffi.gc(handle, lib.gk_mesh_free)

    @classmethod
    def from_arrays(cls, vertices, faces):
        v = _doubles(vertices, 3)
        f = np.ascontiguousarray(faces, dtype=np.uint32).reshape(-1, 3)
        out = ffi.new("gk_mesh **")
        _check(lib.gk_mesh_from_arrays(_ptr(v), len(v), _ptr(f, "uint32_t *"), len(f), out))
        return cls(out[0])

    @classmethod
    def read(cls, path):
        """.obj .ply .off .stl (format from the extension)."""
        out = ffi.new("gk_mesh **")
        _check(lib.gk_mesh_read(_path(path), out))
        return cls(out[0])

    def write(self, path, ascii=False):
        """Written through a temporary file renamed into place."""
        _check(lib.gk_mesh_write(self._h, _path(path), CONSTANTS["GK_WRITE_ASCII"] if ascii else 0))

    @property
    def vertices(self):
        n = ffi.new("size_t *")
        _check(lib.gk_mesh_vertex_count(self._h, n))
        a = np.empty((n[0], 3))
        _check(lib.gk_mesh_get_vertices(self._h, _ptr(a), a.size, n))
        return a

    @property
    def faces(self):
        n = ffi.new("size_t *")
        _check(lib.gk_mesh_face_count(self._h, n))
        a = np.empty((n[0], 3), dtype=np.uint32)
        _check(lib.gk_mesh_get_faces(self._h, _ptr(a, "uint32_t *"), a.size, n))
        return a

    def __len__(self):
        n = ffi.new("size_t *")
        _check(lib.gk_mesh_face_count(self._h, n))
        return n[0]

    def __repr__(self):
        n = ffi.new("size_t *")
        _check(lib.gk_mesh_vertex_count(self._h, n))
        vertices, faces = n[0], len(self)
        if self.report()["closed"]:
            return (f"<grainkit.Mesh: {vertices} vertices, {faces} faces, "
                    f"volume {self.mass_properties()['volume']:.6g}>")
        return f"<grainkit.Mesh: {vertices} vertices, {faces} faces, open>"

    def report(self):
        """Topology: closed, manifold, oriented, components, genus, defects (a dict)."""
        r = ffi.new("gk_mesh_check_result *")
        _check(lib.gk_mesh_check(self._h, r))
        return _struct(r[0])

    def repair(self, weld_tolerance=None):
        """Repairs in place (weld, drop degenerate/duplicate faces, orient); returns the summary."""
        o = ffi.new("gk_repair_options *")
        _check(lib.gk_repair_options_default(o))
        if weld_tolerance is not None:
            o.weld_tolerance = weld_tolerance
        s = ffi.new("gk_repair_result *")
        _check(lib.gk_mesh_repair(self._h, o, s))
        return _struct(s[0])

    def mass_properties(self):
        """volume, area, centroid, inertia (3×3), principal_moments, principal_axes (rows)."""
        m = ffi.new("gk_mass_properties *")
        _check(lib.gk_mesh_mass_properties(self._h, m))
        d = _struct(m[0])
        d["centroid"] = np.array(d["centroid"])
        d["inertia"] = np.array(d["inertia"]).reshape(3, 3)
        d["principal_moments"] = np.array(d["principal_moments"])
        d["principal_axes"] = np.array(d["principal_axes"]).reshape(3, 3)
        return d

    def convex_hull(self):
        out = ffi.new("gk_mesh **")
        _check(lib.gk_mesh_convex_hull(self._h, out))
        return Mesh(out[0])

    def descriptors(self, skip_faces=False, **options):
        """Every shape descriptor (Ouhbi et al. 2017): volume, area, mean_radius, sphericity, convexity,
        dims (pca, obb, caliper L/I/S), flatness, elongation, aspect_ratio, obb ratios,
        large_faces and zeta_lf. `options`: k, epsilon, min_points, large_face_points,
        edge_sigma."""
        o = _descriptor_options(skip_faces=skip_faces, **options)
        d = ffi.new("gk_descriptors *")
        _check(lib.gk_mesh_descriptors(self._h, o, d))
        return _descriptors(d[0])

    def subdivide_loop(self, iterations=1, threshold=0.0):
        """Loop subdivision with MeshLab's masks; threshold > 0 splits only longer edges."""
        out = ffi.new("gk_mesh **")
        _check(lib.gk_mesh_subdivide_loop_threshold(self._h, iterations, threshold, out))
        return Mesh(out[0])

    def decimate(self, faces=None, fraction=None, preset="default", **options):
        """Quadric edge collapse with MeshLab's options (quality_threshold, preserve_boundary,
        boundary_weight, preserve_normal, preserve_topology, optimal_placement,
        planar_quadric, planar_weight, fit_iterations, order). preset "default": collapses
        in passes on closed 2-manifolds (MeshLab's greedy order otherwise, or when
        preserve_normal, planar_quadric or quality_threshold is set), then the fit;
        "quality": MeshLab's greedy order with its options on any mesh, then the fit on every
        input vertex (the lowest error, about MeshLab's time); "fast": collapses in passes, no
        fit (closed meshes; meshoptimizer's approach; of the MeshLab options only
        optimal_placement is used). Returns (mesh, result dict)."""
        o = ffi.new("gk_decimate_options *")
        _check(_choice("preset", preset, {"default": lib.gk_decimate_options_default,
                                          "quality": lib.gk_decimate_options_quality,
                                          "fast": lib.gk_decimate_options_fast})(o))
        if faces is not None:
            o.target_faces = faces
        if fraction is not None:
            o.target_fraction = fraction
        for k, v in options.items():
            setattr(o, k, v)
        out = ffi.new("gk_mesh **")
        r = ffi.new("gk_decimate_result *")
        _check(lib.gk_mesh_decimate(self._h, o, ffi.NULL, 0, out, r))
        return Mesh(out[0]), _struct(r[0])

    def hausdorff(self, other, face_samples=0, seed=0):
        """Sampled Hausdorff distance (MeshLab's vertex sampling plus `face_samples`):
        a_to_b, b_to_a, symmetric and the diagonal of `other`'s bounding box."""
        r = ffi.new("gk_hausdorff_result *")
        _check(lib.gk_hausdorff(self._h, other._h, face_samples, seed, r))
        return _struct(r[0])

    def principal_radii(self, directions):
        """Radii along unit `directions` (n, 3) of the principal frame about the centre of mass."""
        d = _doubles(directions, 3)
        r = np.empty(len(d))
        _check(lib.gk_mesh_principal_radii(self._h, _ptr(d), len(d), _ptr(r), ffi.NULL))
        return r


def _descriptors(c):
    d = _struct(c)
    if d["large_faces"] < 0:
        d["large_faces"] = None
    return d


def _meshes(meshes):
    meshes = list(meshes)
    return meshes, ffi.new("gk_mesh *[]", [m._h for m in meshes])


def describe_population(meshes, skip_faces=False, **options):
    """Every descriptor of each mesh (as Mesh.descriptors), described in parallel: a list of
    dicts in input order. The first mesh that fails raises grainkit.Error naming it
    ("mesh[i]")."""
    keep, handles = _meshes(meshes)
    out = ffi.new("gk_descriptors[]", max(len(keep), 1))
    _check(lib.gk_population_describe(handles, len(keep), _descriptor_options(skip_faces, **options), out))
    return [_descriptors(out[i]) for i in range(len(keep))]


def ks_table(a, b, skip_faces=False, **options):
    """The comparison of two populations of meshes (Ouhbi et al. 2017): each described, then the two-sample
    Kolmogorov–Smirnov test of every scalar descriptor both have. A dict: descriptor name →
    {"D", "p", "n_a", "n_b"} (scipy's ks_2samp on the descriptor columns)."""
    (ka, ha), (kb, hb) = _meshes(a), _meshes(b)
    cap = CONSTANTS["GK_KS_ROWS_MAX"]
    rows, count = ffi.new("gk_ks_row[]", cap), ffi.new("size_t *")
    _check(lib.gk_population_ks(ha, len(ka), hb, len(kb), _descriptor_options(skip_faces, **options), rows, cap,
                                count))
    return _ks_dict(rows, count[0])


def _ks_dict(rows, n):
    """gk_ks_row rows as descriptor name → {"D", "p", "n_a", "n_b"}."""
    return {ffi.string(r.descriptor).decode(): {"D": r.statistic, "p": r.pvalue, "n_a": r.n_a, "n_b": r.n_b}
            for r in (rows[i] for i in range(n))}


def _descriptor_options(skip_faces=False, **options):
    o = ffi.new("gk_descriptor_options *")
    _check(lib.gk_descriptor_options_default(o))
    o.skip_faces = skip_faces
    for k, v in options.items():
        setattr(o, k, v)
    return o


class _Cloud:
    def __init__(self, points):
        p = _doubles(points, 3)
        out = ffi.new("gk_cloud **")
        _check(lib.gk_cloud_from_arrays(_ptr(p), len(p), out))
        self._h = ffi.gc(out[0], lib.gk_cloud_free)


def convex_hull(points):
    """The convex hull of (n, 3) points as a closed outward Mesh (exact predicates)."""
    out = ffi.new("gk_mesh **")
    _check(lib.gk_cloud_convex_hull(_Cloud(points)._h, out))
    return Mesh(out[0])


def alpha_shape(points, alpha=None, grain=False):
    """Regularized α-shape boundary (CGAL's semantics, α = squared radius). alpha=None: CGAL's
    optimal α for one solid component; grain=True: the grain-aware α (one closed genus-0
    surface). Returns (mesh, alpha used)."""
    a = -1.0 if grain else (0.0 if alpha is None else float(alpha))
    out = ffi.new("gk_mesh **")
    used = ffi.new("double *")
    _check(lib.gk_alpha_shape(_Cloud(points)._h, a, out, used))
    return Mesh(out[0]), used[0]


def meshing_chain(points, targets=(1000, 200, 100)):
    """The meshing chain of Ouhbi et al. (2017) on a grain's (n, 3) points: Delaunay → the α-shape's closed
    grain boundary → one Loop subdivision → quadric decimation (topology preserved) to each
    target face count → the convex hull of the last (the DEM polyhedron). Returns a dict:
    alpha (Mesh), loop (Mesh), decimated ({faces: Mesh}), hull (Mesh), alpha_value,
    hausdorff (last decimation to the subdivided surface, relative to the bounding-box
    diagonal), reached (targets met exactly)."""
    t = ffi.new("size_t[]", [int(f) for f in targets])
    n = len(targets)
    a, loop, hull = ffi.new("gk_mesh **"), ffi.new("gk_mesh **"), ffi.new("gk_mesh **")
    dec = ffi.new("gk_mesh *[]", max(n, 1))
    r = ffi.new("gk_meshing_chain_result *")
    _check(lib.gk_meshing_chain(_Cloud(points)._h, t, n, a, loop, dec, hull, r))
    return {"alpha": Mesh(a[0]), "loop": Mesh(loop[0]),
            "decimated": {int(f): Mesh(dec[i]) for i, f in enumerate(targets)}, "hull": Mesh(hull[0]),
            "alpha_value": r.alpha, "hausdorff": r.hausdorff, "reached": r.reached}


def delaunay(points):
    """3D Delaunay tetrahedra (t, 4) uint32 of (n, 3) points (duplicates merged)."""
    out = ffi.new("gk_delaunay **")
    _check(lib.gk_delaunay_new(_Cloud(points)._h, out))
    dt = ffi.gc(out[0], lib.gk_delaunay_free)
    nv, nt, nd = ffi.new("size_t *"), ffi.new("size_t *"), ffi.new("size_t *")
    _check(lib.gk_delaunay_counts(dt, nv, nt, nd))
    t = np.empty((nt[0], 4), dtype=np.uint32)
    _check(lib.gk_delaunay_get_tetrahedra(dt, _ptr(t, "uint32_t *"), t.size, nt))
    return t


def reconstruct_scan(points, mesher="alpha"):
    """A scan (n, 3) to its closed surface: outliers removed, grain α-shape (or radial
    binning). Returns (mesh, report dict with centre_of_mass and principal_axes)."""
    o = ffi.new("gk_scan_options *")
    _check(lib.gk_scan_options_default(o))
    o.mesher = CONSTANTS["GK_MESHER_RADIAL"] if mesher == "radial" else CONSTANTS["GK_MESHER_ALPHA"]
    out = ffi.new("gk_mesh **")
    r = ffi.new("gk_scan_result *")
    _check(lib.gk_cloud_reconstruct(_Cloud(points)._h, o, out, r))
    rep = _struct(r[0])
    rep["principal_axes"] = np.array(rep["principal_axes"]).reshape(3, 3)
    return Mesh(out[0]), rep


def sphere_directions(n=800):
    """n isotropic unit directions (Riesz repulsion) and their Voronoi weights (sum 4π)."""
    d = np.empty((n, 3))
    w = np.empty(n)
    _check(lib.gk_sphere_directions(n, _ptr(d), _ptr(w)))
    return d, w


def local_features(points, center=None, **options):
    """k-NN normals (oriented away from `center`), surface variation σ, DBSCAN labels and
    classes (0 large face, 1 small face, 2 edge, 3 rest), large-face count and ζ_LF."""
    p = _doubles(points, 3)
    n = len(p)
    normals, sigma = np.empty((n, 3)), np.empty(n)
    labels, classes = np.empty(n, dtype=np.int32), np.empty(n, dtype=np.uint8)
    lf, zeta = ffi.new("size_t *"), ffi.new("double *")
    c = _doubles(center) if center is not None else None
    _check(lib.gk_points_local_features(_ptr(p), n, _ptr(c) if c is not None else ffi.NULL,
                                        _descriptor_options(**options), _ptr(normals), _ptr(sigma),
                                        _ptr(labels, "int32_t *"), _ptr(classes, "uint8_t *"), lf, zeta))
    return {"normals": normals, "sigma": sigma, "labels": labels, "classes": classes,
            "large_faces": lf[0], "zeta_lf": zeta[0]}


def ks_2samp(a, b):
    """Two-sample Kolmogorov–Smirnov test with scipy's semantics: (statistic, pvalue)."""
    x, y = _doubles(a).ravel(), _doubles(b).ravel()
    s, p, exact = ffi.new("double *"), ffi.new("double *"), ffi.new("bool *")
    _check(lib.gk_ks_2samp(_ptr(x), len(x), _ptr(y), len(y), s, p, exact))
    return s[0], p[0]


class PodModel:
    """The POD shape model (Ouhbi et al. 2017): mean grain, modes, singular values, coefficients."""

    def __init__(self, handle):
        self._h = ffi.gc(handle, lib.gk_pod_model_free)

    @classmethod
    def fit(cls, radii, directions, weights=None):
        """From (n grains, d) radii along unit `directions` (d, 3) with quadrature weights."""
        r, d = _doubles(radii), _doubles(directions, 3)
        if r.ndim != 2 or r.shape[1] != len(d):
            raise Error("GK_ERR_INVALID_ARGUMENT", f"radii {r.shape} do not match {len(d)} directions")
        w = _doubles(weights) if weights is not None else None
        out = ffi.new("gk_pod_model **")
        _check(lib.gk_pod_fit(_ptr(r), r.shape[0], _ptr(d), _ptr(w) if w is not None else ffi.NULL,
                              len(d), out))
        return cls(out[0])

    @classmethod
    def fit_meshes(cls, meshes, directions=800):
        """Radii of closed meshes along `directions` isotropic directions, then the fit."""
        d, w = sphere_directions(directions)
        return cls.fit(np.array([m.principal_radii(d) for m in meshes]), d, w)

    @classmethod
    def load(cls, path):
        out = ffi.new("gk_pod_model **")
        _check(lib.gk_pod_load(_path(path), out))
        return cls(out[0])

    def save(self, path):
        _check(lib.gk_pod_save(self._h, _path(path)))

    def info(self):
        """grains, directions, modes and δ1 (the first mode's share of the variance)."""
        g, d, m, delta = (ffi.new("size_t *"), ffi.new("size_t *"), ffi.new("size_t *"),
                          ffi.new("double *"))
        _check(lib.gk_pod_info(self._h, g, d, m, delta))
        return {"grains": g[0], "directions": d[0], "modes": m[0], "delta1": delta[0]}

    def __repr__(self):
        i = self.info()
        return (f"<grainkit.PodModel: {i['grains']} grains, {i['directions']} directions, "
                f"{i['modes']} modes, δ1 {i['delta1']:.3f}>")

    @property
    def singular_values(self):
        n = ffi.new("size_t *")
        m = self.info()["modes"]
        a = np.empty(m)
        _check(lib.gk_pod_singular_values(self._h, _ptr(a), m, n))
        return a[: n[0]]

    def epsilon(self, k):
        """Truncation error ε(k) = 1 − Σ_{l≤k} σ_l² / Σ σ_l²."""
        e = ffi.new("double *")
        _check(lib.gk_pod_epsilon(self._h, k, e))
        return e[0]

    def reconstruct(self, grain, k):
        """Training grain `grain` with `k` modes (d radii)."""
        r = np.empty(self.info()["directions"])
        _check(lib.gk_pod_reconstruct(self._h, grain, k, _ptr(r)))
        return r

    def project(self, radii):
        """POD coefficients of a grain's d radii."""
        r = _doubles(radii).ravel()
        c = np.empty(self.info()["modes"])
        _check(lib.gk_pod_project(self._h, _ptr(r), _ptr(c)))
        return c

    def mesh(self, radii):
        """The star-shaped mesh of d radii over the directions' Delaunay triangulation."""
        r = _doubles(radii).ravel()
        out = ffi.new("gk_mesh **")
        _check(lib.gk_pod_mesh(self._h, _ptr(r), out))
        return Mesh(out[0])


_KERNELS = {"soize": "GK_KERNEL_SOIZE", "kde": "GK_KERNEL_SOIZE", "gaussian": "GK_KERNEL_GAUSSIAN",
            "plom": "GK_KERNEL_PLOM", "kde-faces": "GK_KERNEL_SOIZE_FACES"}


class Sampler:
    """New grains from a kernel density estimate of the first `modes` POD coefficients
    (kernel 'kde-faces', the default, is Soize's kernel with each draw's parent's planar
    regions made as planar as the scanned grains' faces are at `modes` modes, keeping crushed
    rock's flat faces; 'soize' or 'kde' is Soize's kernel alone, which keeps the data's
    covariance; 'gaussian' is the baseline; 'plom' restricts Soize's kernel to the data's
    manifold, Soize & Ghanem 2016).
    `bandwidth` multiplies Silverman's width ('loo': leave-one-out choice; None: 1, the
    paper's)."""

    def __init__(self, model, seed, modes=100, kernel="kde-faces", bandwidth=None, min_radius_fraction=0.0):
        o = ffi.new("gk_sampler_options *")
        _check(lib.gk_sampler_options_default(o))
        o.modes = min(modes, model.info()["modes"])
        if kernel not in _KERNELS:
            raise ValueError(f"kernel must be one of {sorted(_KERNELS)} (got {kernel!r})")
        o.kernel = CONSTANTS[_KERNELS[kernel]]
        if bandwidth is not None:  # None: the kernel's own (gk_sampler_options_default)
            o.bandwidth = 0.0 if bandwidth == "loo" else float(bandwidth)
        o.min_radius_fraction = min_radius_fraction
        out = ffi.new("gk_sampler **")
        _check(lib.gk_sampler_new(model._h, o, seed, out))
        self._h = ffi.gc(out[0], lib.gk_sampler_free)
        self._d = model.info()["directions"]
        self.model = model
        self.kernel, self.modes, self.seed = kernel, int(o.modes), seed

    def __repr__(self):
        return (f"<grainkit.Sampler: kernel {self.kernel!r}, {self.modes} modes, seed {self.seed}, "
                f"{self._d} directions>")

    def draw(self, count, first=0):
        """Radii (count, d) of grains first .. first+count (independent of threads and ranges)."""
        r = np.empty((count, self._d))
        _check(lib.gk_sampler_draw(self._h, first, count, _ptr(r), ffi.NULL))
        return r


def _kernel_name(k):
    return next(n for n, c in _KERNELS.items() if CONSTANTS[c] == k and n != "soize")


def _generation_rows(rows):
    return {ffi.string(r.descriptor).decode(): {"D_k": r.d_k, "p_k": r.p_k, "D_all": r.d_all, "p_all": r.p_all,
                                                "mean_ratio": r.mean_ratio, "sd_ratio": r.sd_ratio}
            for r in rows}


class GenerationCell:
    """One cell of the generation study: grains drawn at k modes by one generator and seed,
    their twelve descriptors compared (two-sample KS) with the scanned grains at k modes
    (`p_k`) and with every mode (`p_all`), and the nearest-neighbour test for copies."""

    def __init__(self, p):
        # `p` owns the struct's memory (cffi's `p[0]` does not keep it alive).
        self._p, c = p, p[0]
        self._c = c
        self.grains, self.modes, self.generated, self.seed = c.grains, c.modes, c.generated, c.seed
        self.kernel = _kernel_name(c.kernel)
        self.descriptors = _generation_rows(c.rows)
        self.distinctness = _struct(c.distinctness)

    def __repr__(self):
        passing = sum(r["p_k"] > 0.05 for r in self.descriptors.values())
        return (f"<grainkit.GenerationCell: N {self.grains}, k {self.modes}, {self.kernel!r}, seed {self.seed}: "
                f"{passing}/12 p_k > 0.05, copies {self.distinctness['copies']:.3f}>")


class GenerationStudy:
    """The generation study of a POD model's training grains (the scanned grains; Ouhbi et
    al. 2017, Table 2, extended to every descriptor): the training grains are described once;
    `cell` draws `generated` grains at k modes and compares them; `summary` gives the medians
    over seeds and the bar (every median p_k > 0.05, convexity and large-face sd ratios
    within 1.25, no copies)."""

    def __init__(self, model):
        out = ffi.new("gk_generation_study **")
        _check(lib.gk_generation_study_new(model._h, out))
        self._h = ffi.gc(out[0], lib.gk_generation_study_free)
        self.model = model

    def cell(self, modes, kernel="kde-faces", generated=None, seed=1):
        """One cell: `generated` grains (default: as many as the training grains) drawn at
        `modes` modes by `kernel` ('kde', 'kde-faces', 'gaussian', 'plom') from population
        `seed`."""
        if kernel not in _KERNELS:
            raise ValueError(f"kernel must be one of {sorted(_KERNELS)} (got {kernel!r})")
        if generated is None:
            generated = self.model.info()["grains"]
        c = ffi.new("gk_generation_cell *")
        _check(lib.gk_generation_study_cell(self._h, modes, CONSTANTS[_KERNELS[kernel]], generated, seed, c))
        return GenerationCell(c)

    @staticmethod
    def summary(cells):
        """The verdict over cells of one group (the same N, k and kernel; several seeds): a
        dict of the medians per descriptor, the distinctness, `passing` and `holds`."""
        cells = list(cells)
        arr = ffi.new("gk_generation_cell[]", max(len(cells), 1))
        for i, c in enumerate(cells):
            arr[i] = c._c
        s = ffi.new("gk_generation_verdict *")
        _check(lib.gk_generation_summarize(arr, len(cells), s))
        return {"grains": s.grains, "modes": s.modes, "kernel": _kernel_name(s.kernel), "seeds": s.seeds,
                "descriptors": _generation_rows(s.rows), "distinctness": _struct(s.distinctness),
                "passing": s.passing, "convexity_sd": s.convexity_sd, "large_faces_sd": s.large_faces_sd,
                "holds": bool(s.holds)}


class _Owned:
    """A Python object owning a C handle it got from a library call (`_FREE` releases it)."""
    _FREE = ""

    @classmethod
    def _own(cls, handle):
        o = cls.__new__(cls)
        o._h = ffi.gc(handle, getattr(lib, cls._FREE))
        return o


class Polyhedron(_Owned):
    """A rigid convex polyhedron for the DEM (its mesh's convex hull), in its principal frame.
    Units are the mesh's: density in kg/m³ with a mesh in metres gives a mass in kg (with a
    mesh in mm, convert the mesh first, as `grainkit dem compress --unit 1e-3` does)."""

    _FREE = "gk_polyhedron_free"

    def __init__(self, mesh, density=2700.0):
        out = ffi.new("gk_polyhedron **")
        _check(lib.gk_polyhedron_new(mesh._h, density, out))
        self._h = ffi.gc(out[0], lib.gk_polyhedron_free)

    def info(self):
        """volume (mesh units³), mass (density × volume), principal inertia (ascending),
        bounding radius, and the pose that puts the body back on its mesh."""
        i = ffi.new("gk_polyhedron_info *")
        _check(lib.gk_polyhedron_get_info(self._h, i))
        return _struct(i[0])

    def __repr__(self):
        i = self.info()
        return (f"<grainkit.Polyhedron: volume {i['volume']:.6g}, mass {i['mass']:.6g}, "
                f"radius {i['radius']:.6g}>")


def _pose(position=(0.0, 0.0, 0.0), orientation=(1.0, 0.0, 0.0, 0.0)):
    p = ffi.new("gk_pose *")
    p.position = list(map(float, position))
    p.orientation = list(map(float, orientation))
    return p


_CLASSES = {0: "none", 1: "simple", 2: "double", 3: "triple"}


def _contact(c):
    n = c.point_count
    return {"class": _CLASSES[c.contact_class], "gap": c.gap, "normal": np.array(list(c.normal)),
            "points": np.array(list(c.points)[: 3 * n]).reshape(n, 3), "gaps": np.array(list(c.gaps)[:n])}


def contact(a, b, pose_a=None, pose_b=None, alert=0.0):
    """Contact between polyhedra at poses (position, orientation quaternion w,x,y,z): class
    (none/simple/double/triple, LMGC90's), gap, normal from a to b, points and their gaps."""
    c = ffi.new("gk_contact *")
    _check(lib.gk_contact_polyhedra(a._h, _pose(*(pose_a or ())), b._h, _pose(*(pose_b or ())), alert, c))
    return _contact(c[0])


def contact_plane(origin, normal, b, pose_b=None, alert=0.0):
    """Contact between the half-space plane (origin, outward normal) and a polyhedron."""
    o, n = ffi.new("double[3]", list(map(float, origin))), ffi.new("double[3]", list(map(float, normal)))
    c = ffi.new("gk_contact *")
    _check(lib.gk_contact_plane(ffi.cast("double (*)[3]", o), ffi.cast("double (*)[3]", n), b._h,
                                _pose(*(pose_b or ())), alert, c))
    return _contact(c[0])


def prepare_grain(mesh, faces=None, unit=None, density=None):
    """A DEM grain from a mesh as the compression test makes it: the convex hull decimated to
    `faces`, made convex again and scaled by `unit` metres per mesh unit, of `density` kg/m³
    (None: the library's defaults, 100 faces, mm, 2700 kg/m³)."""
    o = ffi.new("gk_grain_options *")
    _check(lib.gk_grain_options_default(o))
    for name, v in (("faces", faces), ("unit", unit), ("density", density)):
        if v is not None:
            setattr(o, name, v)
    out = ffi.new("gk_polyhedron **")
    _check(lib.gk_grain_prepare(mesh._h, o, out))
    return Polyhedron._own(out[0])


_INITIAL = {"spheres": 0, "lattice": 1}


def compression_options():
    """The compression test's defaults (gk_compression_options_default) as a dict: friction,
    dt, compression_time, max_time, kinetic_threshold, force_tolerance, tolerance,
    max_iterations, seed, section (0: sized to the grains), force (0: Ouhbi et al.'s stress),
    initial ("spheres" or "lattice"), progress_every."""
    o = ffi.new("gk_compression_options *")
    _check(lib.gk_compression_options_default(o))
    d = _struct(o[0])
    d["initial"] = {v: k for k, v in _INITIAL.items()}[d["initial"]]
    return d


def _choice(name, v, choices):
    if v not in choices:
        raise ValueError(f"{name} must be one of {sorted(choices)}, not {v!r}")
    return choices[v]


def _filled(ctype, default, options, what, convert):
    """The C struct `ctype` with the library's defaults (`default`), then each option set:
    `convert(struct, name, value)` gives the value to store (None: already stored), or
    raises; an unknown name is a TypeError."""
    o = ffi.new(ctype + " *")
    _check(default(o))
    fields = dict(ffi.typeof(o[0]).fields)
    for name, v in options.items():
        if name not in fields:
            raise TypeError(f"unknown {what} {name!r}")
        v = convert(o, name, v)
        if v is not None:
            setattr(o, name, v)
    return o


def _compression_options(options):
    def convert(_o, name, v):
        return _choice(name, v, _INITIAL) if name == "initial" else v
    return _filled("gk_compression_options", lib.gk_compression_options_default, options,
                   "compression option", convert)


def _grains(grains):
    grains = list(grains)
    return grains, ffi.new("gk_polyhedron *[]", [g._h for g in grains])


def compress(grains, progress=None, return_scene=False, **options):
    """Ouhbi et al. (2017)'s compression test of DEM grains (prepare_grain makes them; SI units): the
    cell sized to the grains, the circumscribed spheres deposited, the upper plate pushed to
    equilibrium. `progress(sample)` (a dict: step, time, solid_fraction, kinetic_ratio,
    bottom_force, top_force, height, points, iterations) is called every `progress_every`
    steps; a true return stops the run (grainkit.Error GK_ERR_CANCELLED). Options as
    compression_options(). Returns a dict: equilibrium, steps, time, section, force,
    wall_forces, the packing at the last step ("last") and over the last 0.02 s ("window"),
    each with solid_fraction, z, z_lmgc90, z_loaded, rattler_fraction and
    rattler_fraction_below_two; the energy audit and the timings. With `return_scene`,
    returns (result, Scene): the final scene too."""
    keep, handles = _grains(grains)
    o = _compression_options(options)
    errors = []
    callback = _progress_callback("gk_compression_progress", progress, errors)
    r = ffi.new("gk_compression_result *")
    scene = ffi.new("gk_dem **") if return_scene else ffi.NULL
    status = lib.gk_compression_run(handles, len(keep), o, callback, ffi.NULL, r, scene)
    if errors:
        raise errors[0]
    _check(status)
    out = _struct(r[0])
    for k in ("wall_forces",):
        out[k] = np.array(out[k])
    return (out, Scene._own(scene[0])) if return_scene else out


def export_lmgc90(grains, datbox, **options):
    """The initial state compress() would run, as an LMGC90 deck: the DATBOX folder `datbox`
    (created) with command.py and gen_sample.py beside it (run `python3 command.py` there in
    an LMGC90 install). Options as compression_options()."""
    keep, handles = _grains(grains)
    _check(lib.gk_compression_export_lmgc90(handles, len(keep), _compression_options(options), _path(datbox)))


def _progress_callback(ctype, progress, errors):
    """A cffi callback calling progress(sample dict); a true return or an exception stops
    the run (the exception is kept in `errors` and raised by the caller)."""
    if progress is None:
        return ffi.NULL

    def call(sample, _user):
        try:
            return 1 if progress(_struct(sample[0])) else 0
        except BaseException as e:  # stop the run and raise it here
            errors.append(e)
            return 1
    return ffi.callback(ctype, call)


class Scene(_Owned):
    """A DEM scene (grains, plane walls, an optional periodic cell) stepped by grainkit's
    non-smooth contact dynamics: built here (`Scene()`, add_grain, add_wall), or made by
    deposit(), read_lmgc90() and compress(return_scene=True). Grains are numbered first, then
    the walls (contacts' `a`/`b`)."""

    _FREE = "gk_dem_free"

    def __init__(self, dt=None, theta=None, tolerance=None, max_iterations=None, alert=None,
                 friction=None, gravity=None, period=None):
        """An empty scene; None keeps LMGC90's reference value (gk_dem_options_default:
        dt 2e-3, θ 0.5, NLGS 1.666e-5 / 400, alert 1e-3, no friction, no gravity, no cell)."""
        p = ffi.new("gk_dem_options *")
        _check(lib.gk_dem_options_default(p))
        for name, v in (("dt", dt), ("theta", theta), ("tolerance", tolerance),
                        ("max_iterations", max_iterations), ("alert", alert), ("friction", friction)):
            if v is not None:
                setattr(p, name, v)
        if gravity is not None:
            p.gravity = list(map(float, gravity))
        if period is not None:
            p.period = list(map(float, period))
        out = ffi.new("gk_dem **")
        _check(lib.gk_dem_new(p, out))
        self._h = ffi.gc(out[0], lib.gk_dem_free)

    def _counts(self):
        g, w, c = ffi.new("size_t *"), ffi.new("size_t *"), ffi.new("size_t *")
        _check(lib.gk_dem_counts(self._h, g, w, c))
        return g[0], w[0], c[0]

    def __repr__(self):
        g, w, c = self._counts()
        st = self.stats()
        return f"<grainkit.Scene: {g} grains, {w} walls, {c} contacts, step {st['steps']}, t = {st['time']:.6g}>"

    def add_grain(self, body, position, orientation=(1.0, 0.0, 0.0, 0.0), velocity=None, spin=None):
        """Adds a copy of the Polyhedron `body` at a pose (world frame); returns its index."""
        i = ffi.new("size_t *")
        v = ffi.new("double[3]", list(map(float, velocity))) if velocity is not None else ffi.NULL
        w = ffi.new("double[3]", list(map(float, spin))) if spin is not None else ffi.NULL
        _check(lib.gk_dem_add_grain(self._h, body._h, _pose(position, orientation),
                                    ffi.cast("double (*)[3]", v), ffi.cast("double (*)[3]", w), i))
        return i[0]

    def add_wall(self, origin, normal, mass=0.0, force=0.0, friction=0.0):
        """Adds a plane wall (normal towards the grains): fixed (mass 0) or moving along its
        normal under `force` (> 0 pushes towards the grains); returns its index among walls."""
        o, n = ffi.new("double[3]", list(map(float, origin))), ffi.new("double[3]", list(map(float, normal)))
        k = ffi.new("size_t *")
        _check(lib.gk_dem_add_wall(self._h, ffi.cast("double (*)[3]", o), ffi.cast("double (*)[3]", n),
                                   mass, force, friction, k))
        return k[0]

    def step(self, steps=1):
        """Advances `steps` time steps; returns stats() after the last."""
        st = ffi.new("gk_dem_step_result *")
        _check(lib.gk_dem_step(self._h, steps, st))
        return _struct(st[0])

    def stats(self):
        """Where the scene stands: time, steps, kinetic_energy (J), contacts, and of the last
        step's force-carrying contacts the classes (active, active_lmgc90), the force
        threshold and the NLGS report."""
        return self.step(0)

    @property
    def time(self):
        return self.stats()["time"]

    @property
    def kinetic_energy(self):
        """Kinetic energy of the grains, translation and rotation (J)."""
        return self.stats()["kinetic_energy"]

    def grains(self):
        """The grains' state as arrays: position (n, 3), orientation (n, 4) quaternions
        (w, x, y, z), velocity (n, 3), spin (n, 3) (world frame)."""
        n = self._counts()[0]
        out = {k: np.zeros((n, 4 if k == "orientation" else 3)) for k in ("position", "orientation", "velocity", "spin")}
        p, v, w = ffi.new("gk_pose *"), ffi.new("double[3]"), ffi.new("double[3]")
        for i in range(n):
            _check(lib.gk_dem_grain_state(self._h, i, p, ffi.cast("double (*)[3]", v), ffi.cast("double (*)[3]", w)))
            out["position"][i] = list(p.position)
            out["orientation"][i] = list(p.orientation)
            out["velocity"][i] = list(v)
            out["spin"][i] = list(w)
        return out

    def walls(self):
        """Each wall's origin, velocity along its normal and the force the grains put on it
        over the last step (N, > 0 when pushed)."""
        out = []
        o, v, f = ffi.new("double[3]"), ffi.new("double *"), ffi.new("double *")
        for k in range(self._counts()[1]):
            _check(lib.gk_dem_wall_state(self._h, k, ffi.cast("double (*)[3]", o), v, f))
            out.append({"origin": np.array(list(o)), "velocity": v[0], "force": f[0]})
        return out

    def contacts(self):
        """The last step's contacts: bodies a, b (grains first, then walls), class, normal,
        points (k, 3), their gaps and normal impulses (divide by dt for forces)."""
        out = []
        c = ffi.new("gk_dem_contact *")
        for i in range(self._counts()[2]):
            _check(lib.gk_dem_get_contact(self._h, i, c))
            n = c.point_count
            out.append({"a": c.a, "b": c.b, "class": _CLASSES[c.contact_class],
                        "normal": np.array(list(c.normal)),
                        "points": np.array(list(c.points)[: 3 * n]).reshape(n, 3),
                        "gaps": np.array(list(c.gaps)[:n]), "impulses": np.array(list(c.impulses)[:n])})
        return out

    def packing(self):
        """The packing statistics of Ouhbi et al. (2017) by the last step's loads (solid_fraction, z, z_lmgc90,
        z_loaded, rattler_fraction, rattler_fraction_below_two), for grains between a bottom
        plate (wall 0) and an upper plate (wall 1)."""
        p = ffi.new("gk_packing *")
        _check(lib.gk_dem_packing(self._h, p))
        return _struct(p[0])

    def write_paraview(self, folder):
        """Adds the scene as it stands to the ParaView series in the existing `folder`
        (grains.pvd and a .vtp per snapshot for grains, walls and contacts)."""
        _check(lib.gk_dem_write_paraview(self._h, _path(folder)))


def deposit(grains, **options):
    """The initial state compress() would compress: the cell sized to the grains, their
    circumscribed spheres deposited under gravity and each replaced by its grain, between the
    fixed bottom plate (wall 0) and the upper plate (wall 1, pushed by the force). Options as
    compression_options(). Returns (Scene, report): section, force, mean_diameter, plate_mass,
    height, sphere_solid_fraction, settled, time, steps, seconds. Stepping the scene runs the
    compression."""
    keep, handles = _grains(grains)
    r = ffi.new("gk_deposition_result *")
    out = ffi.new("gk_dem **")
    _check(lib.gk_compression_deposit(handles, len(keep), _compression_options(options), r, out))
    return Scene._own(out[0]), _struct(r[0])


_POINTS = {"grainkit": 0, "lmgc90": 1}


def lmgc90_options():
    """How a deck is run by default (gk_lmgc90_options_default: LMGC90's reference run) as a
    dict: dt, theta, tolerance, max_iterations, contact_points ("grainkit" or "lmgc90"),
    cundall_neighbor, gravity (None: the deck's), period ((0, 0): no cell)."""
    s = ffi.new("gk_lmgc90_options *")
    _check(lib.gk_lmgc90_options_default(s))
    d = _struct(s[0])
    d["contact_points"] = {v: k for k, v in _POINTS.items()}[d["contact_points"]]
    d["gravity"] = d["gravity"] if d.pop("override_gravity") else None
    return d


def _lmgc90_options(settings):
    def convert(o, name, v):
        if name == "override_gravity":
            raise TypeError("unknown deck setting 'override_gravity' (give gravity=...)")
        if name == "contact_points":
            return _choice(name, v, _POINTS)
        if name == "gravity":
            if v is not None:
                o.override_gravity = 1
                o.gravity = list(map(float, v))
            return None
        return list(map(float, v)) if name == "period" else v
    return _filled("gk_lmgc90_options", lib.gk_lmgc90_options_default, settings, "deck setting", convert)


def _dof(dof):
    return _path(dof) if dof is not None else ffi.NULL


def read_lmgc90(datbox, dof=None, **settings):
    """An LMGC90 deck (a DATBOX folder) as a Scene: its POLYR bodies the grains (in the deck's
    order), its PLANx plates the walls. `dof`: a DOF file to start from instead of DOF.INI
    (LMGC90's OUTBOX/DOF.LAST: the state an LMGC90 run reached). Settings as
    lmgc90_options()."""
    out = ffi.new("gk_dem **")
    _check(lib.gk_lmgc90_read(_path(datbox), _dof(dof), _lmgc90_options(settings), out))
    return Scene._own(out[0])


def run_lmgc90(datbox, steps, dof=None, progress=None, **settings):
    """Runs an LMGC90 deck for `steps` steps under the energy audit, as `grainkit dem run`
    does. `progress(sample)` (step, time, kinetic_energy, work, grain_grain_points,
    grain_wall_points, nlgs_iterations) is called after every step; a true return stops the
    run (grainkit.Error GK_ERR_CANCELLED). Returns (result, Scene): bodies, grains, walls,
    steps, time, kinetic_energy, external_work, energy_excess, has_packing and, for a
    compression deck, the packing at the last step ("last") and over the last 0.02 s
    ("window"); seconds and contact points and NLGS iterations per step."""
    errors = []
    callback = _progress_callback("gk_lmgc90_progress", progress, errors)
    r = ffi.new("gk_lmgc90_result *")
    out = ffi.new("gk_dem **")
    status = lib.gk_lmgc90_run(_path(datbox), _dof(dof), _lmgc90_options(settings), steps, callback,
                               ffi.NULL, r, out)
    if errors:
        raise errors[0]
    _check(status)
    result = _struct(r[0])
    result["has_packing"] = bool(result["has_packing"])
    return result, Scene._own(out[0])


_PIPELINE_STAGES = ("surfaces", "pod", "generation", "descriptors", "generators", "meshing", "dem")
_PIPELINE_MESHES = {"surfaces": 0, "scanned": 1, "scanned_k": 2, "generated": 3, "dem_grains": 4}


def pipeline_options():
    """The pipeline's defaults (gk_pipeline_options_default) as a dict: directions,
    error_level, generated (0: as many as the inputs, at least dem_grains), dem_grains, seed,
    compare_generators, sample_every, and "compression" (as compression_options(); section
    and force stay 0, the cell is sized to the grains)."""
    o = ffi.new("gk_pipeline_options *")
    _check(lib.gk_pipeline_options_default(o))
    d = _struct(o[0])
    d["compare_generators"] = bool(d["compare_generators"])
    d["compression"]["initial"] = {v: k for k, v in _INITIAL.items()}[d["compression"]["initial"]]
    return d


def _pipeline_options(options):
    def convert(o, name, v):
        if name == "compression":
            c = _compression_options(dict(v))
            o.compression = c[0]
            return None
        if name == "compare_generators":
            return 1 if v else 0
        return v
    return _filled("gk_pipeline_options", lib.gk_pipeline_options_default, options, "pipeline option", convert)


class PipelineRun(_Owned):
    """What pipeline() gave: every stage's output (gk_pipeline). `result` is a dict of the
    run's numbers (inputs, skipped, grains, directions, delta1, modes, epsilon_k, multiplier,
    generated, dem_grains, unmeshed, hausdorff_mean, warnings, and "compression" as
    compress() returns it)."""

    _FREE = "gk_pipeline_free"

    @property
    def result(self):
        r = ffi.new("gk_pipeline_result *")
        _check(lib.gk_pipeline_info(self._h, r))
        out = _struct(r[0])
        out["compression"]["wall_forces"] = np.array(out["compression"]["wall_forces"])
        return out

    def model(self):
        """A copy of the run's POD model."""
        out = ffi.new("gk_pod_model **")
        _check(lib.gk_pipeline_model(self._h, out))
        return PodModel(out[0])

    def meshes(self, population):
        """Every mesh of a population: "surfaces" (the inputs' closed surfaces in their
        principal frames), "scanned" and "scanned_k" (star meshes at every mode and at k),
        "generated", "dem_grains" (the meshed grains' convex hulls, mesh units)."""
        which = _choice("population", population, _PIPELINE_MESHES)
        n = ffi.new("size_t *")
        _check(lib.gk_pipeline_mesh_count(self._h, which, n))
        out = []
        for i in range(n[0]):
            m = ffi.new("gk_mesh **")
            _check(lib.gk_pipeline_mesh(self._h, which, i, m))
            out.append(Mesh(m[0]))
        return out

    def ks_table(self, all_modes=False):
        """The KS table of the generated grains against the scanned grains at k modes (or with
        every mode): descriptor → {"D", "p", "n_a", "n_b"}, as ks_table()."""
        cap = CONSTANTS["GK_KS_ROWS_MAX"]
        rows, count = ffi.new("gk_ks_row[]", cap), ffi.new("size_t *")
        _check(lib.gk_pipeline_ks(self._h, 1 if all_modes else 0, rows, cap, count))
        return _ks_dict(rows, count[0])

    @property
    def warnings(self):
        """What did not converge or was left out, one sentence each."""
        out = []
        for i in range(self.result["warnings"]):
            n = ffi.new("size_t *")
            _check(lib.gk_pipeline_warning(self._h, i, ffi.NULL, 0, n))
            buf = ffi.new("char[]", n[0])
            _check(lib.gk_pipeline_warning(self._h, i, buf, n[0], n))
            out.append(ffi.string(buf).decode())
        return out

    def scene(self, initial=False):
        """The DEM scene at the end of the compression, or its initial state (the deck's)."""
        out = ffi.new("gk_dem **")
        _check(lib.gk_pipeline_scene(self._h, 1 if initial else 0, out))
        return Scene._own(out[0])

    def export_lmgc90(self, datbox):
        """The DEM initial state as an LMGC90 deck: the DATBOX folder `datbox` (created), with
        command.py and gen_sample.py beside it."""
        _check(lib.gk_pipeline_export_lmgc90(self._h, _path(datbox)))

    def __repr__(self):
        r = self.result
        c = r["compression"]
        return (f"<grainkit.PipelineRun: {r['grains']} grains, k {r['modes']}, {r['generated']} generated, "
                f"{r['dem_grains']} DEM grains: ρ {c['last']['solid_fraction']:.3f}, "
                f"{'equilibrium' if c['equilibrium'] else 'time limit'} at t = {c['time']:.3f} s>")


def pipeline(scans=(), surfaces=(), progress=None, **options):
    """Ouhbi et al. (2017)'s whole chain as one library call: `scans` ((n, 3) point arrays:
    outliers removed, surfaces reconstructed) then `surfaces` (closed Meshes) → surfaces in
    their principal frames → POD → generation → descriptors and KS → the meshing chain → the
    compression test. At least 3 inputs must give surfaces (the others are left out and
    counted). `progress(event)` (a dict: stage (a name), items, step, time) is called as each
    stage starts and every compression["progress_every"] DEM steps; a true return stops the
    run (grainkit.Error GK_ERR_CANCELLED). Options as pipeline_options(). Returns a
    PipelineRun."""
    clouds = [_Cloud(s) for s in scans]
    meshes = list(surfaces)
    ch = ffi.new("gk_cloud *[]", [c._h for c in clouds]) if clouds else ffi.NULL
    mh = ffi.new("gk_mesh *[]", [m._h for m in meshes]) if meshes else ffi.NULL
    o = _pipeline_options(options)
    errors = []

    def named(e):
        e = dict(e)
        e["stage"] = _PIPELINE_STAGES[e["stage"]]
        return progress(e)
    callback = _progress_callback("gk_pipeline_progress", named if progress else None, errors)
    out = ffi.new("gk_pipeline **")
    status = lib.gk_pipeline_run(ch, len(clouds), mh, len(meshes), o, callback, ffi.NULL, out)
    if errors:
        raise errors[0]
    _check(status)
    return PipelineRun._own(out[0])
