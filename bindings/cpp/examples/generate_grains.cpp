// A POD shape model of a population and new grains from it: radii of 60 random ellipsoids
// along 400 isotropic directions, the POD, ε(k), then COUNT grains from the covariance-
// preserving kernel density estimate, written as PLY meshes.
//   generate_grains OUT_DIR [COUNT]        (exit status 1 on failure)
#include <grainkit.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [COUNT]\n", argv[0]);
    return 2;
  }
  const std::string out = argv[1];
  const std::size_t count = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 10;
  try {
    const std::size_t n = 60, d = 400;
    auto [dirs, weights] = grainkit::sphere_directions(d);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.85, 1.15);
    std::vector<double> radii(n * d);
    double mean_volume = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = 15 * u(rng), b = 12 * u(rng), c = 9 * u(rng);
      mean_volume += 4.0 / 3.0 * M_PI * a * b * c / n;
      for (std::size_t j = 0; j < d; ++j) {
        const double* x = &dirs[3 * j];
        radii[i * d + j] = 1 / std::sqrt(x[0] * x[0] / (a * a) + x[1] * x[1] / (b * b) + x[2] * x[2] / (c * c));
      }
    }
    grainkit::PodModel model(radii, n, dirs, weights);
    std::printf("POD of %zu grains x %zu directions: eps(1) = %.3f, eps(3) = %.4f, eps(10) = %.2e\n", n, d,
                model.epsilon(1), model.epsilon(3), model.epsilon(10));

    gk_sampler_options o{};
    grainkit::check(gk_sampler_options_default(&o));
    o.modes = 10;
    grainkit::Sampler sampler(model, 42, &o);
    const std::vector<double> grains = sampler.draw(0, count);
    double volume = 0;
    for (std::size_t i = 0; i < count; ++i) {
      std::vector<double> r(grains.begin() + i * d, grains.begin() + (i + 1) * d);
      grainkit::Mesh m = model.mesh(r);
      m.write(out + "/generated_" + std::to_string(i) + ".ply");
      volume += m.mass_properties().volume / count;
    }
    std::printf("%zu grains -> %s/generated_*.ply, mean volume %.1f (population %.1f)\n", count, out.c_str(),
                volume, mean_volume);
    // Grain i is the same whichever range draws it.
    const std::vector<double> again = sampler.draw(count - 1, 1);
    bool same = true;
    for (std::size_t j = 0; j < d; ++j) same = same && again[j] == grains[(count - 1) * d + j];
    return same && std::abs(volume / mean_volume - 1) < 0.15 ? 0 : 1;
  } catch (const grainkit::error& e) {
    std::fprintf(stderr, "grainkit: %s\n", e.what());
    return 1;
  }
}
