find_package(GTest REQUIRED)
include(GoogleTest)

# Where tests find checked-in data and write their outputs (diff images on failure).
set(FASTSHADE_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(FASTSHADE_TEST_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${FASTSHADE_TEST_OUT})

function(fastshade_add_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE fastshade fastshade_flags hwy::hwy GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FASTSHADE_TEST_DATA="${FASTSHADE_TEST_DATA}" FASTSHADE_TEST_OUT="${FASTSHADE_TEST_OUT}"
    FASTSHADE_CLI="$<TARGET_FILE:fastshade_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# --- core pipeline (raster, shading, render) ---
# --- io (loaders, scene file, images, CLI errors) ---
# --- llvmpipe comparison ---
