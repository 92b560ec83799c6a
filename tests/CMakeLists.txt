find_package(GTest REQUIRED)
include(GoogleTest)

# Where tests find checked-in data and write their outputs (diff images on failure).
set(FASTSHADE_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(FASTSHADE_TEST_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${FASTSHADE_TEST_OUT})

function(fastshade_add_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE fastshade fastshade_flags hwy::hwy GTest::gmock GTest::gtest GTest::gtest_main)
  add_dependencies(${name} fastshade_importers)  # loaded at run time for assimp's formats
  target_compile_definitions(${name} PRIVATE
    FASTSHADE_TEST_DATA="${FASTSHADE_TEST_DATA}" FASTSHADE_TEST_OUT="${FASTSHADE_TEST_OUT}"
    FASTSHADE_CLI="$<TARGET_FILE:fastshade_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# --- core pipeline (raster, shading, render) ---
fastshade_add_test(test_raster test_raster.cc)
fastshade_add_test(test_render test_render.cc)
fastshade_add_test(test_view test_view.cc)
fastshade_add_test(test_antialias test_antialias.cc)
fastshade_add_test(test_materials test_materials.cc)
fastshade_add_test(test_parallel test_parallel.cc)
fastshade_add_test(test_cli test_cli.cc)
add_dependencies(test_cli fastshade_cli)
# The JSON lines of `bench --json` are parsed back; the plot scripts are run from bench/.
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE FASTSHADE_BENCH_DIR="${PROJECT_SOURCE_DIR}/bench")
fastshade_add_test(test_golden test_golden.cc)
fastshade_add_test(test_specular test_specular.cc)
add_dependencies(test_specular fastshade_cli)
fastshade_add_test(test_gouraud_methods test_gouraud_methods.cc)
fastshade_add_test(test_highlights test_highlights.cc)
add_dependencies(test_highlights fastshade_cli)
fastshade_add_test(test_phong_methods test_phong_methods.cc)
fastshade_add_test(test_methods test_methods.cc)
# --- io (loaders, scene file, images, CLI errors) ---
fastshade_add_test(test_loaders test_loaders.cc)
fastshade_add_test(test_gltf_reader test_gltf_reader.cc)
fastshade_add_test(test_obj_reader test_obj_reader.cc)
fastshade_add_test(test_formats test_formats.cc)
fastshade_add_test(test_scene_json test_scene_json.cc)
fastshade_add_test(test_image_io test_image_io.cc)
fastshade_add_test(test_teapot test_teapot.cc)
# --- hard cases: numeric robustness, resource limits, output safety (docs/ROBUSTNESS.md) ---
fastshade_add_test(test_robustness test_robustness.cc)
add_dependencies(test_robustness fastshade_cli)
# --- llvmpipe comparison ---
add_subdirectory(llvmpipe)

# --- the installed package: find_package(fastshade) from a consumer project ---
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)

# --- layers: util <- geometry <- raster <- shade <- render, io on geometry (tests/check_layers.py) ---
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(FASTSHADE_CHECK_LAYERS ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py)
add_test(NAME LayerCheck.RepositoryIsClean COMMAND ${FASTSHADE_CHECK_LAYERS} ${PROJECT_SOURCE_DIR})
add_test(NAME LayerCheck.GoodFixtureIsClean COMMAND ${FASTSHADE_CHECK_LAYERS} ${FASTSHADE_TEST_DATA}/layers/good)
# The bad fixture must fail with the expected lines. A matched regex overrides the exit
# status, so each also matches the summary the script prints only when it exits 1.
add_test(NAME LayerCheck.FindsABackwardInclude COMMAND ${FASTSHADE_CHECK_LAYERS} ${FASTSHADE_TEST_DATA}/layers/bad)
set_tests_properties(LayerCheck.FindsABackwardInclude PROPERTIES PASS_REGULAR_EXPRESSION
  "(^|\n)src/geometry/a\\.h:3: geometry must not include render/x\\.h \\(render\\)\n(.*\n)?layer check failed: ")
add_test(NAME LayerCheck.FindsEveryKindOfProblem COMMAND ${FASTSHADE_CHECK_LAYERS} ${FASTSHADE_TEST_DATA}/layers/bad)
set_tests_properties(LayerCheck.FindsEveryKindOfProblem PROPERTIES PASS_REGULAR_EXPRESSION
  "^src/misc/: not a known layer [^\n]*
src/geometry/a\\.h:3: geometry must not include render/x\\.h \\(render\\)
src/geometry/b\\.h:2: geometry must not include \\.\\./render/x\\.h \\(render\\)
src/geometry/c\\.h:2: geometry must not include <render/x\\.h> \\(render\\)
src/io/loader\\.cc:2: io must not include shade/s\\.h \\(shade\\)
src/raster/stale\\.cc:1: stale include raster/gone\\.h \\(no such file src/raster/gone\\.h\\)
include/fastshade/api\\.h:2: fastshade must not include util/u\\.h \\(util\\)
layer check failed: 7 problem")

# --- the installed thumbnailer, run by its Exec line inside bubblewrap (tests/thumbnailer_sandbox.py) ---
add_test(NAME thumbnailer_sandbox
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/thumbnailer_sandbox.py ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(thumbnailer_sandbox PROPERTIES TIMEOUT 300)

# --- the Python module (python/tests, pytest): the build's package, against the command ---
if(FASTSHADE_BUILD_PYTHON)
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python_tests PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;FASTSHADE_CLI=$<TARGET_FILE:fastshade_cli>;FASTSHADE_TEST_DATA=${FASTSHADE_TEST_DATA}")
endif()
