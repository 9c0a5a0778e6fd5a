// Benchmark (not a test): grainkit's quadric edge collapse (default: with its fit; and
// MeshLab's algorithm alone, fit 0) against OpenMesh's DecimaterT + ModQuadricT, in process,
// best of three runs each. Prints one JSON object per (mesh, target) with seconds and the
// symmetric Hausdorff error relative to the diagonal (grainkit's sampler, 20,000 face
// samples). benches/decimate.py adds pymeshlab and prints the ratios.
// Usage: bench_decimate TARGETS(comma list) MESH...
#include <grainkit.hpp>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;
using Clock = std::chrono::steady_clock;

static double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s TARGETS MESH...\n", argv[0]);
    return 2;
  }
  std::vector<std::size_t> targets;
  std::stringstream ss(argv[1]);
  for (std::string t; std::getline(ss, t, ',');) targets.push_back(std::stoul(t));
  for (int a = 2; a < argc; ++a) {
    grainkit::Mesh dense = grainkit::Mesh::read(argv[a]);
    auto v = dense.vertices();
    auto f = dense.faces();
    for (std::size_t target : targets) {
      double best[3] = {1e30, 1e30, 1e30};
      double err[3] = {0, 0, 0};
      for (int rep = 0; rep < 3; ++rep) {
        for (int k = 0; k < 2; ++k) {
          gk_decimate_options o{};
          grainkit::check(gk_decimate_options_default(&o));
          o.target_faces = target;
          o.preserve_topology = true;
          if (k == 1) o.fit_iterations = 0;
          auto t0 = Clock::now();
          grainkit::Mesh out = dense.decimate(target, &o);
          best[k] = std::min(best[k], seconds_since(t0));
          auto h = out.hausdorff(dense, 20000, 1);
          err[k] = h.symmetric / h.diagonal;
        }
        // OpenMesh: building its mesh is part of its work, as reading ours is of ours.
        auto t0 = Clock::now();
        OMesh om;
        std::vector<OMesh::VertexHandle> vh;
        vh.reserve(v.size() / 3);
        for (std::size_t i = 0; i < v.size(); i += 3) vh.push_back(om.add_vertex(OMesh::Point(v[i], v[i + 1], v[i + 2])));
        for (std::size_t i = 0; i < f.size(); i += 3) om.add_face(vh[f[i]], vh[f[i + 1]], vh[f[i + 2]]);
        OpenMesh::Decimater::DecimaterT<OMesh> dec(om);
        OpenMesh::Decimater::ModQuadricT<OMesh>::Handle hq;
        dec.add(hq);
        dec.module(hq).unset_max_err();
        dec.initialize();
        dec.decimate_to_faces(0, target);
        om.garbage_collection();
        best[2] = std::min(best[2], seconds_since(t0));
        std::vector<double> xyz;
        for (auto vv : om.vertices()) {
          auto p = om.point(vv);
          xyz.insert(xyz.end(), {p[0], p[1], p[2]});
        }
        std::vector<std::uint32_t> tri;
        for (auto ff : om.faces())
          for (auto vv : om.fv_range(ff)) tri.push_back(static_cast<std::uint32_t>(vv.idx()));
        auto h = grainkit::Mesh(xyz, tri).hausdorff(dense, 20000, 1);
        err[2] = h.symmetric / h.diagonal;
      }
      std::printf(
          "{\"mesh\": \"%s\", \"faces_in\": %zu, \"target\": %zu, \"grainkit_s\": %.6f, \"grainkit_err\": %.6f, "
          "\"grainkit_nofit_s\": %.6f, \"grainkit_nofit_err\": %.6f, \"openmesh_s\": %.6f, \"openmesh_err\": %.6f}\n",
          argv[a], f.size() / 3, target, best[0], err[0], best[1], err[1], best[2], err[2]);
      std::fflush(stdout);
    }
  }
  return 0;
}
