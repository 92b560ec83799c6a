find_package(benchmark REQUIRED)

# Micro-benchmarks of the pipeline's stages (Google Benchmark). Frame-level numbers come
# from `fastshade bench`; comparisons against llvmpipe live beside this file.
add_executable(fastshade_microbench bench_pipeline.cc bench_gouraud_spans.cc)
target_include_directories(fastshade_microbench PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(fastshade_microbench PRIVATE fastshade fastshade_flags benchmark::benchmark)
