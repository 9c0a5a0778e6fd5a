// The whole chain from C++ in one call, as `grainkit pipeline` runs it: closed grain meshes
// → surfaces in their principal frames → POD → generated grains → descriptors and the KS
// table → the meshing chain → the compression test; then the run's numbers, the KS table,
// the warnings and the LMGC90 deck of the DEM's initial state.
//   pipeline_to_deck OUT_DIR MESH...        (exit status 1 on failure)
#include <grainkit.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s OUT_DIR MESH MESH MESH...\n", argv[0]);
    return 2;
  }
  try {
    std::vector<grainkit::Mesh> surfaces;
    for (int i = 2; i < argc; ++i) surfaces.push_back(grainkit::Mesh::read(argv[i]));

    gk_pipeline_options o = grainkit::Pipeline::options();
    o.directions = 400;
    o.generated = 16;
    o.dem_grains = 16;
    o.compare_generators = 0;
    o.compression.progress_every = 2000;
    const char* stages[] = {"surfaces", "POD", "generation", "descriptors", "generators", "meshing", "DEM"};
    const grainkit::Pipeline run = grainkit::Pipeline::run({}, surfaces, o, [&](const gk_pipeline_event& e) {
      if (e.step == 0)
        std::printf("[%s] %zu items\n", stages[e.stage], e.items);
      else
        std::printf("  step %llu, t %.2f s\n", static_cast<unsigned long long>(e.step), e.time);
      return false;
    });

    const gk_pipeline_result r = run.result();
    const gk_compression_result& c = r.compression;
    std::printf("%zu grains -> POD (delta1 %.3f, k = %zu, eps %.4f) -> %zu generated -> %zu DEM grains: rho %.3f, "
                "z1 %.2f, %s at t = %.3f s\n",
                r.grains, r.delta1, r.modes, r.epsilon_k, r.generated, r.dem_grains, c.last.solid_fraction,
                c.last.z[0], c.equilibrium ? "equilibrium" : "time limit", c.time);
    for (const gk_ks_row& row : run.ks()) std::printf("  KS %-12s D %.3f p %.3f\n", row.descriptor, row.statistic, row.pvalue);
    for (const std::string& w : run.warnings()) std::printf("  warning: %s\n", w.c_str());

    const std::string datbox = std::string(argv[1]) + "/DATBOX";
    run.export_lmgc90(datbox);
    std::ifstream bodies(datbox + "/BODIES.DAT");
    std::size_t count = 0;
    for (std::string line; std::getline(bodies, line);) count += line.rfind("$bdyty", 0) == 0;
    std::printf("LMGC90 deck: %zu bodies in %s\n", count, datbox.c_str());
    // The deck holds every DEM grain and the two plates; the run reached equilibrium.
    if (count != r.dem_grains + 2 || !c.equilibrium || run.meshes(GK_PIPELINE_DEM_GRAINS).size() != r.dem_grains)
      return 1;
  } catch (const grainkit::error& e) {
    std::fprintf(stderr, "grainkit: %s\n", e.what());
    return 1;
  }
  return 0;
}
