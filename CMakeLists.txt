cmake_minimum_required(VERSION 3.18)
project(hertz VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# -O3 rather than CMake's -O2: the integration runs ~9 % faster and its output is bit-identical
# (no -ffast-math, and ISO C11 does not contract a*b + c into a fused multiply-add)
string(REPLACE "-O2" "-O3" CMAKE_C_FLAGS_RELWITHDEBINFO "${CMAKE_C_FLAGS_RELWITHDEBINFO}")

option(HERTZ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)
if(HERTZ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
find_package(Threads REQUIRED)

# SUNDIALS (Debian 12: 6.4.1; 7.x adds sundials_core) and SuiteSparse KLU, by library name.
set(HERTZ_SUNDIALS_LIBS)
foreach(lib cvode ida arkode kinsol nvecserial sunlinsolklu sunlinsoldense sunmatrixsparse sunmatrixdense)
  find_library(SUNDIALS_${lib}_LIBRARY sundials_${lib} REQUIRED)
  list(APPEND HERTZ_SUNDIALS_LIBS ${SUNDIALS_${lib}_LIBRARY})
endforeach()
find_library(SUNDIALS_core_LIBRARY sundials_core)
if(SUNDIALS_core_LIBRARY)
  list(APPEND HERTZ_SUNDIALS_LIBS ${SUNDIALS_core_LIBRARY})
endif()
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
# LAPACK through LAPACKE (Debian: liblapacke-dev, liblapack-dev): eigenvalues of the linearisation,
# and the dense comparison solver (OpenBLAS provides liblapack.so.3 where installed)
find_library(LAPACKE_LIBRARY lapacke REQUIRED)
find_library(LAPACK_LIBRARY lapack REQUIRED)
find_path(LAPACKE_INCLUDE_DIR lapacke.h REQUIRED)

# --- the engine library: engine + built-in elements -----------------------------------------
# engine/ by layer: core (spec, compile, model, data, Lua, registry), solve (integrators, linear
# solvers, vector kernels), io (CSV/NPY, sidecar, HDF5), dataset (sweeps), analysis (spectra)
file(GLOB_RECURSE HERTZ_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.c)
file(GLOB HERTZ_ELEMENT_SOURCES CONFIGURE_DEPENDS elements/*.c)
# (the engine does not see elements/: it knows the elements through their vtables only)
set(HERTZ_ENGINE_PRIVATE_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/engine/core
    ${CMAKE_CURRENT_SOURCE_DIR}/engine/solve ${CMAKE_CURRENT_SOURCE_DIR}/engine/io)
# The built-in elements are clients of the element API like any plugin: their own object
# library, whose only include paths are include/ and elements/ (an engine header there fails to
# compile), folded into the one static library.
add_library(hertz_elements OBJECT ${HERTZ_ELEMENT_SOURCES})
set_target_properties(hertz_elements PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(hertz_elements PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/elements)
target_compile_definitions(hertz_elements PRIVATE _DEFAULT_SOURCE)
add_library(hertz_core STATIC ${HERTZ_ENGINE_SOURCES} $<TARGET_OBJECTS:hertz_elements>)
# the small-vector kernels run ~40 times a step: -O3 in every build type, so that the compiler
# vectorizes them (with aliasing checks, which -O2's cheap cost model refuses)
set_source_files_properties(engine/solve/nvector_small.c PROPERTIES COMPILE_OPTIONS "-O3")
set_target_properties(hertz_core PROPERTIES POSITION_INDEPENDENT_CODE ON OUTPUT_NAME hertz)
target_include_directories(hertz_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${KLU_INCLUDE_DIR} ${HERTZ_ENGINE_PRIVATE_INCLUDES})
target_compile_definitions(hertz_core PRIVATE _DEFAULT_SOURCE)
target_include_directories(hertz_core PRIVATE ${SUNDIALS_INCLUDE_DIR} ${LAPACKE_INCLUDE_DIR})
target_link_libraries(hertz_core PUBLIC ${HERTZ_SUNDIALS_LIBS} ${KLU_LIBRARY} ${LAPACKE_LIBRARY} ${LAPACK_LIBRARY} PkgConfig::LUA
                      PkgConfig::YAML PkgConfig::FFTW PkgConfig::HDF5 Threads::Threads ${CMAKE_DL_LIBS} m)
include(GNUInstallDirs)
set(HERTZ_PLUGIN_DIR "${CMAKE_INSTALL_FULL_LIBDIR}/hertz/plugins")
target_compile_definitions(hertz_core PRIVATE HZ_PLUGIN_DIR="${HERTZ_PLUGIN_DIR}")
# the installed model library, the last folder `require` searches (docs/lua.md)
target_compile_definitions(hertz_core PRIVATE HZ_LUA_LIB_DIR="${CMAKE_INSTALL_FULL_DATADIR}/hertz/models/lib")

# --- the command-line tool --------------------------------------------------------------------
file(GLOB HERTZ_CLI_SOURCES CONFIGURE_DEPENDS cli/*.c)
add_executable(hertz ${HERTZ_CLI_SOURCES})
# the CLI sees include/ and nothing else: it uses only the public API
target_compile_definitions(hertz PRIVATE _DEFAULT_SOURCE)
# The whole engine goes into the binary and its symbols are exported (-rdynamic), so that element
# plugins find every hze_* function in the program that loads them and link against nothing.
target_link_libraries(hertz PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,hertz_core>")
set_target_properties(hertz PROPERTIES ENABLE_EXPORTS ON)
# MPI (OpenMPI from Debian): `mpirun -n N hertz sweep ...` distributes cases across ranks.
# Only the command-line tool links it; the library stays MPI-free.
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND)
  target_compile_definitions(hertz PRIVATE HZ_WITH_MPI=1)
  target_link_libraries(hertz PRIVATE MPI::MPI_C)
  message(STATUS "hertz sweep: MPI support (${MPI_C_LIBRARIES})")
endif()

# --- install: the tool, the library and headers, the model library, pkg-config ----------------
install(TARGETS hertz RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS hertz_core ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/hertz.h include/hertz_element.h include/hertz_io.h include/hertz_analysis.h
              include/hertz_sweep.h include/hertz_dataset.h include/hertz_linear.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hertz)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hertz/models)
install(DIRECTORY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hertz/plugins)
string(REPLACE ";" " " HERTZ_PC_SUNDIALS "${HERTZ_SUNDIALS_LIBS}")
configure_file(hertz.pc.in ${CMAKE_CURRENT_BINARY_DIR}/hertz.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hertz.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# --- tests --------------------------------------------------------------------------------------
include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
