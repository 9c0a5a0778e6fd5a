// grainkit C++ wrapper: header-only RAII handles over the C API (grainkit.h), with
// exceptions that carry the status code and gk_last_error(). C++17.
//
//   grainkit::Mesh m = grainkit::Mesh::read("grain.ply");
//   m.repair();
//   gk_mass_properties mp = m.mass_properties();
//   grainkit::Mesh hull = m.convex_hull();
//
// Handles are move-only; a moved-from handle is empty. Distinct handles may be used from
// distinct threads concurrently.
#ifndef GRAINKIT_HPP
#define GRAINKIT_HPP

#include <grainkit.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace grainkit {

/// A failed grainkit call: the status code and the library's message.
class error : public std::runtime_error {
 public:
  error(gk_status status, const std::string& message)
      : std::runtime_error(std::string(gk_status_name(status)) + ": " + message), status_(status) {}
  gk_status status() const noexcept { return status_; }

 private:
  gk_status status_;
};

/// Throws grainkit::error unless `s` is GK_OK.
inline void check(gk_status s) {
  if (s != GK_OK) throw error(s, gk_last_error());
}

/// The library version string.
inline std::string version() { return gk_version(); }

namespace detail {
template <typename T, typename H, typename F>
std::vector<T> two_call(const H* h, F f) {
  std::size_t n = 0;
  check(f(h, nullptr, 0, &n));
  std::vector<T> out(n);
  if (n) check(f(h, out.data(), out.size(), &n));
  return out;
}
}  // namespace detail

/// Owning handle to a gk_mesh.
class Mesh {
 public:
  /// Takes ownership of a handle from the C API (may be null: an empty Mesh).
  explicit Mesh(gk_mesh* handle = nullptr) noexcept : h_(handle) {}
  /// Copies flat arrays: 3 doubles per vertex, 3 indices per triangle.
  Mesh(const std::vector<double>& xyz, const std::vector<std::uint32_t>& triangles) {
    if (xyz.size() % 3 || triangles.size() % 3)
      throw error(GK_ERR_INVALID_ARGUMENT, "array sizes must be multiples of 3");
    check(gk_mesh_from_arrays(xyz.data(), xyz.size() / 3, triangles.data(), triangles.size() / 3, &h_));
  }
  static Mesh read(const std::string& path) {
    gk_mesh* h = nullptr;
    check(gk_mesh_read(path.c_str(), &h));
    return Mesh(h);
  }
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;
  Mesh(Mesh&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Mesh& operator=(Mesh&& o) noexcept {
    if (this != &o) {
      gk_mesh_free(h_);
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  ~Mesh() { gk_mesh_free(h_); }

  void write(const std::string& path, bool ascii = false) const {
    check(gk_mesh_write(h_, path.c_str(), ascii ? GK_WRITE_ASCII : 0));
  }
  std::size_t vertex_count() const {
    std::size_t n = 0;
    check(gk_mesh_vertex_count(h_, &n));
    return n;
  }
  std::size_t face_count() const {
    std::size_t n = 0;
    check(gk_mesh_face_count(h_, &n));
    return n;
  }
  std::vector<double> vertices() const { return detail::two_call<double>(h_, gk_mesh_get_vertices); }
  std::vector<std::uint32_t> faces() const { return detail::two_call<std::uint32_t>(h_, gk_mesh_get_faces); }
  gk_mesh_check_result report() const {
    gk_mesh_check_result r{};
    check(gk_mesh_check(h_, &r));
    return r;
  }
  /// Repairs in place (default options when `options` is null).
  gk_repair_result repair(const gk_repair_options* options = nullptr) {
    gk_repair_result s{};
    check(gk_mesh_repair(h_, options, &s));
    return s;
  }
  gk_mass_properties mass_properties() const {
    gk_mass_properties m{};
    check(gk_mesh_mass_properties(h_, &m));
    return m;
  }
  Mesh convex_hull() const {
    gk_mesh* out = nullptr;
    check(gk_mesh_convex_hull(h_, &out));
    return Mesh(out);
  }
  /// Quadric edge-collapse decimation to `faces` faces with MeshLab's defaults and
  /// grainkit's fit (`options` null), or with `options` (its target is used as given).
  Mesh decimate(std::size_t faces, const gk_decimate_options* options = nullptr,
                gk_decimate_result* result = nullptr) const {
    gk_decimate_options o{};
    if (options) {
      o = *options;
    } else {
      check(gk_decimate_options_default(&o));
      o.target_faces = faces;
    }
    gk_mesh* out = nullptr;
    check(gk_mesh_decimate(h_, &o, nullptr, 0, &out, result));
    return Mesh(out);
  }
  Mesh subdivide_loop(std::size_t iterations) const {
    gk_mesh* out = nullptr;
    check(gk_mesh_subdivide_loop(h_, iterations, &out));
    return Mesh(out);
  }
  /// Every shape descriptor (Ouhbi et al. 2017), with the default options when `options` is null.
  gk_descriptors descriptors(const gk_descriptor_options* options = nullptr) const {
    gk_descriptors d{};
    check(gk_mesh_descriptors(h_, options, &d));
    return d;
  }
  /// Sampled Hausdorff distance to `other` (every vertex plus `face_samples` per mesh).
  gk_hausdorff_result hausdorff(const Mesh& other, std::size_t face_samples = 0,
                                std::uint64_t seed = 0) const {
    gk_hausdorff_result r{};
    check(gk_hausdorff(h_, other.h_, face_samples, seed, &r));
    return r;
  }
  gk_mesh* get() const noexcept { return h_; }
  /// Gives up ownership; the caller must gk_mesh_free the result.
  gk_mesh* release() noexcept { return std::exchange(h_, nullptr); }
  explicit operator bool() const noexcept { return h_ != nullptr; }

 private:
  gk_mesh* h_ = nullptr;
};

/// Owning handle to a gk_cloud.
class Cloud {
 public:
  explicit Cloud(gk_cloud* handle = nullptr) noexcept : h_(handle) {}
  explicit Cloud(const std::vector<double>& xyz) {
    if (xyz.size() % 3) throw error(GK_ERR_INVALID_ARGUMENT, "array size must be a multiple of 3");
    check(gk_cloud_from_arrays(xyz.data(), xyz.size() / 3, &h_));
  }
  static Cloud read(const std::string& path) {
    gk_cloud* h = nullptr;
    check(gk_cloud_read(path.c_str(), &h));
    return Cloud(h);
  }
  Cloud(const Cloud&) = delete;
  Cloud& operator=(const Cloud&) = delete;
  Cloud(Cloud&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Cloud& operator=(Cloud&& o) noexcept {
    if (this != &o) {
      gk_cloud_free(h_);
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  ~Cloud() { gk_cloud_free(h_); }

  void write(const std::string& path) const { check(gk_cloud_write(h_, path.c_str())); }
  std::size_t size() const {
    std::size_t n = 0;
    check(gk_cloud_point_count(h_, &n));
    return n;
  }
  std::vector<double> points() const { return detail::two_call<double>(h_, gk_cloud_get_points); }
  Mesh convex_hull() const {
    gk_mesh* out = nullptr;
    check(gk_cloud_convex_hull(h_, &out));
    return Mesh(out);
  }
  gk_cloud* get() const noexcept { return h_; }
  gk_cloud* release() noexcept { return std::exchange(h_, nullptr); }
  explicit operator bool() const noexcept { return h_ != nullptr; }

 private:
  gk_cloud* h_ = nullptr;
};

/// Owning handle to a gk_polyhedron: a rigid convex DEM body (the hull of a mesh) in its
/// principal frame.
class Polyhedron {
 public:
  Polyhedron(const Mesh& mesh, double density) { check(gk_polyhedron_new(mesh.get(), density, &h_)); }
  /// Takes ownership of a handle from the C API.
  explicit Polyhedron(gk_polyhedron* handle) noexcept : h_(handle) {}
  /// A DEM grain from a mesh: its hull decimated to `options->faces`, made convex again and
  /// scaled to metres (nullptr: gk_grain_options_default's 100 faces, mm, 2700 kg/m³).
  static Polyhedron prepare(const Mesh& mesh, const gk_grain_options* options = nullptr) {
    gk_polyhedron* h = nullptr;
    check(gk_grain_prepare(mesh.get(), options, &h));
    return Polyhedron(h);
  }
  Polyhedron(const Polyhedron&) = delete;
  Polyhedron& operator=(const Polyhedron&) = delete;
  Polyhedron(Polyhedron&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Polyhedron& operator=(Polyhedron&& o) noexcept {
    std::swap(h_, o.h_);
    return *this;
  }
  ~Polyhedron() { gk_polyhedron_free(h_); }
  gk_polyhedron_info info() const {
    gk_polyhedron_info i{};
    check(gk_polyhedron_get_info(h_, &i));
    return i;
  }
  /// Contact with `other` (this body at `pose`, the other at `other_pose`) within `alert`.
  gk_contact contact(const gk_pose& pose, const Polyhedron& other, const gk_pose& other_pose,
                     double alert) const {
    gk_contact c{};
    check(gk_contact_polyhedra(h_, &pose, other.h_, &other_pose, alert, &c));
    return c;
  }
  /// Contact of the plane (origin, outward normal) with this body at `pose`.
  gk_contact contact_plane(const double (&origin)[3], const double (&normal)[3], const gk_pose& pose,
                           double alert) const {
    gk_contact c{};
    check(gk_contact_plane(&origin, &normal, h_, &pose, alert, &c));
    return c;
  }
  gk_polyhedron* get() const noexcept { return h_; }

 private:
  gk_polyhedron* h_ = nullptr;
};

/// Owning handle to a gk_pod_model.
class PodModel {
 public:
  /// Fits `n_grains` rows of radii along `directions` (3 doubles each) with `weights`.
  PodModel(const std::vector<double>& radii, std::size_t n_grains, const std::vector<double>& directions,
           const std::vector<double>& weights) {
    check(gk_pod_fit(radii.data(), n_grains, directions.data(), weights.empty() ? nullptr : weights.data(),
                     directions.size() / 3, &h_));
  }
  /// Takes ownership of a handle from the C API.
  explicit PodModel(gk_pod_model* handle) noexcept : h_(handle) {}
  static PodModel load(const std::string& path) {
    PodModel m;
    check(gk_pod_load(path.c_str(), &m.h_));
    return m;
  }
  PodModel(const PodModel&) = delete;
  PodModel& operator=(const PodModel&) = delete;
  PodModel(PodModel&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  PodModel& operator=(PodModel&& o) noexcept {
    std::swap(h_, o.h_);
    return *this;
  }
  ~PodModel() { gk_pod_model_free(h_); }
  void save(const std::string& path) const { check(gk_pod_save(h_, path.c_str())); }
  std::size_t directions() const {
    std::size_t g = 0, d = 0, m = 0;
    double delta = 0;
    check(gk_pod_info(h_, &g, &d, &m, &delta));
    return d;
  }
  double epsilon(std::size_t k) const {
    double e = 0;
    check(gk_pod_epsilon(h_, k, &e));
    return e;
  }
  /// The star-shaped mesh of one grain's radii.
  Mesh mesh(const std::vector<double>& radii) const {
    gk_mesh* out = nullptr;
    check(gk_pod_mesh(h_, radii.data(), &out));
    return Mesh(out);
  }
  gk_pod_model* get() const noexcept { return h_; }

 private:
  PodModel() = default;
  gk_pod_model* h_ = nullptr;
};

/// Owning handle to a gk_sampler: new grains of population `seed`.
class Sampler {
 public:
  Sampler(const PodModel& model, std::uint64_t seed, const gk_sampler_options* options = nullptr)
      : d_(model.directions()) {
    check(gk_sampler_new(model.get(), options, seed, &h_));
  }
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;
  Sampler(Sampler&& o) noexcept : h_(std::exchange(o.h_, nullptr)), d_(o.d_) {}
  ~Sampler() { gk_sampler_free(h_); }
  /// Radii of grains first .. first + count (count × d, row-major).
  std::vector<double> draw(std::uint64_t first, std::size_t count) const {
    std::vector<double> r(count * d_);
    check(gk_sampler_draw(h_, first, count, r.data(), nullptr));
    return r;
  }

 private:
  gk_sampler* h_ = nullptr;
  std::size_t d_ = 0;
};

/// `n` isotropic unit directions (3n doubles) and their Voronoi weights (n doubles).
inline std::pair<std::vector<double>, std::vector<double>> sphere_directions(std::size_t n) {
  std::pair<std::vector<double>, std::vector<double>> dw{std::vector<double>(3 * n), std::vector<double>(n)};
  check(gk_sphere_directions(n, dw.first.data(), dw.second.data()));
  return dw;
}

/// The library's compression-test defaults (gk_compression_options_default).
inline gk_compression_options compression_options() {
  gk_compression_options o{};
  check(gk_compression_options_default(&o));
  return o;
}

namespace detail {
inline std::vector<const gk_polyhedron*> handles(const std::vector<Polyhedron>& grains) {
  std::vector<const gk_polyhedron*> h;
  for (const Polyhedron& g : grains) h.push_back(g.get());
  return h;
}

/// Runs a C++ callable as the C progress callback: true stops the run; an exception stops it
/// too and is rethrown by compress().
template <typename F, typename S = gk_compression_sample>
struct ProgressCall {
  F* f;
  std::exception_ptr error;
  static int32_t call(const S* s, void* user) noexcept {
    auto* self = static_cast<ProgressCall*>(user);
    try {
      return (*self->f)(*s) ? 1 : 0;
    } catch (...) {
      self->error = std::current_exception();
      return 1;
    }
  }
};
}  // namespace detail

/// Ouhbi et al. (2017)'s compression test of `grains` (SI units: Polyhedron::prepare makes them);
/// `progress(const gk_compression_sample&)` is called every `o.progress_every` steps and
/// returns true to stop (grainkit::error with GK_ERR_CANCELLED).
template <typename F>
gk_compression_result compress(const std::vector<Polyhedron>& grains, const gk_compression_options& o,
                               F&& progress) {
  const std::vector<const gk_polyhedron*> h = detail::handles(grains);
  using Fn = std::remove_reference_t<F>;
  detail::ProgressCall<Fn> call{&progress, nullptr};
  gk_compression_result r{};
  const gk_status s = gk_compression_run(h.data(), h.size(), &o, &detail::ProgressCall<Fn>::call, &call, &r, nullptr);
  if (call.error) std::rethrow_exception(call.error);
  check(s);
  return r;
}

/// The test without progress.
inline gk_compression_result compress(const std::vector<Polyhedron>& grains, const gk_compression_options& o) {
  const std::vector<const gk_polyhedron*> h = detail::handles(grains);
  gk_compression_result r{};
  check(gk_compression_run(h.data(), h.size(), &o, nullptr, nullptr, &r, nullptr));
  return r;
}

/// The test's initial state as an LMGC90 deck: the DATBOX folder, command.py and
/// gen_sample.py beside it.
inline void export_lmgc90(const std::vector<Polyhedron>& grains, const gk_compression_options& o,
                          const std::string& datbox) {
  const std::vector<const gk_polyhedron*> h = detail::handles(grains);
  check(gk_compression_export_lmgc90(h.data(), h.size(), &o, datbox.c_str()));
}

/// Owning handle to a gk_dem: a DEM scene (grains first, then walls) to step and query.
class Scene {
 public:
  /// An empty scene with `params` (gk_dem_options_default: LMGC90's reference settings).
  explicit Scene(const gk_dem_options& params) { check(gk_dem_new(&params, &h_)); }
  /// Takes ownership of a handle from the C API.
  explicit Scene(gk_dem* handle) noexcept : h_(handle) {}
  /// An LMGC90 deck (a DATBOX folder, optionally started from a DOF file such as an LMGC90
  /// run's OUTBOX/DOF.LAST) as a scene (`settings` nullptr: gk_lmgc90_options_default).
  static Scene read_lmgc90(const std::string& datbox, const std::string& dof = "",
                           const gk_lmgc90_options* settings = nullptr) {
    gk_dem* h = nullptr;
    check(gk_lmgc90_read(datbox.c_str(), dof.empty() ? nullptr : dof.c_str(), settings, &h));
    return Scene(h);
  }
  /// The compression test's initial state of `grains` (the deposited sample between the
  /// plates); `report` (may be nullptr) gets the cell and the deposition.
  static Scene deposit(const std::vector<Polyhedron>& grains, const gk_compression_options& o,
                       gk_deposition_result* report = nullptr) {
    const std::vector<const gk_polyhedron*> g = detail::handles(grains);
    gk_dem* h = nullptr;
    check(gk_compression_deposit(g.data(), g.size(), &o, report, &h));
    return Scene(h);
  }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  Scene(Scene&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Scene& operator=(Scene&& o) noexcept {
    std::swap(h_, o.h_);
    return *this;
  }
  ~Scene() { gk_dem_free(h_); }
  std::size_t add_grain(const Polyhedron& body, const gk_pose& pose) {
    std::size_t i = 0;
    check(gk_dem_add_grain(h_, body.get(), &pose, nullptr, nullptr, &i));
    return i;
  }
  /// A plane wall: fixed (`mass` 0) or moving along its normal under `force`.
  std::size_t add_wall(const double (&origin)[3], const double (&normal)[3], double mass = 0.0,
                       double force = 0.0, double friction = 0.0) {
    std::size_t k = 0;
    check(gk_dem_add_wall(h_, &origin, &normal, mass, force, friction, &k));
    return k;
  }
  /// Advances `steps` steps (0: none) and returns where the scene stands.
  gk_dem_step_result step(std::size_t steps = 1) {
    gk_dem_step_result st{};
    check(gk_dem_step(h_, steps, &st));
    return st;
  }
  std::size_t grains() const { return counts()[0]; }
  std::size_t walls() const { return counts()[1]; }
  std::size_t contacts() const { return counts()[2]; }
  gk_pose grain_pose(std::size_t i) const {
    gk_pose p{};
    check(gk_dem_grain_state(h_, i, &p, nullptr, nullptr));
    return p;
  }
  /// Wall `k`'s origin (its contact plane) and the force the grains put on it last step.
  std::pair<std::array<double, 3>, double> wall(std::size_t k) const {
    double o[3], f = 0.0;
    check(gk_dem_wall_state(h_, k, &o, nullptr, &f));
    return {{o[0], o[1], o[2]}, f};
  }
  gk_dem_contact contact(std::size_t i) const {
    gk_dem_contact c{};
    check(gk_dem_get_contact(h_, i, &c));
    return c;
  }
  /// The packing statistics of Ouhbi et al. (2017) (grains between a bottom plate, wall 0, and an upper one).
  gk_packing packing() const {
    gk_packing p{};
    check(gk_dem_packing(h_, &p));
    return p;
  }
  void write_paraview(const std::string& dir) { check(gk_dem_write_paraview(h_, dir.c_str())); }
  gk_dem* get() const noexcept { return h_; }

 private:
  std::array<std::size_t, 3> counts() const {
    std::array<std::size_t, 3> n{};
    check(gk_dem_counts(h_, &n[0], &n[1], &n[2]));
    return n;
  }
  gk_dem* h_ = nullptr;
};

/// Owning handle to a gk_pipeline: the whole chain (Ouhbi et al. 2017) run on scans and
/// closed surfaces, every stage's output kept (gk_pipeline_run).
class Pipeline {
 public:
  /// gk_pipeline_options_default.
  static gk_pipeline_options options() {
    gk_pipeline_options o{};
    check(gk_pipeline_options_default(&o));
    return o;
  }
  /// Runs the chain on `scans` then `surfaces`; `progress(const gk_pipeline_event&)` sees each
  /// stage start and every `o.compression.progress_every` DEM steps and returns true to stop
  /// (grainkit::error with GK_ERR_CANCELLED; an exception it throws is rethrown here).
  template <typename F>
  static Pipeline run(const std::vector<Cloud>& scans, const std::vector<Mesh>& surfaces,
                      const gk_pipeline_options& o, F&& progress) {
    std::vector<const gk_cloud*> c;
    for (const Cloud& s : scans) c.push_back(s.get());
    std::vector<const gk_mesh*> m;
    for (const Mesh& s : surfaces) m.push_back(s.get());
    using Fn = std::remove_reference_t<F>;
    detail::ProgressCall<Fn, gk_pipeline_event> call{&progress, nullptr};
    gk_pipeline* h = nullptr;
    const gk_status s = gk_pipeline_run(c.data(), c.size(), m.data(), m.size(), &o,
                                        &detail::ProgressCall<Fn, gk_pipeline_event>::call, &call, &h);
    if (call.error) std::rethrow_exception(call.error);
    check(s);
    return Pipeline(h);
  }
  static Pipeline run(const std::vector<Cloud>& scans, const std::vector<Mesh>& surfaces,
                      const gk_pipeline_options& o) {
    return run(scans, surfaces, o, [](const gk_pipeline_event&) { return false; });
  }
  /// Takes ownership of a handle from the C API.
  explicit Pipeline(gk_pipeline* handle) noexcept : h_(handle) {}
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;
  Pipeline(Pipeline&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Pipeline& operator=(Pipeline&& o) noexcept {
    std::swap(h_, o.h_);
    return *this;
  }
  ~Pipeline() { gk_pipeline_free(h_); }
  /// The run's numbers and its compression test.
  gk_pipeline_result result() const {
    gk_pipeline_result r{};
    check(gk_pipeline_info(h_, &r));
    return r;
  }
  PodModel model() const {
    gk_pod_model* m = nullptr;
    check(gk_pipeline_model(h_, &m));
    return PodModel(m);
  }
  /// Every mesh of a population (GK_PIPELINE_SURFACES, _SCANNED, _SCANNED_K, _GENERATED,
  /// _DEM_GRAINS).
  std::vector<Mesh> meshes(uint32_t population) const {
    std::size_t n = 0;
    check(gk_pipeline_mesh_count(h_, population, &n));
    std::vector<Mesh> out;
    for (std::size_t i = 0; i < n; ++i) {
      gk_mesh* m = nullptr;
      check(gk_pipeline_mesh(h_, population, i, &m));
      out.emplace_back(m);
    }
    return out;
  }
  /// The KS table against the scanned grains at k modes (or with every mode).
  std::vector<gk_ks_row> ks(bool all_modes = false) const {
    std::vector<gk_ks_row> rows(GK_KS_ROWS_MAX);
    std::size_t n = 0;
    check(gk_pipeline_ks(h_, all_modes ? 1 : 0, rows.data(), rows.size(), &n));
    rows.resize(n);
    return rows;
  }
  std::vector<std::string> warnings() const {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < result().warnings; ++i) {
      std::size_t n = 0;
      check(gk_pipeline_warning(h_, i, nullptr, 0, &n));
      std::string text(n, '\0');
      check(gk_pipeline_warning(h_, i, text.data(), n, &n));
      text.resize(n - 1);
      out.push_back(text);
    }
    return out;
  }
  /// The DEM scene after the compression, or its initial state (the deck's).
  Scene scene(bool initial = false) const {
    gk_dem* d = nullptr;
    check(gk_pipeline_scene(h_, initial ? 1 : 0, &d));
    return Scene(d);
  }
  /// The initial state as an LMGC90 deck: the DATBOX folder, command.py and gen_sample.py.
  void export_lmgc90(const std::string& datbox) const { check(gk_pipeline_export_lmgc90(h_, datbox.c_str())); }
  gk_pipeline* get() const noexcept { return h_; }

 private:
  gk_pipeline* h_ = nullptr;
};

/// Runs an LMGC90 deck for `steps` steps under the energy audit, as `grainkit dem run`;
/// `progress(const gk_lmgc90_sample&)` is called after every step and returns true to stop
/// (grainkit::error with GK_ERR_CANCELLED). Returns the result and the final scene.
template <typename F>
std::pair<gk_lmgc90_result, Scene> run_lmgc90(const std::string& datbox, std::uint64_t steps, F&& progress,
                                              const std::string& dof = "",
                                              const gk_lmgc90_options* settings = nullptr) {
  using Fn = std::remove_reference_t<F>;
  detail::ProgressCall<Fn, gk_lmgc90_sample> call{&progress, nullptr};
  gk_lmgc90_result r{};
  gk_dem* h = nullptr;
  const gk_status s = gk_lmgc90_run(datbox.c_str(), dof.empty() ? nullptr : dof.c_str(), settings, steps,
                                    &detail::ProgressCall<Fn, gk_lmgc90_sample>::call, &call, &r, &h);
  if (call.error) std::rethrow_exception(call.error);
  check(s);
  return {r, Scene(h)};
}

}  // namespace grainkit

#endif  // GRAINKIT_HPP
