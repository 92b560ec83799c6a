# libFuzzer targets (FASTSHADE_FUZZ=ON, the "fuzz" preset: clang with
# -fsanitize=fuzzer,address,undefined). Run them with tests/fuzz/run_fuzz.sh; what they
# check and what they found is in docs/ROBUSTNESS.md.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FASTSHADE_FUZZ needs clang (libFuzzer): use the 'fuzz' preset")
endif()

function(fastshade_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE fastshade fastshade_flags)
  add_dependencies(${name} fastshade_importers)  # loaded at run time for assimp's formats and draco
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# One loader target per format family; the source is the same, the file extension differs.
foreach(format obj ply stl gltf)
  fastshade_add_fuzzer(fuzz_${format} fuzz_model.cc)
  target_compile_definitions(fuzz_${format} PRIVATE FASTSHADE_FUZZ_EXT=".${format}")
endforeach()
fastshade_add_fuzzer(fuzz_scene fuzz_scene.cc)
fastshade_add_fuzzer(fuzz_render fuzz_render.cc)
