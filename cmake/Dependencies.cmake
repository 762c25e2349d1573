# Every dependency is a Debian package; scripts/install-deps.sh lists them and why.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(tomlplusplus REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx gmp)

# CSDP (libsdp-dev) ships no CMake or pkg-config file. Its headers include each other as
# <csdp/...>, so the include directory is the parent of csdp/ (and generic names such as
# index.h stay out of everyone's include path). Debian's libsdp 6.2.0 needs no ABI defines:
# the installed header has int constraint indices unconditionally (no NOSHORTS switch) and
# the library uses 32-bit index arithmetic (built without BIT64, which only changes macros).
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
find_library(CSDP_LIBRARY sdp REQUIRED)
add_library(csdp::csdp UNKNOWN IMPORTED)
set_target_properties(csdp::csdp PROPERTIES
  IMPORTED_LOCATION "${CSDP_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${CSDP_INCLUDE_DIR}")

# OpenBLAS (libopenblas0-serial) for CSDP's dense Schur complement: the D-scaled LMIs of
# large plants spend nearly all their time in its Cholesky factorisation, and the reference
# BLAS is ten times slower there. libsdp needs libblas.so.3, which the system's alternative
# may point at the reference BLAS; a program that itself needs libopenblas.so.0 (the solver
# module calls openblas_set_num_threads) finds OpenBLAS's dgemm_ and dpotrf_ first, whatever
# the alternative says.
find_library(OPENBLAS_LIBRARY NAMES libopenblas.so.0 openblas REQUIRED)
add_library(openblas::openblas UNKNOWN IMPORTED)
set_target_properties(openblas::openblas PROPERTIES IMPORTED_LOCATION "${OPENBLAS_LIBRARY}")

if(OBSCTL_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(OBSCTL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
