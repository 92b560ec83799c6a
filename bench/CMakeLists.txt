find_package(benchmark REQUIRED)

# Micro-benchmarks of the pipeline's stages (Google Benchmark). Frame-level numbers come
# from `fastshade bench`; comparisons against llvmpipe live beside this file.
add_executable(fastshade_microbench bench_pipeline.cc bench_gouraud_spans.cc)
target_include_directories(fastshade_microbench PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(fastshade_microbench PRIVATE fastshade fastshade_flags hwy::hwy benchmark::benchmark)
# tests/test_scenes.h (included above) finds the bunny from the tests' data folder.
target_compile_definitions(fastshade_microbench PRIVATE FASTSHADE_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")

# The figures of docs/HIGHLIGHTS.md (METHODS.md §4 and §9): images, errors, adaptive speedups.
add_executable(fastshade_highlight_report highlight_report.cc)
target_include_directories(fastshade_highlight_report PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(fastshade_highlight_report PRIVATE FASTSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FASTSHADE_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(fastshade_highlight_report PRIVATE fastshade fastshade_flags)

# Which model files of a corpus carry colours or textures (bench/contact_sheet.py).
add_executable(fastshade_scan_colours scan_colours.cc)
target_link_libraries(fastshade_scan_colours PRIVATE fastshade_flags assimp::assimp)
