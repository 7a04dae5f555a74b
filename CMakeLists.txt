cmake_minimum_required(VERSION 3.25)
project(titop VERSION 0.1.0 LANGUAGES C DESCRIPTION "TITOP uncertain LFT models of flexible spacecraft")

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TITOP_WERROR "Treat warnings as errors (on in CI)" OFF)
option(TITOP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TITOP_BUILD_TESTS "Build the cmocka test suite" ON)
option(TITOP_BUILD_EXAMPLES "Build the examples (registered as tests)" ON)
option(TITOP_BUILD_BENCH "Build the benchmarks in bench/" ON)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
# OpenBLAS provides BLAS (cblas) and LAPACK; LAPACKE is the C interface to LAPACK.
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
# MAT-file export (matio), the JSON spacecraft spec (cJSON), sparse FEM (CHOLMOD, ARPACK).
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(ARPACK REQUIRED IMPORTED_TARGET arpack)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(titop_cholmod INTERFACE)
target_include_directories(titop_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(titop_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
# The simulator's variable-step integrator: SUNDIALS CVODE (Debian libsundials-dev, 6.4).
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
find_library(SUNDIALS_CVODE_LIBRARY sundials_cvode REQUIRED)
find_library(SUNDIALS_NVECSERIAL_LIBRARY sundials_nvecserial REQUIRED)
find_library(SUNDIALS_SUNMATRIXDENSE_LIBRARY sundials_sunmatrixdense REQUIRED)
find_library(SUNDIALS_SUNLINSOLDENSE_LIBRARY sundials_sunlinsoldense REQUIRED)
add_library(titop_sundials INTERFACE)
target_include_directories(titop_sundials INTERFACE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(titop_sundials INTERFACE ${SUNDIALS_CVODE_LIBRARY} ${SUNDIALS_NVECSERIAL_LIBRARY}
  ${SUNDIALS_SUNMATRIXDENSE_LIBRARY} ${SUNDIALS_SUNLINSOLDENSE_LIBRARY})

set(TITOP_WARN -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wjump-misses-init -Wno-unused-parameter)
if(TITOP_WERROR)
  list(APPEND TITOP_WARN -Werror)
endif()
if(TITOP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The shared data folder of third-party reference data, read in place by tests.
set(TITOP_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH "shared reference data")
get_filename_component(TITOP_SHARED_DATA "${TITOP_SHARED_DATA}" ABSOLUTE)

file(GLOB TITOP_SOURCES CONFIGURE_DEPENDS src/core/*.c src/lft/*.c src/elements/*.c src/assembly/*.c src/io/*.c
  src/fem/*.c src/analysis/*.c src/sim/*.c src/metrics/*.c src/mission/*.c src/campaign/*.c)

# One object library compiled once with -fPIC feeds both the shared and the static library.
add_library(titop_obj OBJECT ${TITOP_SOURCES})
target_include_directories(titop_obj PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/core ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(titop_obj PRIVATE TITOP_BUILDING)
target_compile_options(titop_obj PRIVATE ${TITOP_WARN} -fvisibility=hidden)
set_target_properties(titop_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(titop_obj PUBLIC PkgConfig::OPENBLAS PkgConfig::LAPACKE PkgConfig::MATIO PkgConfig::CJSON
  PkgConfig::ARPACK titop_cholmod titop_sundials)

add_library(titop SHARED $<TARGET_OBJECTS:titop_obj>)
add_library(titop_static STATIC $<TARGET_OBJECTS:titop_obj>)
foreach(t titop titop_static)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PUBLIC PkgConfig::OPENBLAS PkgConfig::LAPACKE PkgConfig::MATIO PkgConfig::CJSON
    PkgConfig::ARPACK $<BUILD_INTERFACE:titop_cholmod> $<BUILD_INTERFACE:titop_sundials> m)
endforeach()
set_target_properties(titop PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
set_target_properties(titop_static PROPERTIES OUTPUT_NAME titop)
add_library(titop::titop ALIAS titop)

# ---- the titop command ------------------------------------------------------
file(GLOB TITOP_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.c)
add_executable(titop_cli ${TITOP_CLI_SOURCES})
set_target_properties(titop_cli PROPERTIES OUTPUT_NAME titop)
target_include_directories(titop_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/cli)
target_compile_options(titop_cli PRIVATE ${TITOP_WARN})
target_link_libraries(titop_cli PRIVATE titop m)
# MPI for `mpirun titop campaign` (Debian libopenmpi-dev): optional; AUTO uses it when found.
set(TITOP_MPI AUTO CACHE STRING "Build the MPI engine of titop campaign (ON, OFF, AUTO)")
if(NOT TITOP_MPI STREQUAL "OFF")
  if(TITOP_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS C)
  else()
    find_package(MPI QUIET COMPONENTS C)
  endif()
  if(MPI_C_FOUND)
    target_compile_definitions(titop_cli PRIVATE TITOP_HAVE_MPI)
    target_link_libraries(titop_cli PRIVATE MPI::MPI_C)
  endif()
endif()
set(TITOP_HAVE_MPI ${MPI_C_FOUND})
install(TARGETS titop_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# the Python helper scripts (--png plots, the mission report): the installed copies (relative
# to the executable), else the source tree's
file(RELATIVE_PATH TITOP_SCRIPT_DIR_REL "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/titop")
target_compile_definitions(titop_cli PRIVATE TITOP_SCRIPT_DIR_REL="${TITOP_SCRIPT_DIR_REL}"
  TITOP_SCRIPT_DIR_SRC="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
install(FILES scripts/plot_sigma.py scripts/mission_report.py scripts/campaign_report.py scripts/report_files.py DESTINATION ${CMAKE_INSTALL_DATADIR}/titop)

# ---- install, CMake package, pkg-config -----------------------------------
install(TARGETS titop titop_static EXPORT titopTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/titop DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT titopTargets NAMESPACE titop:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/titop)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/titopConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/titopConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/titop)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/titopConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/titopConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/titopConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/titop)
# relocatable: the prefix is found from the .pc file's own location
file(RELATIVE_PATH TITOP_PC_RELPREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
configure_file(cmake/titop.pc.in ${CMAKE_CURRENT_BINARY_DIR}/titop.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/titop.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- tests, examples, benchmarks ------------------------------------------
if(TITOP_BUILD_TESTS OR TITOP_BUILD_EXAMPLES)
  enable_testing()
endif()
if(TITOP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(TITOP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TITOP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
