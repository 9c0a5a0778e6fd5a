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

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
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
  gk_report report() const {
    gk_report r{};
    check(gk_mesh_report(h_, &r));
    return r;
  }
  /// Repairs in place (default options when `options` is null).
  gk_repair_summary repair(const gk_repair_options* options = nullptr) {
    gk_repair_summary s{};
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

}  // namespace grainkit

#endif  // GRAINKIT_HPP
