// α-shapes: grainkit's regularized boundary facets and optimal α against CGAL::Alpha_shape_3
// (REGULARIZED, EPICK): same optimal α for one component (find_optimal_alpha(1)) and the same
// REGULAR facets, as sets of point triples, at that α and at a larger one; on random points,
// points in a ball, a noisy ellipsoid surface, noisy samples of a box's faces (faceted, like
// a scan of a grain) and a cube lattice.
#include "cgal_common.hpp"

#include <CGAL/Alpha_shape_3.h>
#include <CGAL/Alpha_shape_cell_base_3.h>
#include <CGAL/Alpha_shape_vertex_base_3.h>
#include <CGAL/Delaunay_triangulation_3.h>

#include <algorithm>
#include <array>
#include <set>
#include <string>

using Vb = CGAL::Alpha_shape_vertex_base_3<EPICK>;
using Fb = CGAL::Alpha_shape_cell_base_3<EPICK>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Fb>;
using DT = CGAL::Delaunay_triangulation_3<EPICK, Tds>;
using AS = CGAL::Alpha_shape_3<DT>;
using P3 = std::array<double, 3>;
using Tri = std::array<P3, 3>;

static int failures = 0;

// Our raw REGULAR facets (as point triples); also checks that the resolved boundary
// (gk_alpha_shape) is a closed oriented manifold with at least as many faces.
static std::set<Tri> ours(const std::vector<double>& xyz, double alpha, double* used) {
  gk_cloud* c = nullptr;
  gk_mesh* m = nullptr;
  gk_mesh* resolved = nullptr;
  std::set<Tri> out;
  if (gk_cloud_from_arrays(xyz.data(), xyz.size() / 3, &c) != GK_OK ||
      gk_alpha_shape_regular_facets(c, alpha, &m, used) != GK_OK ||
      gk_alpha_shape(c, alpha, &resolved, nullptr) != GK_OK) {
    std::printf("grainkit failed: %s\n", gk_last_error());
    ++failures;
    gk_cloud_free(c);
    return out;
  }
  grainkit::Mesh mesh(m), surface(resolved);
  gk_mesh_check_result rep;
  std::size_t nf = surface.faces().size() / 3;
  if (gk_mesh_check(resolved, &rep) != GK_OK || !rep.closed || !rep.manifold || !rep.oriented ||
      nf < mesh.faces().size() / 3) {
    std::printf("FAIL resolved boundary not a closed oriented manifold (%zu faces)\n", nf);
    ++failures;
  }
  auto v = mesh.vertices();
  auto f = mesh.faces();
  for (std::size_t i = 0; i < f.size(); i += 3) {
    Tri t;
    for (int k = 0; k < 3; ++k) t[k] = {v[3 * f[i + k]], v[3 * f[i + k] + 1], v[3 * f[i + k] + 2]};
    std::sort(t.begin(), t.end());
    out.insert(t);
  }
  gk_cloud_free(c);
  return out;
}

static std::set<Tri> theirs(AS& as) {
  std::vector<AS::Facet> facets;
  as.get_alpha_shape_facets(std::back_inserter(facets), AS::REGULAR);
  std::set<Tri> out;
  for (auto& fc : facets) {
    Tri t;
    int k = 0;
    for (int i = 0; i < 4; ++i)
      if (i != fc.second) {
        const auto& p = fc.first->vertex(i)->point();
        t[k++] = {p.x(), p.y(), p.z()};
      }
    std::sort(t.begin(), t.end());
    out.insert(t);
  }
  return out;
}

static void compare(const std::string& name, const std::vector<double>& xyz) {
  std::vector<EPICK::Point_3> pts;
  for (std::size_t i = 0; i < xyz.size(); i += 3) pts.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  AS as(pts.begin(), pts.end(), 0, AS::REGULARIZED);
  double cgal_opt = *as.find_optimal_alpha(1);
  double gk_opt = 0;
  auto mine = ours(xyz, 0.0, &gk_opt);
  as.set_alpha(cgal_opt);
  auto cg = theirs(as);
  bool ok_alpha = std::fabs(gk_opt - cgal_opt) <= 1e-12 * cgal_opt;
  bool ok_facets = mine == cg;
  std::printf("%s %s: optimal alpha grainkit %.17g CGAL %.17g; facets %zu vs %zu\n",
              ok_alpha && ok_facets ? "ok  " : "FAIL", name.c_str(), gk_opt, cgal_opt, mine.size(), cg.size());
  if (!ok_alpha || !ok_facets) ++failures;
  // A larger α between spectrum values: four times the optimum, nudged off any cell's α.
  double a = 4 * cgal_opt * (1 + 1e-9);
  as.set_alpha(a);
  auto cg2 = theirs(as);
  auto mine2 = ours(xyz, a, nullptr);
  bool ok2 = mine2 == cg2;
  std::printf("%s %s: alpha %.6g facets %zu vs %zu\n", ok2 ? "ok  " : "FAIL", name.c_str(), a, mine2.size(), cg2.size());
  if (!ok2) ++failures;
}

int main() {
  compare("random cube", random_cube(3000, 21));
  std::mt19937_64 r(22);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> ell, ball;
  for (int i = 0; i < 5000; ++i) {
    double x = gauss(r), y = gauss(r), z = gauss(r), l = std::sqrt(x * x + y * y + z * z);
    ell.insert(ell.end(), {3 * x / l + 0.01 * gauss(r), 2 * y / l + 0.01 * gauss(r), z / l + 0.01 * gauss(r)});
  }
  compare("noisy ellipsoid surface", ell);
  auto cube = random_cube(6000, 23);
  for (std::size_t i = 0; i < cube.size(); i += 3)
    if (cube[i] * cube[i] + cube[i + 1] * cube[i + 1] + cube[i + 2] * cube[i + 2] < 1)
      ball.insert(ball.end(), {cube[i], cube[i + 1], cube[i + 2]});
  compare("ball", ball);
  // A faceted scan-like set: noisy samples of a 3 x 2 x 1 box's faces (a synthetic grain's
  // flat faces and sharp edges).
  std::vector<double> box;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double size[3] = {3, 2, 1};
  for (int i = 0; i < 6000; ++i) {
    int face = i % 6, axis = face / 2;
    double p[3];
    for (int k = 0; k < 3; ++k) p[k] = size[k] * u(r);
    p[axis] = (face % 2) * size[axis];
    for (int k = 0; k < 3; ++k) p[k] += 0.005 * gauss(r);
    box.insert(box.end(), {p[0], p[1], p[2]});
  }
  compare("noisy box faces", box);
  std::vector<double> lattice;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) lattice.insert(lattice.end(), {double(i), double(j), double(k)});
  compare("cube lattice 6^3", lattice);
  if (failures) std::printf("%d failure(s)\n", failures);
  return failures ? 1 : 0;
}
