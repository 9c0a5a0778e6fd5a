// Benchmark helper (not a test): OpenMesh's DecimaterT + ModQuadricT for benches/decimate.py,
// which times every other decimator in Python and measures every output with the same
// error metric. For each mesh and target: the best of REPEATS runs (building OpenMesh's mesh
// from the arrays counts, as every peer is handed the same arrays), the result written to
// OUT_DIR/<mesh stem>_<target>_openmesh.ply, and one JSON line with the seconds and the path.
// Usage: bench_decimate OUT_DIR REPEATS TARGETS(comma list) MESH...
#include "openmesh_convert.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s OUT_DIR REPEATS TARGETS MESH...\n", argv[0]);
    return 2;
  }
  const std::string out_dir = argv[1];
  const int repeats = std::max(1, std::atoi(argv[2]));
  std::vector<std::size_t> targets;
  std::stringstream ss(argv[3]);
  for (std::string t; std::getline(ss, t, ',');) targets.push_back(std::stoul(t));
  for (int a = 4; a < argc; ++a) {
    const std::string path = argv[a];
    std::string stem = path.substr(path.find_last_of('/') + 1);
    stem = stem.substr(0, stem.find_last_of('.'));
    grainkit::Mesh dense = grainkit::Mesh::read(path);
    for (std::size_t target : targets) {
      double best = 1e30;
      OMesh om;
      for (int rep = 0; rep < repeats; ++rep) {
        auto t0 = Clock::now();
        om = openmesh_decimate(dense, target);
        best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
      }
      const std::string out = out_dir + "/" + stem + "_" + std::to_string(target) + "_openmesh.ply";
      from_openmesh(om).write(out);
      std::printf("{\"mesh\": \"%s\", \"target\": %zu, \"seconds\": %.6f, \"faces\": %zu, \"out\": \"%s\"}\n",
                  path.c_str(), target, best, om.n_faces(), out.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
