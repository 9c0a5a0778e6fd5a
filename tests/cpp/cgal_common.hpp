// Shared helpers of the CGAL cross-checks: grainkit meshes to CGAL Surface_mesh, point sets.
#pragma once
#include <grainkit.hpp>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using EPICK = CGAL::Exact_predicates_inexact_constructions_kernel;
// PMP::volume with the exact kernel is the exact volume of the double-precision mesh.
using EXACT = CGAL::Exact_predicates_exact_constructions_kernel;

template <class K>
CGAL::Surface_mesh<typename K::Point_3> to_cgal(const grainkit::Mesh& m) {
  using P = typename K::Point_3;
  CGAL::Surface_mesh<P> sm;
  std::vector<typename CGAL::Surface_mesh<P>::Vertex_index> vid;
  auto v = m.vertices();
  for (std::size_t i = 0; i < v.size(); i += 3) vid.push_back(sm.add_vertex(P(v[i], v[i + 1], v[i + 2])));
  auto f = m.faces();
  for (std::size_t i = 0; i < f.size(); i += 3) sm.add_face(vid[f[i]], vid[f[i + 1]], vid[f[i + 2]]);
  return sm;
}

inline double rel(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

inline std::vector<double> random_cube(std::size_t n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> p(3 * n);
  for (auto& x : p) x = u(g);
  return p;
}

inline std::vector<double> random_sphere(std::size_t n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<double> p(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    double x = N(g), y = N(g), z = N(g), r = std::sqrt(x * x + y * y + z * z);
    p[3 * i] = x / r;
    p[3 * i + 1] = y / r;
    p[3 * i + 2] = z / r;
  }
  return p;
}
