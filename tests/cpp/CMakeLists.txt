# C and C++ tests of the grainkit C ABI, cross-checked against CGAL. Build the library first
# (cargo build --release), then:
#   cmake -S tests/cpp -B tests/cpp/build && cmake --build tests/cpp/build && ctest --test-dir tests/cpp/build
cmake_minimum_required(VERSION 3.16)
project(grainkit_cpp_tests C CXX Fortran)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

get_filename_component(GRAINKIT_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(GRAINKIT_LIBRARY "${GRAINKIT_ROOT}/target/release/libgrainkit.so" CACHE FILEPATH "libgrainkit.so to test")
if(NOT EXISTS "${GRAINKIT_LIBRARY}")
  message(FATAL_ERROR "${GRAINKIT_LIBRARY} not found: run `cargo build --release` first")
endif()

# The library's SONAME is libgrainkit.so.<ABI> (build.rs): the programs record that name, so
# it is linked here, in the build tree, to the library under test, and put on their run path
# (an installed prefix has the same link from scripts/install.sh).
file(STRINGS "${GRAINKIT_ROOT}/src/ffi/version.rs" _abi REGEX "GK_ABI_VERSION: u32 = [0-9]+")
string(REGEX REPLACE ".*= *([0-9]+).*" "\\1" GRAINKIT_ABI "${_abi}")
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/soname")
file(CREATE_LINK "${GRAINKIT_LIBRARY}" "${CMAKE_BINARY_DIR}/soname/libgrainkit.so.${GRAINKIT_ABI}" SYMBOLIC)
set(CMAKE_BUILD_RPATH "${CMAKE_BINARY_DIR}/soname")

# The way a user links grainkit: an imported shared library plus the two headers.
add_library(grainkit SHARED IMPORTED)
set_target_properties(grainkit PROPERTIES
  IMPORTED_LOCATION "${GRAINKIT_LIBRARY}"
  IMPORTED_SONAME "libgrainkit.so.${GRAINKIT_ABI}"
  INTERFACE_INCLUDE_DIRECTORIES "${GRAINKIT_ROOT}/include;${GRAINKIT_ROOT}/bindings/cpp")

find_package(CGAL REQUIRED)
find_package(Threads REQUIRED)

set(WARN_C -Wall -Wextra -Werror -pedantic)
set(DATA_DIR "${GRAINKIT_ROOT}/tests/data")

add_executable(c_smoke c_smoke.c)
target_compile_options(c_smoke PRIVATE ${WARN_C})
target_link_libraries(c_smoke PRIVATE grainkit m)

add_executable(c_misuse c_misuse.c)
target_compile_options(c_misuse PRIVATE ${WARN_C})
target_link_libraries(c_misuse PRIVATE grainkit)

# C tests that use libm.
foreach(t c_sh c_descriptors c_pod c_scan c_generate c_dem c_deck c_ownership c_threads)
  add_executable(${t} ${t}.c)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(${t} PRIVATE grainkit m Threads::Threads)
endforeach()

add_executable(c_leak_canary c_leak_canary.c)
target_link_libraries(c_leak_canary PRIVATE grainkit)

add_executable(cpp_wrapper cpp_wrapper.cpp)
target_compile_options(cpp_wrapper PRIVATE -Wall -Wextra -Werror)
target_link_libraries(cpp_wrapper PRIVATE grainkit Threads::Threads)

# CGAL cross-checks.
foreach(t cgal_mass cgal_hull cgal_delaunay cgal_alpha_shape)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE grainkit CGAL::CGAL)
endforeach()

# Benchmark against CGAL (not a test): ./bench_cgal
add_executable(bench_cgal bench_cgal.cpp)
target_link_libraries(bench_cgal PRIVATE grainkit CGAL::CGAL)

enable_testing()
# OpenMesh cross-check of the decimator (Debian's libopenmesh-dev ships no CMake package).
find_library(OPENMESH_CORE OpenMeshCore REQUIRED)
find_library(OPENMESH_TOOLS OpenMeshTools REQUIRED)
add_executable(openmesh_decimate openmesh_decimate.cpp)
target_compile_definitions(openmesh_decimate PRIVATE _USE_MATH_DEFINES)
target_link_libraries(openmesh_decimate PRIVATE grainkit ${OPENMESH_TOOLS} ${OPENMESH_CORE})

# Benchmark helper (not a test): benches/decimate.py times OpenMesh's decimation with it.
add_executable(bench_decimate bench_decimate.cpp)
target_compile_definitions(bench_decimate PRIVATE _USE_MATH_DEFINES)
target_link_libraries(bench_decimate PRIVATE grainkit ${OPENMESH_TOOLS} ${OPENMESH_CORE})

# The C++ examples users start from (bindings/cpp/examples), built and run as tests.
foreach(t grain_to_dem generate_grains grains_to_lmgc90 compress_sample pipeline_to_deck)
  add_executable(${t} "${GRAINKIT_ROOT}/bindings/cpp/examples/${t}.cpp")
  target_compile_options(${t} PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(${t} PRIVATE _USE_MATH_DEFINES)
  target_link_libraries(${t} PRIVATE grainkit)
endforeach()
add_test(NAME example_grain_to_dem COMMAND grain_to_dem "${DATA_DIR}/trimesh_capsule.stl" 100)
add_test(NAME example_generate_grains COMMAND generate_grains "${CMAKE_CURRENT_BINARY_DIR}" 12)
# Grains from tests/data: the first 12 of 30 DEM-ready grain meshes of the compression test.
file(GLOB FROZEN_30 "${DATA_DIR}/frozen_grains/compression_30_*.ply")
list(SORT FROZEN_30)
list(SUBLIST FROZEN_30 0 12 FROZEN_12)
add_test(NAME example_grains_to_lmgc90 COMMAND grains_to_lmgc90 ${FROZEN_12} "${CMAKE_CURRENT_BINARY_DIR}/lmgc90_deck")
add_test(NAME example_compress_sample COMMAND compress_sample ${FROZEN_12})
add_test(NAME example_pipeline_to_deck COMMAND pipeline_to_deck "${CMAKE_CURRENT_BINARY_DIR}/pipeline_deck" ${FROZEN_12})
add_executable(c_pipeline c_pipeline.c)
target_compile_options(c_pipeline PRIVATE ${WARN_C})
target_link_libraries(c_pipeline PRIVATE grainkit m)
add_test(NAME c_pipeline COMMAND c_pipeline ${FROZEN_12})

# The Fortran binding (bindings/fortran) and its test program, strict Fortran 2018.
add_executable(fortran_binding "${GRAINKIT_ROOT}/bindings/fortran/grainkit.f90"
                               "${GRAINKIT_ROOT}/bindings/fortran/test_grainkit.f90")
target_compile_options(fortran_binding PRIVATE -std=f2018 -Wall -Wextra -Werror -fcheck=all)
target_link_libraries(fortran_binding PRIVATE grainkit)
add_test(NAME fortran_binding COMMAND fortran_binding "${DATA_DIR}")

add_test(NAME c_smoke COMMAND c_smoke "${DATA_DIR}")
add_test(NAME openmesh_decimate COMMAND openmesh_decimate "${DATA_DIR}")
add_test(NAME c_misuse COMMAND c_misuse "${DATA_DIR}")
add_test(NAME cpp_wrapper COMMAND cpp_wrapper "${DATA_DIR}")
add_test(NAME c_sh COMMAND c_sh "${DATA_DIR}")
add_test(NAME c_descriptors COMMAND c_descriptors)
add_test(NAME c_pod COMMAND c_pod)
add_test(NAME c_scan COMMAND c_scan)
add_test(NAME c_generate COMMAND c_generate)
add_test(NAME c_dem COMMAND c_dem)
add_test(NAME c_deck COMMAND c_deck "${DATA_DIR}")
add_test(NAME c_ownership COMMAND c_ownership)
add_test(NAME c_threads COMMAND c_threads)
add_test(NAME cgal_mass_properties COMMAND cgal_mass "${DATA_DIR}")
add_test(NAME cgal_convex_hull COMMAND cgal_hull)
add_test(NAME cgal_delaunay COMMAND cgal_delaunay)
add_test(NAME cgal_alpha_shape COMMAND cgal_alpha_shape)

find_program(VALGRIND valgrind)
if(VALGRIND)
  foreach(t c_smoke c_misuse cpp_wrapper c_sh c_descriptors c_pod c_scan c_generate c_dem c_deck
            c_ownership c_threads fortran_binding c_leak_canary)
    add_test(NAME valgrind_${t}
      COMMAND ${VALGRIND} --error-exitcode=99 --leak-check=full --show-leak-kinds=all
              --errors-for-leak-kinds=definite,indirect,possible
              --suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp $<TARGET_FILE:${t}> "${DATA_DIR}")
    set_tests_properties(valgrind_${t} PROPERTIES ENVIRONMENT "RAYON_NUM_THREADS=2")
  endforeach()
  set(VG ${VALGRIND} --error-exitcode=99 --leak-check=full --show-leak-kinds=all
         --errors-for-leak-kinds=definite,indirect,possible
         --suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp)
  add_test(NAME valgrind_grain_to_dem COMMAND ${VG} $<TARGET_FILE:grain_to_dem> "${DATA_DIR}/trimesh_capsule.stl" 100)
  add_test(NAME valgrind_generate_grains COMMAND ${VG} $<TARGET_FILE:generate_grains> "${CMAKE_CURRENT_BINARY_DIR}" 4)
  set_tests_properties(valgrind_grain_to_dem valgrind_generate_grains PROPERTIES ENVIRONMENT "RAYON_NUM_THREADS=2")
  # The canary leaks on purpose: valgrind must fail it.
  set_tests_properties(valgrind_c_leak_canary PROPERTIES WILL_FAIL TRUE)
else()
  message(WARNING "valgrind not found: the memory-check tests are not registered")
endif()
