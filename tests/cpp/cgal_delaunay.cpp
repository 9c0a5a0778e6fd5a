// 3D Delaunay: grainkit's tetrahedra against CGAL::Delaunay_triangulation_3 (EPICK: exact
// predicates, symbolic perturbation) as sets of input-index quadruples, on random points,
// points on a sphere, a cube lattice (cospherical everywhere), a noisy ellipsoid surface and
// an input with duplicates. Both perturb the same way, so even degenerate inputs must agree.
#include "cgal_common.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <map>
#include <array>
#include <set>
#include <string>

using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, EPICK>;
using Tds = CGAL::Triangulation_data_structure_3<Vb>;
using DT = CGAL::Delaunay_triangulation_3<EPICK, Tds>;
using Quad = std::array<std::uint32_t, 4>;

static int failures = 0;

static void compare(const std::string& name, const std::vector<double>& xyz) {
  std::vector<std::pair<EPICK::Point_3, std::uint32_t>> pts;
  for (std::size_t i = 0; i < xyz.size(); i += 3)
    pts.emplace_back(EPICK::Point_3(xyz[i], xyz[i + 1], xyz[i + 2]), std::uint32_t(i / 3));
  DT dt;
  for (auto& p : pts) dt.insert(p.first);
  // Name CGAL's vertices by the first input index of their point.
  std::map<std::array<double, 3>, std::uint32_t> first;
  for (auto& p : pts) first.emplace(std::array<double, 3>{p.first.x(), p.first.y(), p.first.z()}, p.second);
  std::set<Quad> cgal;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    Quad q;
    for (int i = 0; i < 4; ++i) {
      const auto& p = c->vertex(i)->point();
      q[i] = first.at({p.x(), p.y(), p.z()});
    }
    std::sort(q.begin(), q.end());
    cgal.insert(q);
  }
  gk_cloud* cloud = nullptr;
  gk_delaunay* g = nullptr;
  if (gk_cloud_from_arrays(xyz.data(), xyz.size() / 3, &cloud) != GK_OK || gk_delaunay_new(cloud, &g) != GK_OK) {
    std::printf("FAIL %s: %s\n", name.c_str(), gk_last_error());
    ++failures;
    gk_cloud_free(cloud);
    return;
  }
  std::size_t n = 0, verts = 0, dups = 0;
  gk_delaunay_counts(g, &verts, nullptr, &dups);
  gk_delaunay_get_tetrahedra(g, nullptr, 0, &n);
  std::vector<std::uint32_t> idx(n);
  gk_delaunay_get_tetrahedra(g, idx.data(), n, &n);
  std::set<Quad> ours;
  for (std::size_t i = 0; i < n; i += 4) {
    Quad q = {idx[i], idx[i + 1], idx[i + 2], idx[i + 3]};
    std::sort(q.begin(), q.end());
    ours.insert(q);
  }
  bool ok = ours == cgal && verts == dt.number_of_vertices();
  std::printf("%s %s: %zu points, %zu vertices (%zu duplicates), tetrahedra grainkit %zu, CGAL %zu\n",
              ok ? "ok  " : "FAIL", name.c_str(), xyz.size() / 3, verts, dups, ours.size(), cgal.size());
  if (!ok) ++failures;
  gk_delaunay_free(g);
  gk_cloud_free(cloud);
}

int main() {
  compare("random cube", random_cube(20000, 5));
  compare("sphere", random_sphere(5000, 6));
  std::vector<double> lattice;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j)
      for (int k = 0; k < 7; ++k) lattice.insert(lattice.end(), {double(i), double(j), double(k)});
  compare("cube lattice 7^3", lattice);
  // A noisy 3 x 2 x 1 ellipsoid surface, like a scan.
  std::mt19937_64 r(8);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> ell;
  for (int i = 0; i < 20000; ++i) {
    double x = gauss(r), y = gauss(r), z = gauss(r), l = std::sqrt(x * x + y * y + z * z);
    ell.insert(ell.end(), {3 * x / l + 0.01 * gauss(r), 2 * y / l + 0.01 * gauss(r), z / l + 0.01 * gauss(r)});
  }
  compare("noisy ellipsoid surface", ell);
  auto dup = random_cube(2000, 9);
  dup.insert(dup.end(), dup.begin(), dup.begin() + 300);
  compare("random with 100 duplicates", dup);
  if (failures) std::printf("%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
