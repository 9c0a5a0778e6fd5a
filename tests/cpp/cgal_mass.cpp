// Mass properties: grainkit against CGAL Polygon_mesh_processing::volume (exact kernel),
// ::area and ::centroid, relative 1e-12, on several meshes. Usage: cgal_mass DATA_DIR
#include "cgal_common.hpp"

#include <CGAL/Polygon_mesh_processing/measure.h>

#include <array>
#include <string>

namespace PMP = CGAL::Polygon_mesh_processing;

static int failures = 0;

// The exact centroid, Σ V_i (o + a + b + c)/4 / Σ V_i over tetrahedra from the origin, in the
// exact kernel with CGAL::exact() after each step (as PMP::volume does) so the lazy DAG stays
// shallow. PMP::centroid with this kernel recurses too deeply on large meshes, and with
// doubles it loses digits for meshes far from the origin.
static std::array<double, 3> exact_centroid(const CGAL::Surface_mesh<EXACT::Point_3>& sm) {
  EXACT::FT vol = 0, mx = 0, my = 0, mz = 0;
  EXACT::Point_3 o(0, 0, 0);
  for (auto f : sm.faces()) {
    auto h = sm.halfedge(f);
    const auto& a = sm.point(sm.target(h));
    const auto& b = sm.point(sm.target(sm.next(h)));
    const auto& c = sm.point(sm.target(sm.prev(h)));
    EXACT::FT v = CGAL::volume(o, a, b, c);
    vol += v;
    mx += v * (a.x() + b.x() + c.x());
    my += v * (a.y() + b.y() + c.y());
    mz += v * (a.z() + b.z() + c.z());
    CGAL::exact(vol);
    CGAL::exact(mx);
    CGAL::exact(my);
    CGAL::exact(mz);
  }
  return {CGAL::to_double(mx / (4 * vol)), CGAL::to_double(my / (4 * vol)), CGAL::to_double(mz / (4 * vol))};
}

static void compare(const std::string& name, const grainkit::Mesh& m) {
  auto mp = m.mass_properties();
  auto exact = to_cgal<EXACT>(m);
  auto inexact = to_cgal<EPICK>(m);
  double v_cgal = CGAL::to_double(PMP::volume(exact));
  double a_cgal = PMP::area(inexact);
  auto c = exact_centroid(exact);
  double dc = std::fabs(c[0] - mp.centroid[0]) + std::fabs(c[1] - mp.centroid[1]) + std::fabs(c[2] - mp.centroid[2]);
  double scale = std::cbrt(v_cgal) + std::fabs(c[0]) + std::fabs(c[1]) + std::fabs(c[2]);
  bool ok = rel(mp.volume, v_cgal) < 1e-12 && rel(mp.area, a_cgal) < 1e-12 && dc < 1e-12 * scale;
  std::printf("%s %-28s faces %7zu  volume %.15g (CGAL %.15g, rel %.1e)  area %.15g (CGAL %.15g, rel %.1e)  "
              "centroid diff %.1e\n",
              ok ? "ok  " : "FAIL", name.c_str(), m.face_count(), mp.volume, v_cgal, rel(mp.volume, v_cgal), mp.area,
              a_cgal, rel(mp.area, a_cgal), dc);
  if (!ok) failures++;
}

// A torus far from the origin, built as flat arrays.
static grainkit::Mesh torus(int n, int k, double R, double r, double offset) {
  std::vector<double> v;
  std::vector<std::uint32_t> f;
  const double pi = 3.141592653589793;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      double u = 2 * pi * i / n, w = 2 * pi * j / k;
      v.insert(v.end(), {(R + r * std::cos(w)) * std::cos(u) + offset, (R + r * std::cos(w)) * std::sin(u) - offset,
                         r * std::sin(w) + 0.5 * offset});
    }
  auto id = [&](int i, int j) { return std::uint32_t((i % n) * k + (j % k)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      f.insert(f.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.insert(f.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return grainkit::Mesh(v, f);
}

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  std::string dir = argv[1];
  for (const char* name : {"meshlab_sphere_bin.ply", "trimesh_capsule.stl", "trimesh_box.stl"})
    compare(name, grainkit::Mesh::read(dir + "/" + name));
  compare("torus 200x100", torus(200, 100, 3.0, 1.0, 0.0));
  compare("torus far from origin", torus(64, 32, 3.0, 1.0, 1e4));
  // Convex hulls of random clouds are closed meshes with irregular triangles.
  compare("hull of 20000 random points", grainkit::Cloud(random_cube(20000, 5)).convex_hull());
  compare("hull of 20000 sphere points", grainkit::Cloud(random_sphere(20000, 6)).convex_hull());
  if (failures) {
    std::fprintf(stderr, "cgal_mass: %d failure(s)\n", failures);
    return 1;
  }
  std::printf("cgal_mass: grainkit matches CGAL PMP on all meshes\n");
  return 0;
}
