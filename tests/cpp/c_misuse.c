/* Misuse of the C API: each case must return its specific status and a message, never crash.
 * Usage: c_misuse DATA_DIR */
#include <grainkit.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;

/* The call must return `want` and leave a last-error message containing `needle`. */
static void expect(const char *what, gk_status got, gk_status want, const char *needle) {
  const char *msg = gk_last_error();
  if (got != want || strstr(msg, needle) == NULL) {
    fprintf(stderr, "FAIL %s: got %s '%s', want %s containing '%s'\n", what, gk_status_name(got), msg,
            gk_status_name(want), needle);
    failures++;
  } else {
    printf("ok   %-38s %-24s %s\n", what, gk_status_name(got), msg);
  }
}

static void write_file(const char *path, const void *data, size_t n) {
  FILE *f = fopen(path, "wb");
  if (!f) {
    perror(path);
    exit(2);
  }
  fwrite(data, 1, n, f);
  fclose(f);
}

int main(int argc, char **argv) {
  (void)argc;
  (void)argv;
  gk_mesh *m = (gk_mesh *)0x1; /* must be reset to NULL on failure */
  gk_cloud *c = (gk_cloud *)0x1;
  size_t n = 0;
  gk_mass_properties mp;
  gk_mesh_check_result rep;

  /* NULL arguments. */
  expect("mesh_read(NULL path)", gk_mesh_read(NULL, &m), GK_ERR_NULL, "'path' is NULL");
  if (m != NULL) { fprintf(stderr, "FAIL out handle not reset\n"); failures++; }
  expect("mesh_read(NULL out)", gk_mesh_read("x.ply", NULL), GK_ERR_NULL, "'out'");
  expect("vertex_count(NULL mesh)", gk_mesh_vertex_count(NULL, &n), GK_ERR_NULL, "'mesh'");
  expect("vertex_count(NULL count)", gk_mesh_vertex_count(NULL, NULL), GK_ERR_NULL, "NULL");
  expect("mass_properties(NULL)", gk_mesh_mass_properties(NULL, &mp), GK_ERR_NULL, "'mesh'");
  expect("report(NULL)", gk_mesh_check(NULL, &rep), GK_ERR_NULL, "'mesh'");
  expect("repair(NULL)", gk_mesh_repair(NULL, NULL, NULL), GK_ERR_NULL, "'mesh'");
  expect("convex_hull(NULL)", gk_mesh_convex_hull(NULL, &m), GK_ERR_NULL, "'mesh'");
  expect("subdivide(NULL)", gk_mesh_subdivide_loop(NULL, 1, &m), GK_ERR_NULL, "'mesh'");
  expect("hausdorff(NULL)", gk_hausdorff(NULL, NULL, 0, 0, NULL), GK_ERR_NULL, "'a'");
  expect("decimate(NULL)", gk_mesh_decimate(NULL, NULL, NULL, 0, &m, NULL), GK_ERR_NULL, "'mesh'");
  expect("decimate_options_default(NULL)", gk_decimate_options_default(NULL), GK_ERR_NULL, "'out'");
  expect("cloud_hull(NULL)", gk_cloud_convex_hull(NULL, &m), GK_ERR_NULL, "'cloud'");
  expect("write(NULL mesh)", gk_mesh_write(NULL, "x.ply", 0), GK_ERR_NULL, "'mesh'");
  expect("from_arrays(NULL xyz, n=3)", gk_mesh_from_arrays(NULL, 3, NULL, 0, &m), GK_ERR_NULL, "'xyz'");
  gk_mesh_free(NULL);
  gk_cloud_free(NULL);

  /* Files. */
  expect("missing file", gk_mesh_read("/nonexistent/dir/grain.ply", &m), GK_ERR_IO, "No such file");
  expect("unknown extension", gk_mesh_read("grain.vtk", &m), GK_ERR_UNSUPPORTED, "unknown file extension");
  expect("empty path", gk_mesh_read("", &m), GK_ERR_INVALID_ARGUMENT, "empty path");
  static const char truncated_ply[] =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\n"
      "property double y\nproperty double z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n\1\2\3\4";
  write_file("misuse_truncated.ply", truncated_ply, sizeof truncated_ply - 1);
  expect("truncated binary PLY", gk_mesh_read("misuse_truncated.ply", &m), GK_ERR_PARSE, "claims 3 records");
  static const char bad_off[] = "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n";
  write_file("misuse_bad.off", bad_off, sizeof bad_off - 1);
  expect("malformed OFF", gk_mesh_read("misuse_bad.off", &m), GK_ERR_PARSE, ":4: invalid coordinate 'zero'");
  static const char range_off[] = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  write_file("misuse_range.off", range_off, sizeof range_off - 1);
  expect("OFF index out of range", gk_mesh_read("misuse_range.off", &m), GK_ERR_PARSE, "vertex index 7 out of range");
  static const char nan_xyz[] = "0 0 0\n1 nan 0\n";
  write_file("misuse_nan.xyz", nan_xyz, sizeof nan_xyz - 1);
  expect("NaN in XYZ", gk_cloud_read("misuse_nan.xyz", &c), GK_ERR_PARSE, "non-finite coordinate");
  if (c != NULL) { fprintf(stderr, "FAIL cloud handle not reset\n"); failures++; }
  write_file("misuse_empty.stl", "", 0);
  expect("empty STL", gk_mesh_read("misuse_empty.stl", &m), GK_ERR_PARSE, "not an STL file");
  remove("misuse_truncated.ply");
  remove("misuse_bad.off");
  remove("misuse_range.off");
  remove("misuse_nan.xyz");
  remove("misuse_empty.stl");

  /* Arrays. */
  const double tri_xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint32_t bad_tri[3] = {0, 1, 3};
  expect("face index out of range", gk_mesh_from_arrays(tri_xyz, 3, bad_tri, 1, &m), GK_ERR_INVALID_ARGUMENT,
         "out of range");
  double nan_pts[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  nan_pts[4] = NAN;
  const uint32_t tri[3] = {0, 1, 2};
  expect("NaN coordinate", gk_mesh_from_arrays(nan_pts, 3, tri, 1, &m), GK_ERR_INVALID_ARGUMENT, "non-finite");
  expect("absurd size", gk_mesh_from_arrays(tri_xyz, (size_t)-1 / 2, tri, 1, &m), GK_ERR_INVALID_ARGUMENT,
         "overflows");

  /* An open mesh has no volume. */
  gk_mesh *open = NULL;
  if (gk_mesh_from_arrays(tri_xyz, 3, tri, 1, &open) != GK_OK) {
    fprintf(stderr, "FAIL could not build a triangle: %s\n", gk_last_error());
    return 1;
  }
  expect("volume of an open mesh", gk_mesh_mass_properties(open, &mp), GK_ERR_INVALID_MESH,
         "not closed (3 boundary edges)");
  expect("hull of coplanar points", gk_mesh_convex_hull(open, &m), GK_ERR_DEGENERATE, "at least 4");
  expect("absurd subdivision", gk_mesh_subdivide_loop(open, 30, &m), GK_ERR_INVALID_ARGUMENT, "exceed");
  expect("negative Loop threshold", gk_mesh_subdivide_loop_threshold(open, 1, -1.0, &m), GK_ERR_INVALID_ARGUMENT, "threshold");
  gk_decimate_options dopt;
  gk_decimate_options_default(&dopt);
  const double small_q[2] = {1.0, 2.0};
  expect("decimate(NULL options)", gk_mesh_decimate(open, NULL, NULL, 0, &m, NULL), GK_ERR_NULL, "'options'");
  expect("decimate without a target", gk_mesh_decimate(open, &dopt, NULL, 0, &m, NULL), GK_ERR_INVALID_ARGUMENT, "target");
  dopt.target_fraction = 2.0;
  expect("decimate fraction 2", gk_mesh_decimate(open, &dopt, NULL, 0, &m, NULL), GK_ERR_INVALID_ARGUMENT, "(0, 1]");
  dopt.target_fraction = 0.5;
  dopt.quality_weight = true;
  expect("quality weight without qualities", gk_mesh_decimate(open, &dopt, NULL, 0, &m, NULL), GK_ERR_INVALID_ARGUMENT, "per-vertex quality");
  expect("quality length mismatch", gk_mesh_decimate(open, &dopt, small_q, 2, &m, NULL), GK_ERR_INVALID_ARGUMENT, "vertex qualities");
  expect("NULL qualities with a length", gk_mesh_decimate(open, &dopt, NULL, 3, &m, NULL), GK_ERR_INVALID_ARGUMENT, "quality_len");
  double small[2];
  expect("buffer too small", gk_mesh_get_vertices(open, small, 2, &n), GK_ERR_BUFFER_TOO_SMALL, "9 are needed");
  if (n != 9) { fprintf(stderr, "FAIL needed count not reported\n"); failures++; }
  expect("two-call without count", gk_mesh_get_vertices(open, small, 2, NULL), GK_ERR_NULL, "'count'");
  expect("write into a missing dir", gk_mesh_write(open, "/nonexistent/dir/x.ply", 0), GK_ERR_IO, "x.ply");
  expect("unknown write flag", gk_mesh_write(open, "x.ply", 0x80), GK_ERR_INVALID_ARGUMENT, "write flags");
  gk_repair_options bad_opts;
  gk_repair_options_default(&bad_opts);
  bad_opts.weld_tolerance = NAN;
  expect("NaN weld tolerance", gk_mesh_repair(open, &bad_opts, NULL), GK_ERR_INVALID_ARGUMENT, "NaN");
  const double plane[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  gk_cloud *flat = NULL;
  gk_cloud_from_arrays(plane, 4, &flat);
  expect("cloud hull of coplanar points", gk_cloud_convex_hull(flat, &m), GK_ERR_DEGENERATE, "coplanar");
  gk_cloud_free(flat);
  gk_mesh_free(open);

  /* The compression protocol: its grains, options and initial state are checked first. */
  gk_compression_options co;
  gk_compression_options_default(&co);
  gk_compression_result cr;
  gk_dem *scene = (gk_dem *)0x1; /* reset to NULL on failure */
  expect("compression without options", gk_compression_run(NULL, 0, NULL, NULL, NULL, &cr, &scene), GK_ERR_NULL, "'options'");
  if (scene != NULL) { fprintf(stderr, "FAIL scene not reset to NULL\n"); failures++; }
  expect("compression: NULL grains, count 2", gk_compression_run(NULL, 2, &co, NULL, NULL, &cr, NULL), GK_ERR_NULL, "'grains'");
  expect("compression of no grains", gk_compression_run(NULL, 0, &co, NULL, NULL, &cr, NULL), GK_ERR_INVALID_ARGUMENT, "no grains");
  const gk_polyhedron *none[1] = {NULL};
  expect("compression: a NULL grain", gk_compression_run(none, 1, &co, NULL, NULL, &cr, NULL), GK_ERR_NULL, "grains[i]");
  co.initial = 7;
  expect("compression: unknown initial state", gk_compression_run(NULL, 0, &co, NULL, NULL, &cr, NULL), GK_ERR_INVALID_ARGUMENT, "GK_INITIAL_");
  gk_compression_options_default(&co);
  expect("deck without a folder", gk_compression_export_lmgc90(NULL, 0, &co, NULL), GK_ERR_NULL, "'datbox'");
  gk_grain_options go;
  gk_grain_options_default(&go);
  go.faces = 3;
  gk_mesh *cube = NULL;
  const double cv[24] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1};
  gk_cloud *cc = NULL;
  gk_cloud_from_arrays(cv, 8, &cc);
  gk_cloud_convex_hull(cc, &cube);
  gk_cloud_free(cc);
  gk_polyhedron *grain = (gk_polyhedron *)0x1;
  expect("grain of 3 faces", gk_grain_prepare(cube, &go, &grain), GK_ERR_INVALID_ARGUMENT, "4 faces");
  if (grain != NULL) { fprintf(stderr, "FAIL grain not reset to NULL\n"); failures++; }
  expect("grain of a NULL mesh", gk_grain_prepare(NULL, NULL, &grain), GK_ERR_NULL, "'mesh'");
  gk_mesh_free(cube);

  if (strcmp(gk_status_name(12345), "unknown status") != 0) failures++;
  if (failures) {
    fprintf(stderr, "c_misuse: %d failure(s)\n", failures);
    return 1;
  }
  printf("c_misuse: all misuse cases handled\n");
  return 0;
}
