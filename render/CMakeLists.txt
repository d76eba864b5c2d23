# sph_render: the only code of the project that includes VTK.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel IOXML IOImage ImagingCore FiltersSources
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation RenderingContextOpenGL2
  ChartsCore ViewsContext2D InteractionStyle)
# The OSMesa preset must not fall back silently to a VTK that renders through X only (Debian's):
# find_package takes another VTK when VTK_DIR holds none.
option(SPH_REQUIRE_OSMESA "Stop at configure unless the VTK found renders with OSMesa" OFF)
get_target_property(vtk_gl_includes VTK::RenderingOpenGL2 INTERFACE_INCLUDE_DIRECTORIES)
find_file(vtk_gl_configure vtkRenderingOpenGLConfigure.h PATHS ${vtk_gl_includes} NO_DEFAULT_PATH NO_CACHE)
set(vtk_gl_configuration "")
if(vtk_gl_configure)
  file(READ "${vtk_gl_configure}" vtk_gl_configuration)
endif()
set(SPH_VTK_HAS_OSMESA OFF)
if(vtk_gl_configuration MATCHES "\n#define VTK_OPENGL_HAS_OSMESA")
  set(SPH_VTK_HAS_OSMESA ON)
endif()
set(SPH_VTK_HAS_OSMESA ${SPH_VTK_HAS_OSMESA} PARENT_SCOPE)  # for the test of this check
if(SPH_REQUIRE_OSMESA AND NOT SPH_VTK_HAS_OSMESA)
  message(FATAL_ERROR "SPH_REQUIRE_OSMESA: the VTK found (${VTK_DIR}) does not render with OSMesa; "
    "build one with scripts/build-osmesa-vtk.sh, or use the release preset")
endif()
find_package(X11)
# ISA-L's igzip compresses the frames' PNG data (Debian: libisal-dev), seven times faster than
# zlib at the settings chosen in src/png_file.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)

add_library(sph_render
  src/chart.cpp
  src/colour_bar.cpp
  src/colour_map.cpp
  src/colour_map_tables.cpp
  src/energy_plot.cpp
  src/fonts.cpp
  src/frame_renderer.cpp
  src/headless_display.cpp
  src/movie.cpp
  src/nice_scale.cpp
  src/output_worker.cpp
  src/pixel_rows.cpp
  src/png_file.cpp
  src/visual_outputs.cpp
  src/visual_pipeline.cpp
  src/scene_style.cpp
  src/vtk_files.cpp
  src/vtp_series.cpp
)
target_include_directories(sph_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_render PUBLIC sph_core ${VTK_LIBRARIES} PRIVATE Threads::Threads PkgConfig::ISAL)
if(X11_FOUND)
  target_link_libraries(sph_render PRIVATE X11::X11 X11::Xau)
endif()
vtk_module_autoinit(TARGETS sph_render MODULES ${VTK_LIBRARIES})
# The typeface of frames and charts (Debian: fonts-dejavu-core): VTK's own Arial has no square
# brackets, which the units are written in.
find_file(SPH_FONT_FILE DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu PATH_SUFFIXES dejavu)
if(SPH_FONT_FILE)
  target_compile_definitions(sph_render PRIVATE SPH_FONT_FILE="${SPH_FONT_FILE}")
else()
  message(WARNING "DejaVuSans.ttf not found (Debian: fonts-dejavu-core): frames and charts fall back to "
    "VTK's Arial, which draws square brackets as round ones")
endif()

