// A scanned grain to a DEM body: read a mesh, repair it, describe it, decimate it to a
// face count (Ouhbi et al. 2017: 100), take the convex hull, and rest the polyhedron on a plane.
//   grain_to_dem GRAIN.ply [FACES]        (exit status 1 on failure)
#include <grainkit.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s GRAIN.ply [FACES]\n", argv[0]);
    return 2;
  }
  const std::size_t faces = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 100;
  try {
    grainkit::Mesh grain = grainkit::Mesh::read(argv[1]);
    grain.repair();
    const gk_descriptors d = grain.descriptors();
    std::printf("%s: %zu faces, volume %.4g, sphericity %.3f, convexity %.3f, L/I/S %.3g %.3g %.3g, "
                "%lld large faces\n",
                argv[1], grain.face_count(), d.volume, d.sphericity, d.convexity, d.dims_caliper[0],
                d.dims_caliper[1], d.dims_caliper[2], static_cast<long long>(d.large_faces));

    gk_decimate_result r{};
    grainkit::Mesh coarse = grain.decimate(faces, nullptr, &r);
    grainkit::Mesh hull = coarse.convex_hull();
    const gk_hausdorff_result h = coarse.hausdorff(grain);
    std::printf("decimated to %zu faces (target %zu, Hausdorff %.3g %% of the diagonal), hull %zu faces\n",
                coarse.face_count(), faces, 100 * h.symmetric / h.diagonal, hull.face_count());

    grainkit::Polyhedron body(hull, 2700.0);
    const gk_polyhedron_info info = body.info();
    // Rest it on z = 0, its bounding sphere 1 % of its radius above the plane.
    const gk_pose pose{{0, 0, 1.01 * info.radius}, {1, 0, 0, 0}};
    const double origin[3] = {0, 0, 0}, up[3] = {0, 0, 1};
    const gk_contact c = body.contact_plane(origin, up, pose, 2 * info.radius);
    std::printf("polyhedron: mass %.4g, radius %.4g; on the plane: class %u, %zu points, gap %.4g\n", info.mass,
                info.radius, c.contact_class, c.point_count, c.gap);

    const bool ok = r.reached && coarse.face_count() == faces && hull.report().closed &&
                    c.contact_class != GK_CONTACT_NONE && c.gap >= 0.01 * info.radius - 1e-12;
    return ok ? 0 : 1;
  } catch (const grainkit::error& e) {
    std::fprintf(stderr, "grainkit: %s\n", e.what());
    return 1;
  }
}
