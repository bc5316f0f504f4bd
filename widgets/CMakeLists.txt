# waymark_widgets: Qt panels that draw what they are given (core types only; no device I/O).
# VTK's headers stay inside map_vtk_view.cpp.
set(CMAKE_AUTOMOC ON)
find_package(VTK 9.1 REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2 RenderingFreeType
             InteractionStyle RenderingCore CommonCore CommonDataModel)
add_library(waymark_widgets STATIC
  qt_image.cpp camera_view.cpp threshold_panel.cpp warped_grid_view.cpp decoded_panel.cpp
  tuning_panel.cpp param_form.cpp param_panel.cpp map_painter_view.cpp map_vtk_view.cpp device_panels.cpp
  calibration_panel.cpp mission_panel.cpp camera_settings_dialog.cpp replay_panel.cpp file_chooser.cpp map_view.h
  fleet_panel.cpp survey_panel.cpp)
target_include_directories(waymark_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(waymark_widgets PUBLIC waymark_core Qt5::Widgets Qt5::Charts
                      PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS waymark_widgets MODULES ${VTK_LIBRARIES})
