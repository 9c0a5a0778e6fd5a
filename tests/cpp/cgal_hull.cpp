// Convex hull: grainkit against CGAL::convex_hull_3 on random points, points on a sphere, a
// cube lattice and an ellipsoid surface: the same extreme points, the same volume (1e-12).
#include "cgal_common.hpp"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <set>
#include <string>

namespace PMP = CGAL::Polygon_mesh_processing;
using Point = EPICK::Point_3;

static int failures = 0;

static void compare(const std::string& name, const std::vector<double>& xyz) {
  std::vector<Point> pts;
  for (std::size_t i = 0; i < xyz.size(); i += 3) pts.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  CGAL::Surface_mesh<Point> ch;
  CGAL::convex_hull_3(pts.begin(), pts.end(), ch);
  std::set<std::array<double, 3>> cgal_set;
  for (auto v : ch.vertices()) {
    const Point& p = ch.point(v);
    cgal_set.insert({p.x(), p.y(), p.z()});
  }
  grainkit::Mesh hull = grainkit::Cloud(xyz).convex_hull();
  std::set<std::array<double, 3>> gk_set;
  auto hv = hull.vertices();
  for (std::size_t i = 0; i < hv.size(); i += 3) gk_set.insert({hv[i], hv[i + 1], hv[i + 2]});
  // Volumes with the exact kernel on both hulls.
  CGAL::Surface_mesh<EXACT::Point_3> che;
  std::vector<CGAL::Surface_mesh<EXACT::Point_3>::Vertex_index> map(ch.number_of_vertices());
  for (auto v : ch.vertices()) map[v.idx()] = che.add_vertex(EXACT::Point_3(ch.point(v).x(), ch.point(v).y(), ch.point(v).z()));
  for (auto f : ch.faces()) {
    std::vector<CGAL::Surface_mesh<EXACT::Point_3>::Vertex_index> vs;
    for (auto v : CGAL::vertices_around_face(ch.halfedge(f), ch)) vs.push_back(map[v.idx()]);
    che.add_face(vs);
  }
  double v_cgal = CGAL::to_double(PMP::volume(che));
  double v_gk = hull.mass_properties().volume;
  auto rep = hull.report();
  bool ok = gk_set == cgal_set && rel(v_gk, v_cgal) < 1e-12 && rep.closed && rep.oriented && rep.genus == 0;
  std::printf("%s %-32s points %8zu  extreme: grainkit %6zu, CGAL %6zu, same set %s  volume rel diff %.1e\n",
              ok ? "ok  " : "FAIL", name.c_str(), xyz.size() / 3, gk_set.size(), cgal_set.size(),
              gk_set == cgal_set ? "yes" : "NO", rel(v_gk, v_cgal));
  if (!ok) failures++;
}

int main() {
  compare("random points in a cube", random_cube(100000, 1));
  compare("random points on a sphere", random_sphere(20000, 2));
  std::vector<double> lattice;
  for (int i = 0; i <= 9; ++i)
    for (int j = 0; j <= 9; ++j)
      for (int k = 0; k <= 9; ++k) lattice.insert(lattice.end(), {i * 0.1, j * 0.1, k * 0.1});
  compare("cube lattice 10^3", lattice);
  std::vector<double> ell;
  const double pi = 3.141592653589793;
  for (int i = 1; i < 60; ++i)
    for (int j = 0; j < 120; ++j) {
      double t = pi * i / 60, p = 2 * pi * j / 120;
      ell.insert(ell.end(), {14.8 * std::sin(t) * std::cos(p), 12.85 * std::sin(t) * std::sin(p), 10.8 * std::cos(t)});
    }
  ell.insert(ell.end(), {0, 0, 10.8, 0, 0, -10.8});
  compare("ellipsoid surface (L,I,S of Ouhbi et al. (2017))", ell);
  if (failures) {
    std::fprintf(stderr, "cgal_hull: %d failure(s)\n", failures);
    return 1;
  }
  std::printf("cgal_hull: grainkit matches CGAL convex_hull_3 on all inputs\n");
  return 0;
}
