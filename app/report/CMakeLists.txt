# robocal_report: the Qt-free VTK offscreen report renderer (PNG + JSON).
add_library(robocal_report STATIC report_placeholder.cc)
target_include_directories(robocal_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(robocal_report PUBLIC cal)
robocal_enable_warnings(robocal_report)
