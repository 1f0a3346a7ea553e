# reachlab::widgets — Qt/VTK views: stereo image views with overlays, 3D scene, charts,
# panels. VTK and Qt are PRIVATE where possible; no HDF5; starts no threads.
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTOUIC ON)
set(CMAKE_AUTORCC ON)
file(GLOB_RECURSE widget_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h)
reachlab_add_library(reachlab_widgets reachlab::widgets ${widget_headers})
target_link_libraries(reachlab_widgets PUBLIC reachlab::sessions Qt5::Widgets ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS reachlab_widgets MODULES ${VTK_LIBRARIES})
