!> grainkit for Fortran (2003+, iso_c_binding): interfaces to the C ABI of include/grainkit.h
!> for meshes, mass properties, shape descriptors, convex hulls, the POD model and DEM
!> polyhedron contacts, with bind(c) types that mirror the C structs field for field.
!>
!> Conventions (as in C): every function returns a gk_status (GK_OK = 0); on failure
!> gk_error_message() gives the thread-local message. Handles are type(c_ptr), released
!> with their _free. Strings passed in are NUL-terminated by gk_cstr(). Arrays are
!> column-major in Fortran, so an xyz array real(c_double) :: xyz(3, n) is exactly the
!> C layout of n interleaved points. Unsigned C integers are read as signed kinds of the
!> same size (values stay far below the sign bit).
!>
!> Build: gfortran -c grainkit.f90, then link your program with -lgrainkit.
module grainkit
  use, intrinsic :: iso_c_binding
  implicit none
  private :: c_strlen

  integer(c_int32_t), parameter :: GK_OK = 0
  integer(c_int32_t), parameter :: GK_ERR_NULL = 1, GK_ERR_INVALID_ARGUMENT = 2, GK_ERR_IO = 3, &
       GK_ERR_PARSE = 4, GK_ERR_INVALID_MESH = 5, GK_ERR_DEGENERATE = 6, GK_ERR_NUMERICAL = 7, &
       GK_ERR_BUFFER_TOO_SMALL = 8, GK_ERR_UNSUPPORTED = 9, GK_ERR_PANIC = 10, &
       GK_ERR_CANCELLED = 11
  integer(c_int32_t), parameter :: GK_CONTACT_NONE = 0, GK_CONTACT_SIMPLE = 1, &
       GK_CONTACT_DOUBLE = 2, GK_CONTACT_TRIPLE = 3
  integer(c_int32_t), parameter :: GK_WRITE_ASCII = 1

  type, bind(c) :: gk_mass_properties
     real(c_double) :: volume, area
     real(c_double) :: centroid(3)
     real(c_double) :: inertia(9)            ! row-major 3×3 about the centroid
     real(c_double) :: principal_moments(3)  ! ascending
     real(c_double) :: principal_axes(9)     ! row i: the axis of principal_moments(i)
  end type gk_mass_properties

  type, bind(c) :: gk_descriptor_options
     integer(c_size_t) :: k
     real(c_double) :: epsilon
     integer(c_size_t) :: min_points, large_face_points
     real(c_double) :: edge_sigma
     logical(c_bool) :: skip_faces
  end type gk_descriptor_options

  type, bind(c) :: gk_descriptors
     real(c_double) :: volume, area, mean_radius, sphericity, convexity, equivalent_diameter
     real(c_double) :: dims_pca(3), dims_obb(3), dims_caliper(3)
     real(c_double) :: flatness, elongation, aspect_ratio, obb_ac, obb_bc
     integer(c_int64_t) :: large_faces       ! -1 when skipped
     real(c_double) :: zeta_lf
  end type gk_descriptors

  type, bind(c) :: gk_polyhedron_info
     real(c_double) :: volume, mass
     real(c_double) :: inertia(3)            ! principal moments, ascending
     real(c_double) :: radius                ! bounding sphere about the centroid
     real(c_double) :: initial_position(3), initial_orientation(4)
  end type gk_polyhedron_info

  type, bind(c) :: gk_pose
     real(c_double) :: position(3)
     real(c_double) :: orientation(4)        ! unit quaternion w, x, y, z
  end type gk_pose

  type, bind(c) :: gk_contact
     integer(c_int32_t) :: contact_class     ! GK_CONTACT_*
     real(c_double) :: gap                   ! < 0: interpenetration
     real(c_double) :: normal(3)             ! from the first body (or the plane) to the second
     integer(c_size_t) :: point_count
     real(c_double) :: points(3, 4)
     real(c_double) :: gaps(4)
  end type gk_contact

  interface
     function gk_mesh_read(file, mesh) bind(c, name="gk_mesh_read") result(s)
       import :: c_char, c_ptr, c_int32_t
       character(kind=c_char), intent(in) :: file(*)
       type(c_ptr), intent(out) :: mesh
       integer(c_int32_t) :: s
     end function gk_mesh_read

     function gk_mesh_write(mesh, file, flags) bind(c, name="gk_mesh_write") result(s)
       import :: c_char, c_ptr, c_int32_t
       type(c_ptr), value :: mesh
       character(kind=c_char), intent(in) :: file(*)
       integer(c_int32_t), value :: flags
       integer(c_int32_t) :: s
     end function gk_mesh_write

     function gk_mesh_from_arrays(xyz, n_vertices, triangles, n_faces, mesh) &
          bind(c, name="gk_mesh_from_arrays") result(s)
       import :: c_double, c_size_t, c_int32_t, c_ptr
       real(c_double), intent(in) :: xyz(*)
       integer(c_size_t), value :: n_vertices, n_faces
       integer(c_int32_t), intent(in) :: triangles(*)  ! uint32, 0-based
       type(c_ptr), intent(out) :: mesh
       integer(c_int32_t) :: s
     end function gk_mesh_from_arrays

     subroutine gk_mesh_free(mesh) bind(c, name="gk_mesh_free")
       import :: c_ptr
       type(c_ptr), value :: mesh
     end subroutine gk_mesh_free

     function gk_mesh_vertex_count(mesh, n) bind(c, name="gk_mesh_vertex_count") result(s)
       import :: c_ptr, c_size_t, c_int32_t
       type(c_ptr), value :: mesh
       integer(c_size_t), intent(out) :: n
       integer(c_int32_t) :: s
     end function gk_mesh_vertex_count

     function gk_mesh_face_count(mesh, n) bind(c, name="gk_mesh_face_count") result(s)
       import :: c_ptr, c_size_t, c_int32_t
       type(c_ptr), value :: mesh
       integer(c_size_t), intent(out) :: n
       integer(c_int32_t) :: s
     end function gk_mesh_face_count

     function gk_mesh_get_vertices(mesh, xyz, capacity, n) bind(c, name="gk_mesh_get_vertices") result(s)
       import :: c_ptr, c_double, c_size_t, c_int32_t
       type(c_ptr), value :: mesh
       real(c_double), intent(out) :: xyz(*)
       integer(c_size_t), value :: capacity     ! doubles available in xyz
       integer(c_size_t), intent(out) :: n
       integer(c_int32_t) :: s
     end function gk_mesh_get_vertices

     function gk_mesh_get_faces(mesh, tri, capacity, n) bind(c, name="gk_mesh_get_faces") result(s)
       import :: c_ptr, c_int32_t, c_size_t
       type(c_ptr), value :: mesh
       integer(c_int32_t), intent(out) :: tri(*)
       integer(c_size_t), value :: capacity
       integer(c_size_t), intent(out) :: n
       integer(c_int32_t) :: s
     end function gk_mesh_get_faces

     function gk_mesh_mass_properties(mesh, out) bind(c, name="gk_mesh_mass_properties") result(s)
       import :: c_ptr, c_int32_t, gk_mass_properties
       type(c_ptr), value :: mesh
       type(gk_mass_properties), intent(out) :: out
       integer(c_int32_t) :: s
     end function gk_mesh_mass_properties

     function gk_mesh_convex_hull(mesh, hull) bind(c, name="gk_mesh_convex_hull") result(s)
       import :: c_ptr, c_int32_t
       type(c_ptr), value :: mesh
       type(c_ptr), intent(out) :: hull
       integer(c_int32_t) :: s
     end function gk_mesh_convex_hull

     function gk_descriptor_options_default(out) bind(c, name="gk_descriptor_options_default") result(s)
       import :: c_int32_t, gk_descriptor_options
       type(gk_descriptor_options), intent(out) :: out
       integer(c_int32_t) :: s
     end function gk_descriptor_options_default

     function gk_mesh_descriptors(mesh, options, out) bind(c, name="gk_mesh_descriptors") result(s)
       import :: c_ptr, c_int32_t, gk_descriptor_options, gk_descriptors
       type(c_ptr), value :: mesh
       type(gk_descriptor_options), intent(in) :: options
       type(gk_descriptors), intent(out) :: out
       integer(c_int32_t) :: s
     end function gk_mesh_descriptors

     function gk_polyhedron_new(mesh, density, p) bind(c, name="gk_polyhedron_new") result(s)
       import :: c_ptr, c_double, c_int32_t
       type(c_ptr), value :: mesh
       real(c_double), value :: density
       type(c_ptr), intent(out) :: p
       integer(c_int32_t) :: s
     end function gk_polyhedron_new

     subroutine gk_polyhedron_free(p) bind(c, name="gk_polyhedron_free")
       import :: c_ptr
       type(c_ptr), value :: p
     end subroutine gk_polyhedron_free

     function gk_polyhedron_get_info(p, out) bind(c, name="gk_polyhedron_get_info") result(s)
       import :: c_ptr, c_int32_t, gk_polyhedron_info
       type(c_ptr), value :: p
       type(gk_polyhedron_info), intent(out) :: out
       integer(c_int32_t) :: s
     end function gk_polyhedron_get_info

     function gk_contact_polyhedra(a, pose_a, b, pose_b, alert, out) &
          bind(c, name="gk_contact_polyhedra") result(s)
       import :: c_ptr, c_double, c_int32_t, gk_pose, gk_contact
       type(c_ptr), value :: a, b
       type(gk_pose), intent(in) :: pose_a, pose_b
       real(c_double), value :: alert
       type(gk_contact), intent(out) :: out
       integer(c_int32_t) :: s
     end function gk_contact_polyhedra

     function gk_contact_plane(origin, normal, b, pose_b, alert, out) &
          bind(c, name="gk_contact_plane") result(s)
       import :: c_ptr, c_double, c_int32_t, gk_pose, gk_contact
       real(c_double), intent(in) :: origin(3), normal(3)
       type(c_ptr), value :: b
       type(gk_pose), intent(in) :: pose_b
       real(c_double), value :: alert
       type(gk_contact), intent(out) :: out
       integer(c_int32_t) :: s
     end function gk_contact_plane

     function gk_pod_load(file, model) bind(c, name="gk_pod_load") result(s)
       import :: c_char, c_ptr, c_int32_t
       character(kind=c_char), intent(in) :: file(*)
       type(c_ptr), intent(out) :: model
       integer(c_int32_t) :: s
     end function gk_pod_load

     subroutine gk_pod_model_free(model) bind(c, name="gk_pod_model_free")
       import :: c_ptr
       type(c_ptr), value :: model
     end subroutine gk_pod_model_free

     function gk_pod_info(model, grains, directions, modes, delta1) bind(c, name="gk_pod_info") result(s)
       import :: c_ptr, c_size_t, c_double, c_int32_t
       type(c_ptr), value :: model
       integer(c_size_t), intent(out) :: grains, directions, modes
       real(c_double), intent(out) :: delta1
       integer(c_int32_t) :: s
     end function gk_pod_info

     function gk_pod_epsilon(model, k, eps) bind(c, name="gk_pod_epsilon") result(s)
       import :: c_ptr, c_size_t, c_double, c_int32_t
       type(c_ptr), value :: model
       integer(c_size_t), value :: k
       real(c_double), intent(out) :: eps
       integer(c_int32_t) :: s
     end function gk_pod_epsilon

     function gk_last_error_c() bind(c, name="gk_last_error") result(p)
       import :: c_ptr
       type(c_ptr) :: p
     end function gk_last_error_c

     function gk_version_c() bind(c, name="gk_version") result(p)
       import :: c_ptr
       type(c_ptr) :: p
     end function gk_version_c

     function c_strlen(p) bind(c, name="strlen") result(n)
       import :: c_ptr, c_size_t
       type(c_ptr), value :: p
       integer(c_size_t) :: n
     end function c_strlen
  end interface

contains

  !> A Fortran string as a NUL-terminated C string (trailing blanks dropped).
  pure function gk_cstr(s) result(c)
    character(len=*), intent(in) :: s
    character(kind=c_char, len=len_trim(s) + 1) :: c
    c = trim(s) // c_null_char
  end function gk_cstr

  !> Copies a C string (owned by the library) into a Fortran string.
  function from_c(p) result(s)
    type(c_ptr), intent(in) :: p
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer :: i, n
    if (.not. c_associated(p)) then
       s = ""
       return
    end if
    n = int(c_strlen(p))
    call c_f_pointer(p, chars, [n])
    allocate(character(len=n) :: s)
    do i = 1, n
       s(i:i) = chars(i)
    end do
  end function from_c

  !> The calling thread's last error message.
  function gk_error_message() result(s)
    character(len=:), allocatable :: s
    s = from_c(gk_last_error_c())
  end function gk_error_message

  !> The library version.
  function gk_version_string() result(s)
    character(len=:), allocatable :: s
    s = from_c(gk_version_c())
  end function gk_version_string

  !> The identity pose at `position`.
  pure function gk_pose_at(position) result(p)
    real(c_double), intent(in) :: position(3)
    type(gk_pose) :: p
    p%position = position
    p%orientation = [1.0_c_double, 0.0_c_double, 0.0_c_double, 0.0_c_double]
  end function gk_pose_at
end module grainkit
