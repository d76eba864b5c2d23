# sph_render: the only code of the project that includes VTK.
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel IOXML IOImage ImagingCore FiltersSources
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation RenderingContextOpenGL2
  ChartsCore ViewsContext2D InteractionStyle)
find_package(X11)

add_library(sph_render
  src/chart.cpp
  src/energy_plot.cpp
  src/frame_renderer.cpp
  src/headless_display.cpp
  src/movie.cpp
  src/output_worker.cpp
  src/visual_outputs.cpp
  src/vtk_files.cpp
  src/vtp_series.cpp
)
target_include_directories(sph_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_render PUBLIC sph_core ${VTK_LIBRARIES} PRIVATE Threads::Threads)
if(X11_FOUND)
  target_link_libraries(sph_render PRIVATE X11::X11 X11::Xau)
endif()
vtk_module_autoinit(TARGETS sph_render MODULES ${VTK_LIBRARIES})

