// Grain meshes to an LMGC90 deck of new grains: the meshes' radii along 400 isotropic
// directions of their principal frames, the POD shape model, COUNT new grains from its
// covariance-preserving kernel density estimate, each made a DEM polyhedron (hull decimated
// to 100 faces, convex, metres), and Ouhbi et al.'s compression sample of them written as an
// LMGC90 DATBOX with command.py and gen_sample.py beside it.
//   grains_to_lmgc90 MESH... OUT_DIR        (exit status 1 on failure)
#include <grainkit.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s MESH... OUT_DIR (at least two meshes)\n", argv[0]);
    return 2;
  }
  const std::string out = argv[argc - 1];
  try {
    const std::size_t d = 400, n = static_cast<std::size_t>(argc - 2), count = 2 * n;
    auto [dirs, weights] = grainkit::sphere_directions(d);
    std::vector<double> radii(n * d);
    for (std::size_t i = 0; i < n; ++i) {
      grainkit::Mesh m = grainkit::Mesh::read(argv[i + 1]);
      grainkit::check(gk_mesh_principal_radii(m.get(), dirs.data(), d, &radii[i * d], nullptr));
    }
    grainkit::PodModel model(radii, n, dirs, weights);
    std::printf("POD of %zu grains x %zu directions: eps(1) = %.3f, eps(10) = %.2e\n", n, d, model.epsilon(1),
                model.epsilon(10));

    gk_sampler_options so{};
    grainkit::check(gk_sampler_options_default(&so));
    so.modes = 10;
    grainkit::Sampler sampler(model, 7, &so);
    const std::vector<double> drawn = sampler.draw(0, count);
    std::vector<grainkit::Polyhedron> grains;
    for (std::size_t i = 0; i < count; ++i) {
      std::vector<double> r(drawn.begin() + i * d, drawn.begin() + (i + 1) * d);
      grains.push_back(grainkit::Polyhedron::prepare(model.mesh(r)));
    }
    const gk_polyhedron_info first = grains.front().info();
    std::printf("%zu generated grains as DEM polyhedra (the first: %.3g m3, %.4g kg)\n", count, first.volume,
                first.mass);

    const gk_compression_options o = grainkit::compression_options();
    const std::string datbox = out + "/DATBOX";
    grainkit::export_lmgc90(grains, o, datbox);
    bool ok = true;
    for (const char* f : {"/DATBOX/BODIES.DAT", "/DATBOX/DOF.INI", "/DATBOX/DRV_DOF.DAT", "/DATBOX/TACT_BEHAV.DAT",
                          "/command.py", "/gen_sample.py"}) {
      std::ifstream in(out + f);
      ok = ok && in.good();
    }
    // Every grain is an RBDY3 body in BODIES.DAT, the two plates too.
    std::ifstream bodies(datbox + "/BODIES.DAT");
    std::size_t rbdy3 = 0;
    for (std::string line; std::getline(bodies, line);) rbdy3 += line.rfind("$bdyty", 0) == 0;
    std::printf("LMGC90 deck -> %s (%zu bodies; run: cd %s && python3 command.py)\n", datbox.c_str(), rbdy3,
                out.c_str());
    return ok && rbdy3 == count + 2 ? 0 : 1;
  } catch (const grainkit::error& e) {
    std::fprintf(stderr, "grainkit: %s\n", e.what());
    return 1;
  }
}
