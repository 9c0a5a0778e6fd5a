// Benchmark (not a test): grainkit against CGAL in one run, same inputs, best of 3.
//   mass properties of a 1M-face mesh vs CGAL PMP::volume + PMP::area
//   convex hull of 1e6 random points and of 1e6 points on a sphere vs CGAL::convex_hull_3
//   3D Delaunay of 1e6 random points and of a 300,000-point scan-like cloud vs
//   CGAL::Delaunay_triangulation_3 (EPICK), both single-threaded, one run each
//   optimal alpha-shape of the scan-like cloud vs Alpha_shape_3 + find_optimal_alpha(1)
//   with a scan file argument, 3D Delaunay of its points as well
// Prints times and ratios (CGAL time / grainkit time: > 1 means grainkit is faster).
#include "cgal_common.hpp"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Alpha_shape_3.h>
#include <CGAL/Alpha_shape_cell_base_3.h>
#include <CGAL/Alpha_shape_vertex_base_3.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/convex_hull_3.h>

#include <chrono>
#include <functional>

namespace PMP = CGAL::Polygon_mesh_processing;
using Point = EPICK::Point_3;

static double best_of_3(const std::function<void()>& f) {
  double best = 1e300;
  for (int i = 0; i < 3; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

static void row(const char* what, double gk, double cgal) {
  std::printf("%-52s grainkit %8.3f s   CGAL %8.3f s   CGAL/grainkit %6.2fx\n", what, gk, cgal, cgal / gk);
}

// Single-threaded Delaunay of the same points by both, one run each.
static void delaunay_row(const char* what, const std::vector<double>& xyz) {
  std::vector<Point> pts;
  for (std::size_t i = 0; i < xyz.size(); i += 3) pts.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  std::size_t gt = 0, ct = 0;
  gk_cloud* cloud = nullptr;
  gk_cloud_from_arrays(xyz.data(), xyz.size() / 3, &cloud);
  auto t0 = std::chrono::steady_clock::now();
  gk_delaunay* g = nullptr;
  gk_delaunay_new(cloud, &g);
  gk_delaunay_counts(g, nullptr, &gt, nullptr);
  double tg = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  gk_delaunay_free(g);
  gk_cloud_free(cloud);
  t0 = std::chrono::steady_clock::now();
  CGAL::Delaunay_triangulation_3<EPICK> dt(pts.begin(), pts.end());
  ct = dt.number_of_finite_cells();
  double tc = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("Delaunay tetrahedra: grainkit %zu, CGAL %zu\n", gt, ct);
  row(what, tg, tc);
}

// Optional argument: a scan file (e.g. a grain of `grainkit synth --points 300000`) to
// triangulate as well.
int main(int argc, char** argv) {
  const char* scan_file = argc > 1 ? argv[1] : nullptr;
  // Torus with 1000 x 500 x 2 = 1,000,000 faces.
  const int n = 1000, k = 500;
  std::vector<double> v;
  std::vector<std::uint32_t> f;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      double u = 2 * M_PI * i / n, w = 2 * M_PI * j / k;
      v.insert(v.end(), {(3 + std::cos(w)) * std::cos(u), (3 + std::cos(w)) * std::sin(u), std::sin(w)});
    }
  auto id = [&](int i, int j) { return std::uint32_t((i % n) * k + (j % k)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      f.insert(f.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  grainkit::Mesh mesh(v, f);
  CGAL::Surface_mesh<Point> sm = to_cgal<EPICK>(mesh);
  double vg = 0, vc = 0;
  double t_gk = best_of_3([&] { vg = mesh.mass_properties().volume; });
  double t_cg = best_of_3([&] { vc = PMP::volume(sm) + 0 * PMP::area(sm); (void)PMP::area(sm); });
  std::printf("mesh: %zu faces, volume grainkit %.12g, CGAL %.12g\n", mesh.face_count(), vg, vc);
  row("mass properties, 1M faces (grainkit: checked + full)", t_gk, t_cg);
  double t_gk_b = best_of_3([&] { grainkit::Mesh m(v, f); vg = m.mass_properties().volume; });
  double t_cg_b = best_of_3([&] {
    CGAL::Surface_mesh<Point> s;
    std::vector<CGAL::Surface_mesh<Point>::Vertex_index> vid;
    for (std::size_t i = 0; i < v.size(); i += 3) vid.push_back(s.add_vertex(Point(v[i], v[i + 1], v[i + 2])));
    for (std::size_t i = 0; i < f.size(); i += 3) s.add_face(vid[f[i]], vid[f[i + 1]], vid[f[i + 2]]);
    vc = PMP::volume(s);
    (void)PMP::area(s);
  });
  row("  from flat arrays (build mesh + volume + area)", t_gk_b, t_cg_b);

  for (int which = 0; which < 2; ++which) {
    auto xyz = which == 0 ? random_cube(1000000, 42) : random_sphere(1000000, 43);
    std::vector<Point> pts;
    for (std::size_t i = 0; i < xyz.size(); i += 3) pts.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
    std::size_t hv = 0, cv = 0;
    double tg = best_of_3([&] { hv = grainkit::Cloud(xyz).convex_hull().vertex_count(); });
    double tc = best_of_3([&] {
      CGAL::Surface_mesh<Point> ch;
      CGAL::convex_hull_3(pts.begin(), pts.end(), ch);
      cv = ch.number_of_vertices();
    });
    std::printf("hull vertices: grainkit %zu, CGAL %zu\n", hv, cv);
    row(which == 0 ? "convex hull, 1e6 random points in a cube" : "convex hull, 1e6 points on a sphere", tg, tc);
  }
  {
    std::mt19937_64 r(8);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::vector<double> scan;
    for (int i = 0; i < 300000; ++i) {
      double x = gauss(r), y = gauss(r), z = gauss(r), l = std::sqrt(x * x + y * y + z * z);
      scan.insert(scan.end(), {15 * x / l + 0.05 * gauss(r), 12 * y / l + 0.05 * gauss(r), 10 * z / l + 0.05 * gauss(r)});
    }
    delaunay_row("3D Delaunay, 1e6 random points", random_cube(1000000, 44));
    delaunay_row("3D Delaunay, 300,000-point scan-like cloud", scan);
    if (scan_file != nullptr) {
      gk_cloud* c = nullptr;
      std::size_t n = 0;
      if (gk_cloud_read(scan_file, &c) != GK_OK || gk_cloud_point_count(c, &n) != GK_OK) {
        std::printf("cannot read %s: %s\n", scan_file, gk_last_error());
        return 1;
      }
      std::vector<double> xyz(3 * n);
      gk_cloud_get_points(c, xyz.data(), xyz.size(), &n);
      gk_cloud_free(c);
      std::string what = "3D Delaunay, " + std::to_string(n / 3) + "-point synthetic scan";
      delaunay_row(what.c_str(), xyz);
    }
    // Optimal alpha-shape boundary of the scan-like cloud (Delaunay included on both sides).
    gk_cloud* cloud = nullptr;
    gk_cloud_from_arrays(scan.data(), scan.size() / 3, &cloud);
    double ag = 0;
    std::size_t gf = 0;
    auto t0 = std::chrono::steady_clock::now();
    gk_mesh* m = nullptr;
    gk_alpha_shape_regular_facets(cloud, 0.0, &m, &ag);
    gk_mesh_face_count(m, &gf);
    double tg = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    gk_mesh_free(m);
    gk_cloud_free(cloud);
    using AVb = CGAL::Alpha_shape_vertex_base_3<EPICK>;
    using AFb = CGAL::Alpha_shape_cell_base_3<EPICK>;
    using ATds = CGAL::Triangulation_data_structure_3<AVb, AFb>;
    using AS = CGAL::Alpha_shape_3<CGAL::Delaunay_triangulation_3<EPICK, ATds>>;
    std::vector<Point> pts;
    for (std::size_t i = 0; i < scan.size(); i += 3) pts.emplace_back(scan[i], scan[i + 1], scan[i + 2]);
    t0 = std::chrono::steady_clock::now();
    AS as(pts.begin(), pts.end(), 0, AS::REGULARIZED);
    double ac = *as.find_optimal_alpha(1);
    as.set_alpha(ac);
    std::vector<AS::Facet> facets;
    as.get_alpha_shape_facets(std::back_inserter(facets), AS::REGULAR);
    double tc = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("optimal alpha: grainkit %.10g (%zu facets), CGAL %.10g (%zu facets)\n", ag, gf, ac, facets.size());
    row("optimal alpha-shape, 300,000-point scan-like cloud", tg, tc);
  }
  return 0;
}
