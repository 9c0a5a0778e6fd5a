!> The Fortran binding end to end: reads MeshLab's icosphere (tests/data), checks its mass
!> properties against MeshLab's and trimesh's values, its descriptors and hull, then DEM
!> polyhedron contacts whose gaps are known exactly (a cube on a plane, a shifted sphere).
!> Usage: test_grainkit DATA_DIR   (exit status 1 on any failure)
program test_grainkit
  use grainkit
  implicit none
  character(len=4096) :: data
  type(c_ptr) :: sphere = c_null_ptr, hull = c_null_ptr, cube = c_null_ptr, missing = c_null_ptr
  type(c_ptr) :: ps = c_null_ptr, pc = c_null_ptr
  type(gk_mass_properties) :: mp, hp
  type(gk_descriptor_options) :: opts
  type(gk_descriptors) :: d
  type(gk_polyhedron_info) :: info
  type(gk_contact) :: k1, k2, kp
  integer(c_size_t) :: nv = 0, nf = 0, got = 0
  real(c_double), allocatable :: xyz(:, :)
  real(c_double) :: cube_xyz(3, 8)
  integer(c_int32_t) :: cube_tri(3, 12)
  real(c_double), parameter :: meshlab_volume = 33.22192653674456_c_double
  real(c_double), parameter :: meshlab_area = 50.025970458984375_c_double
  real(c_double) :: r, z
  integer :: failures = 0, i

  if (command_argument_count() < 1) then
     print '(a)', 'usage: test_grainkit DATA_DIR'
     stop 2
  end if
  call get_command_argument(1, data)
  print '(2a)', 'grainkit ', gk_version_string()

  ! 1. A mesh read from disk, its arrays and mass properties (MeshLab's and trimesh's volume).
  call ok(gk_mesh_read(gk_cstr(trim(data) // '/meshlab_sphere_bin.ply'), sphere), 'read')
  call ok(gk_mesh_vertex_count(sphere, nv), 'vertex count')
  call ok(gk_mesh_face_count(sphere, nf), 'face count')
  call check(nv == 642 .and. nf == 1280, 'counts are 642 vertices, 1280 faces')
  allocate(xyz(3, nv))
  call ok(gk_mesh_get_vertices(sphere, xyz, 3 * nv, got), 'vertices')
  call check(got == 3 * nv, 'all coordinates copied')
  call check(abs(xyz(1, 1) - 0.7992141034037024_c_double) < 1e-6, 'first vertex is MeshLab''s')
  call ok(gk_mesh_mass_properties(sphere, mp), 'mass properties')
  call check(abs(mp%volume / meshlab_volume - 1) < 1e-9, 'volume = MeshLab''s')
  call check(abs(mp%area / meshlab_area - 1) < 1e-7, 'area = MeshLab''s (float sums)')

  ! 2. Descriptors and the convex hull (the icosphere is convex: convexity 1).
  call ok(gk_descriptor_options_default(opts), 'descriptor defaults')
  call ok(gk_mesh_descriptors(sphere, opts, d), 'descriptors')
  call check(abs(d%volume - mp%volume) < 1e-12 * mp%volume, 'descriptor volume = mass volume')
  call check(d%sphericity > 0.99 .and. d%sphericity <= 1, 'sphericity near 1')
  call check(abs(d%convexity - 1) < 1e-9, 'convexity 1')
  call check(d%large_faces == 0, 'no large flat faces on a sphere')
  call check(abs(d%dims_caliper(1) / d%dims_caliper(3) - 1) < 0.05, 'calipers nearly equal')
  call ok(gk_mesh_convex_hull(sphere, hull), 'hull')
  call ok(gk_mesh_mass_properties(hull, hp), 'hull mass')
  call check(abs(hp%volume / mp%volume - 1) < 1e-12, 'hull volume = volume')

  ! 3. DEM: the sphere as a polyhedron; moving the second body by δ changes the gap by δ.
  call ok(gk_polyhedron_new(sphere, 2700.0_c_double, ps), 'polyhedron')
  call ok(gk_polyhedron_get_info(ps, info), 'polyhedron info')
  call check(abs(info%mass / (2700 * mp%volume) - 1) < 1e-12, 'mass = density × volume')
  r = info%radius
  call ok(gk_contact_polyhedra(ps, gk_pose_at([0d0, 0d0, 0d0]), ps, gk_pose_at([2 * r + 0.01d0, 0d0, 0d0]), &
       0.5d0, k1), 'contact 1')
  call ok(gk_contact_polyhedra(ps, gk_pose_at([0d0, 0d0, 0d0]), ps, gk_pose_at([2 * r + 0.03d0, 0d0, 0d0]), &
       0.5d0, k2), 'contact 2')
  call check(k1%contact_class /= GK_CONTACT_NONE .and. k1%point_count >= 1, 'spheres in alert touch')
  ! The gap is the separation along the contact normal: a lower bound of the distance that
  ! grows by δ·n_x when the second body moves by δ along x.
  call check(all(abs(k2%normal - k1%normal) < 1e-12), 'same separating normal')
  call check(abs((k2%gap - k1%gap) - 0.02d0 * k1%normal(1)) < 1e-12, 'gap follows the shift')
  call check(k1%gap > 0 .and. k1%gap <= 0.01d0, 'gap between 0 and the centre distance minus 2r')

  ! 4. A unit cube from flat arrays on the plane z = 0: a face contact (four points, triple)
  !    whose gap is the height of its centre minus 0.5.
  do i = 0, 7
     cube_xyz(:, i + 1) = [real(iand(i, 1), c_double), real(iand(ishft(i, -1), 1), c_double), &
          real(iand(ishft(i, -2), 1), c_double)]
  end do
  cube_tri = reshape([0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, &
       2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5], [3, 12])
  call ok(gk_mesh_from_arrays(cube_xyz, 8_c_size_t, cube_tri, 12_c_size_t, cube), 'cube')
  call ok(gk_polyhedron_new(cube, 1000.0_c_double, pc), 'cube polyhedron')
  z = 0.537d0
  call ok(gk_contact_plane([0d0, 0d0, 0d0], [0d0, 0d0, 1d0], pc, gk_pose_at([3d0, -1d0, z]), 0.1d0, kp), &
       'plane contact')
  call check(kp%contact_class == GK_CONTACT_TRIPLE .and. kp%point_count == 4, 'face on plane: triple, 4 points')
  call check(abs(kp%gap - (z - 0.5d0)) < 1e-12, 'plane gap exact')
  call check(all(abs(kp%normal - [0d0, 0d0, 1d0]) < 1e-12), 'plane normal')
  call check(all(abs(kp%points(3, 1:4) - kp%gap / 2) < 1e-12), 'contact points halfway across the gap')
  call check(all(abs(abs(kp%points(1, 1:4) - 3d0) - 0.5d0) < 1e-12), 'points at the cube''s corners')

  ! 5. Errors come back as a status and a message.
  call check(gk_mesh_read(gk_cstr(trim(data) // '/no_such_mesh.ply'), missing) == GK_ERR_IO, &
       'a missing file is GK_ERR_IO')
  call check(index(gk_error_message(), 'no_such_mesh.ply') > 0, 'the message names the file')
  call check(.not. c_associated(missing), 'no handle on failure')

  call gk_polyhedron_free(pc)
  call gk_polyhedron_free(ps)
  call gk_mesh_free(cube)
  call gk_mesh_free(hull)
  call gk_mesh_free(sphere)
  call gk_mesh_free(c_null_ptr)  ! NULL is ignored
  deallocate(xyz)
  if (failures > 0) then
     print '(i0,a)', failures, ' check(s) failed'
     error stop 1
  end if
  print '(a)', 'fortran binding: all checks passed'

contains

  subroutine ok(status, what)
    integer(c_int32_t), intent(in) :: status
    character(len=*), intent(in) :: what
    if (status /= GK_OK) then
       print '(3a,i0,2a)', 'FAIL ', what, ': status ', status, ': ', gk_error_message()
       failures = failures + 1
    end if
  end subroutine ok

  subroutine check(cond, what)
    logical, intent(in) :: cond
    character(len=*), intent(in) :: what
    if (.not. cond) then
       print '(2a)', 'FAIL ', what
       failures = failures + 1
    end if
  end subroutine check
end program test_grainkit
