// The C++ wrapper: RAII, move semantics, exceptions carrying gk_last_error(), and distinct
// handles used from several threads at once. Usage: cpp_wrapper DATA_DIR
#include <grainkit.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

static int failures = 0;
#define CHECK(c)                                                              \
  do {                                                                        \
    if (!(c)) {                                                               \
      std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #c); \
      failures++;                                                             \
    }                                                                         \
  } while (0)

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string dir = argv[1];

  grainkit::Mesh box = grainkit::Mesh::read(dir + "/trimesh_box.stl");
  CHECK(box.vertex_count() == 8 && box.face_count() == 12);
  CHECK(std::fabs(box.mass_properties().volume - 3.0) < 1e-12);
  grainkit::Mesh moved = std::move(box);
  CHECK(!box && moved);
  CHECK(moved.report().genus == 0);
  grainkit::Mesh hull = moved.convex_hull();
  CHECK(hull.vertices().size() == 24 && hull.faces().size() == 36);

  // Exceptions carry the status and the message.
  try {
    grainkit::Mesh::read(dir + "/does-not-exist.ply");
    CHECK(false);
  } catch (const grainkit::error& e) {
    CHECK(e.status() == GK_ERR_IO);
    CHECK(std::string(e.what()).find("does-not-exist.ply") != std::string::npos);
  }
  try {
    grainkit::Mesh tri({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
    tri.mass_properties();
    CHECK(false);
  } catch (const grainkit::error& e) {
    CHECK(e.status() == GK_ERR_INVALID_MESH);
    CHECK(std::string(e.what()).find("boundary edges") != std::string::npos);
  }
  try {
    grainkit::Mesh empty;
    empty.face_count();
    CHECK(false);
  } catch (const grainkit::error& e) {
    CHECK(e.status() == GK_ERR_NULL);
  }

  // Repair through the wrapper: an inverted tetrahedron is flipped.
  grainkit::Mesh tet({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2});
  CHECK(tet.report().inverted_components == 1);
  CHECK(tet.repair().flipped_components == 1);
  CHECK(std::fabs(tet.mass_properties().volume - 1.0 / 6.0) < 1e-15);

  // Distinct handles on 8 threads: each reads, hulls and measures its own meshes; each
  // thread's last-error message is its own.
  std::atomic<int> bad{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&, t] {
      for (int it = 0; it < 20; ++it) {
        grainkit::Mesh m = grainkit::Mesh::read(dir + "/meshlab_sphere_bin.ply");
        double v = m.mass_properties().volume;
        double hv = m.convex_hull().mass_properties().volume;
        if (std::fabs(v - hv) > 1e-12 * v) bad++;
        std::string missing = dir + "/missing-" + std::to_string(t) + ".ply";
        gk_mesh* h = nullptr;
        if (gk_mesh_read(missing.c_str(), &h) != GK_ERR_IO || h != nullptr) bad++;
        if (std::string(gk_last_error()).find(missing) == std::string::npos) bad++;
      }
    });
  }
  for (auto& th : threads) th.join();
  CHECK(bad == 0);

  // Scenes: LMGC90's reference deck (its own pre-processor wrote it) run as `dem run` runs it:
  // the upper plate comes to rest where LMGC90 put it (run_golden.out: centre at
  // 0.024999940684864146 m, its contact face 5e-3 m below): grainkit 1.7e-7 m below, 3e-7 allowed.
  {
    const std::string datbox = dir + "/lmgc90-datbox/DATBOX";
    std::uint64_t seen = 0;
    auto run = grainkit::run_lmgc90(datbox, 2000, [&](const gk_lmgc90_sample& s) {
      seen = s.step;
      return false;
    });
    CHECK(seen == 2000 && run.first.steps == 2000 && run.first.energy_excess <= 1e-12);
    CHECK(std::fabs(run.second.wall(1).first[2] + 5e-3 - 0.024999940684864146) < 3e-7);
    grainkit::Scene deck = grainkit::Scene::read_lmgc90(datbox);
    CHECK(deck.grains() == 2 && deck.walls() == 2);
    deck.step(2000);
    CHECK(deck.wall(1).first[2] == run.second.wall(1).first[2]);
    bool stopped = false;
    try {
      grainkit::run_lmgc90(datbox, 100, [](const gk_lmgc90_sample& s) { return s.step >= 3; });
    } catch (const grainkit::error& e) {
      stopped = e.status() == GK_ERR_CANCELLED;
    }
    CHECK(stopped);
    // A cube resting on a fixed floor under gravity carries its weight.
    gk_dem_options p{};
    CHECK(gk_dem_options_default(&p) == GK_OK);
    p.gravity[2] = -9.81;
    grainkit::Scene scene(p);
    const double origin[3] = {0, 0, 0}, up[3] = {0, 0, 1};
    scene.add_wall(origin, up);
    const std::vector<double> xyz = {-0.5, -0.5, -0.5, 0.5, -0.5, -0.5, 0.5, 0.5, -0.5, -0.5, 0.5, -0.5,
                                     -0.5, -0.5, 0.5,  0.5, -0.5, 0.5,  0.5, 0.5, 0.5,  -0.5, 0.5, 0.5};
    const std::vector<std::uint32_t> tri = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                            1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
    grainkit::Polyhedron cube(grainkit::Mesh(xyz, tri), 2000.0);
    scene.add_grain(cube, gk_pose{{0, 0, 0.5 + 1e-4}, {1, 0, 0, 0}});
    scene.step(300);
    const double weight = 2000.0 * 9.81;
    CHECK(std::fabs(scene.wall(0).second - weight) < 1e-6 * weight && scene.contacts() == 1);
    bool not_plates = false;
    try {
      scene.packing();
    } catch (const grainkit::error& e) {
      not_plates = e.status() == GK_ERR_INVALID_ARGUMENT;
    }
    CHECK(not_plates);
  }

  if (failures) {
    std::fprintf(stderr, "cpp_wrapper: %d failure(s)\n", failures);
    return 1;
  }
  std::printf("cpp_wrapper: all checks passed (grainkit %s)\n", grainkit::version().c_str());
  return 0;
}
