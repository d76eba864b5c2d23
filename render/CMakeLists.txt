# sph_render: the only code of the project that includes VTK.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel IOXML IOImage ImagingCore FiltersSources
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation RenderingContextOpenGL2
  ChartsCore ViewsContext2D InteractionStyle)
find_package(X11)
# ISA-L's igzip compresses the frames' PNG data (Debian: libisal-dev), seven times faster than
# zlib at the settings chosen in src/png_file.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)

add_library(sph_render
  src/chart.cpp
  src/energy_plot.cpp
  src/frame_renderer.cpp
  src/headless_display.cpp
  src/movie.cpp
  src/output_worker.cpp
  src/pixel_rows.cpp
  src/png_file.cpp
  src/visual_outputs.cpp
  src/visual_pipeline.cpp
  src/vtk_files.cpp
  src/vtp_series.cpp
)
target_include_directories(sph_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_render PUBLIC sph_core ${VTK_LIBRARIES} PRIVATE Threads::Threads PkgConfig::ISAL)
if(X11_FOUND)
  target_link_libraries(sph_render PRIVATE X11::X11 X11::Xau)
endif()
vtk_module_autoinit(TARGETS sph_render MODULES ${VTK_LIBRARIES})

