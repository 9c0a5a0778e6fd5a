// Ouhbi et al. (2017)'s compression test of grain meshes from C++: each mesh made a DEM polyhedron
// (hull decimated to 100 faces, convex, metres), the cell sized to the grains, the
// circumscribed spheres deposited, the upper plate pushed to equilibrium; progress every
// 1000 steps, then the packing's statistics (Ouhbi et al. 2017, Table 3's columns).
//   compress_sample MESH...        (exit status 1 on failure)
#include <grainkit.hpp>

#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH...\n", argv[0]);
    return 2;
  }
  try {
    std::vector<grainkit::Polyhedron> grains;
    for (int i = 1; i < argc; ++i) grains.push_back(grainkit::Polyhedron::prepare(grainkit::Mesh::read(argv[i])));

    gk_compression_options o = grainkit::compression_options();
    o.progress_every = 1000;
    const gk_compression_result r = grainkit::compress(grains, o, [](const gk_compression_sample& s) {
      std::printf("  step %6llu  t %.3f s  rho %.3f  K %.2e  plates %.1f / %.1f N\n",
                  static_cast<unsigned long long>(s.step), s.time, s.solid_fraction, s.kinetic_ratio,
                  s.bottom_force, s.top_force);
      return false;
    });
    std::printf("%zu grains, mu = %.1f, cell %.4f m, F0 = %.1f N: %s at t = %.3f s (%llu steps, %.1f s)\n",
                r.grains, o.friction, r.section, r.force, r.equilibrium ? "equilibrium" : "time limit", r.time,
                static_cast<unsigned long long>(r.steps), r.compression_seconds);
    std::printf("rho %.3f  z1 %.2f  z2 %.2f  z3 %.2f  x0 %.1f %% (over the last 0.02 s: x0 %.1f %%)\n",
                r.last.solid_fraction, r.last.z[0], r.last.z[1], r.last.z[2], 100 * r.last.rattler_fraction,
                100 * r.window.rattler_fraction);
    std::printf("plates %.2f / %.2f N; energy audit: excess %.2e J of a %.2e J budget\n", r.wall_forces[0],
                r.wall_forces[1], r.energy_excess, r.energy_budget);

    // A callback that asks to stop ends the run with GK_ERR_CANCELLED.
    o.progress_every = 10;
    gk_status cancelled = GK_OK;
    try {
      grainkit::compress(grains, o, [](const gk_compression_sample& s) { return s.step >= 20; });
    } catch (const grainkit::error& e) {
      cancelled = e.status();
    }
    std::printf("a callback returning true at step 20: %s\n", gk_status_name(cancelled));

    const double tol = 0.02 * r.force;
    const bool ok = r.equilibrium && r.last.solid_fraction > 0.4 && r.last.solid_fraction < 0.7 &&
                    r.wall_forces[0] > r.force - tol && r.wall_forces[0] < r.force + tol &&
                    r.energy_excess <= 1e-9 * r.energy_budget && cancelled == GK_ERR_CANCELLED;
    return ok ? 0 : 1;
  } catch (const grainkit::error& e) {
    std::fprintf(stderr, "grainkit: %s\n", e.what());
    return 1;
  }
}
