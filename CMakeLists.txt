cmake_minimum_required(VERSION 3.25)
project(fastshade VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FASTSHADE_WERROR "Treat warnings as errors" OFF)
option(FASTSHADE_BUILD_TESTS "Build the tests" ON)
option(FASTSHADE_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(FASTSHADE_BUILD_PYTHON "Build the Python module (pybind11)" ON)
option(FASTSHADE_SANITIZE "Build with ASan+UBSan" OFF)
option(FASTSHADE_TSAN "Build with ThreadSanitizer" OFF)
option(FASTSHADE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ASan+UBSan)" OFF)
# The parallel loops on std::thread instead of oneTBB (src/util/parallel.h): the tsan
# preset turns it on, because TSan cannot see inside Debian's uninstrumented libtbb.
option(FASTSHADE_STD_THREADS "Run the parallel loops on std::thread instead of oneTBB (for TSan)" OFF)

include(GNUInstallDirs)

find_package(PkgConfig REQUIRED)
find_package(hwy REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
find_package(assimp REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json REQUIRED)
# The glTF reader: its JSON (simdjson) and KHR_draco_mesh_compression (draco).
find_package(simdjson REQUIRED)
find_package(draco REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)

# One set of flags for everything we compile. -ffp-contract=off keeps a*b+c two roundings
# on every target, so the SIMD kernels and the scalar reference compute the same floats.
add_library(fastshade_flags INTERFACE)
target_compile_options(fastshade_flags INTERFACE -Wall -Wextra -Wshadow -Wno-psabi -ffp-contract=off
  $<$<BOOL:${FASTSHADE_WERROR}>:-Werror>)
if(FASTSHADE_SANITIZE)
  # float-cast-overflow (not in GCC's "undefined"): a NaN or out-of-range float converted
  # to an integer, e.g. a NaN intensity reaching an 8-bit pixel, is reported.
  target_compile_options(fastshade_flags INTERFACE -fsanitize=address,undefined,float-cast-overflow
    -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(fastshade_flags INTERFACE -fsanitize=address,undefined,float-cast-overflow)
endif()
if(FASTSHADE_TSAN)
  target_compile_options(fastshade_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(fastshade_flags INTERFACE -fsanitize=thread)
  if(NOT FASTSHADE_STD_THREADS)
    message(WARNING "FASTSHADE_TSAN without FASTSHADE_STD_THREADS: TSan cannot see oneTBB's "
                    "synchronization and reports every parallel loop's results (use the tsan preset)")
  endif()
endif()
# On fastshade_flags, so every translation unit we compile sees the same parallel.h.
target_compile_definitions(fastshade_flags INTERFACE FASTSHADE_STD_THREADS=$<BOOL:${FASTSHADE_STD_THREADS}>)
if(FASTSHADE_FUZZ)
  # Coverage instrumentation for everything we compile; the fuzz targets link libFuzzer.
  target_compile_options(fastshade_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(fastshade_flags INTERFACE -fsanitize=address,undefined)
endif()

# A shared library, so that the importers module (below) sits beside it and is found
# there, whatever executable or Python module loads the library.
add_library(fastshade SHARED
  # util <- geometry <- raster <- shade <- render; io beside them on geometry (docs/ARCHITECTURE.md)
  src/util/parallel.cc
  src/geometry/math.cc
  src/geometry/mesh.cc
  src/geometry/face_geometry.cc
  src/geometry/camera.cc
  src/geometry/clip.cc
  src/raster/setup.cc
  src/raster/bin.cc
  src/shade/methods.cc
  src/shade/frame_shading.cc
  src/shade/specular.cc
  src/shade/specular_error.cc
  src/shade/specular_simd.cc
  src/shade/highlight.cc
  src/shade/highlight_split.cc
  src/shade/adaptive.cc
  src/shade/phong_blocks.cc
  src/shade/phong_span_kernels.cc
  src/shade/gouraud_span_kernels.cc
  src/shade/reference/tile_reference.cc
  src/render/vertex_stage.cc
  src/render/triangle_stage.cc
  src/render/tile_worker.cc
  src/render/renderer.cc
  src/render/overrides.cc
  src/io/model_loader.cc src/io/reader_util.cc src/io/obj_reader.cc
  src/io/ply_reader.cc src/io/stl_reader.cc src/io/gltf_reader.cc src/io/assimp_formats.cc
  src/io/gltf_mesh.cc src/io/importers.cc
  src/io/scene_json.cc
  src/io/image_io.cc
  src/io/read_file.cc
  src/io/teapot.cc
  src/io/builtin_scene.cc
)
add_library(fastshade::fastshade ALIAS fastshade)
target_include_directories(fastshade
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fastshade
  PRIVATE $<BUILD_INTERFACE:fastshade_flags> hwy::hwy hwy::hwy_contrib tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json PkgConfig::SPNG
    simdjson::simdjson ${CMAKE_DL_LIBS}
  PRIVATE Threads::Threads  # the std::thread backend of src/util/parallel.cc
  PUBLIC TBB::tbb)
set_target_properties(fastshade PROPERTIES PUBLIC_HEADER "" VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Calls inside the library bind to the library's own functions (no interposition through
# the PLT), as they did when it was a static library.
target_compile_options(fastshade PRIVATE -fno-semantic-interposition)
target_link_options(fastshade PRIVATE -Wl,-Bsymbolic-functions)

# The importers module: assimp (every format it reads) and draco (compressed glTF), loaded
# by the library on the first file that needs them (src/io/importers.h), so that a process
# that never meets such a file does not pay their start-up.
add_library(fastshade_importers MODULE src/io/importers_module.cc src/io/assimp_reader.cc src/io/gltf_draco.cc)
target_include_directories(fastshade_importers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fastshade_importers PRIVATE fastshade fastshade_flags assimp::assimp draco::draco)
set_target_properties(fastshade_importers PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_executable(fastshade_cli tools/fastshade/main.cc tools/fastshade/bench.cc tools/fastshade/brdf.cc tools/fastshade/methods.cc tools/fastshade/formats.cc
  tools/fastshade/huge_pages.cc tools/fastshade/render_file.cc tools/fastshade/thumbnail.cc
  tools/fastshade/batch.cc)
set_target_properties(fastshade_cli PROPERTIES OUTPUT_NAME fastshade)
target_include_directories(fastshade_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fastshade_cli PRIVATE fastshade fastshade_flags hwy::hwy)
target_link_libraries(fastshade_cli PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(fastshade_cli fastshade_importers)  # what the command loads for most formats
# Installed, the command finds the library (and the library its module) under its prefix.
set_target_properties(fastshade_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

add_executable(fastshade_example examples/render_model.cc)
target_link_libraries(fastshade_example PRIVATE fastshade fastshade_flags)

# Install: the library, its headers and a CMake package for find_package(fastshade).
install(TARGETS fastshade EXPORT fastshadeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS fastshade_importers LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS fastshade_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The plots of `fastshade brdf --samples` and `fastshade bench --method all --json` (matplotlib).
install(PROGRAMS bench/plot_brdf.py bench/plot_quality_speed.py DESTINATION ${CMAKE_INSTALL_DATADIR}/fastshade)
install(DIRECTORY include/fastshade DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Desktop thumbnails (freedesktop): the thumbnailer entry, whose Exec names the installed
# command under the prefix given at install time (cmake --install --prefix), and the MIME
# types Debian's shared-mime-info lacks (then: update-mime-database PREFIX/share/mime).
install(CODE "set(FASTSHADE_THUMBNAILER_EXEC \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/fastshade\")
  configure_file(\"${CMAKE_CURRENT_SOURCE_DIR}/data/fastshade.thumbnailer.in\"
                 \"${CMAKE_CURRENT_BINARY_DIR}/fastshade.thumbnailer\" @ONLY)")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fastshade.thumbnailer DESTINATION ${CMAKE_INSTALL_DATADIR}/thumbnailers)
install(FILES data/fastshade-mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME fastshade.xml)
install(EXPORT fastshadeTargets NAMESPACE fastshade:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fastshade)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/fastshadeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/fastshadeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fastshade)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fastshadeConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fastshadeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fastshadeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fastshade)

# Debian's python3, for which python3-numpy and the rest are packaged, over an interpreter
# earlier on PATH (pyenv, a venv) unless one is named with -DPython3_EXECUTABLE.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
if(FASTSHADE_BUILD_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
  add_subdirectory(python)
endif()

if(FASTSHADE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FASTSHADE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FASTSHADE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
