# The llvmpipe comparison: fastshade_osmesa renders a fastshade Scene with Mesa's llvmpipe
# (OSMesa, no window system) for the PSNR tests and the benchmarks. It needs libosmesa6-dev
# and libgl-dev (for GL/glext.h); without them the comparison is skipped, not an error.
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
find_path(FASTSHADE_GLEXT_INCLUDE_DIR GL/glext.h)
if(NOT OSMESA_FOUND OR NOT FASTSHADE_GLEXT_INCLUDE_DIR)
  message(STATUS "OSMesa or GL/glext.h not found (install libosmesa6-dev libgl-dev): "
                 "skipping fastshade_osmesa and test_llvmpipe")
  return()
endif()

# Only libOSMesa, not libGL: every GL function comes from OSMesaGetProcAddress (see the source).
add_executable(fastshade_osmesa osmesa_render.cc)
target_include_directories(fastshade_osmesa PRIVATE ${FASTSHADE_GLEXT_INCLUDE_DIR})
target_link_libraries(fastshade_osmesa PRIVATE fastshade fastshade_flags PkgConfig::OSMESA)

fastshade_add_test(test_llvmpipe test_llvmpipe.cc)
add_dependencies(test_llvmpipe fastshade_osmesa)
target_compile_definitions(test_llvmpipe PRIVATE FASTSHADE_OSMESA="$<TARGET_FILE:fastshade_osmesa>")
