# The criterion-versus-success report: reads trials through the campaign store's reader
# (campaign::readTrials), never its own SQL; no physics is run. Its plots come from
# report_plots.py (matplotlib) beside this file, run by the report.
add_library(gripsim_report
  src/report.cpp
  src/report_prepare.cpp
  src/report_criteria.cpp
  src/report_selection.cpp
  src/report_shapes.cpp
  src/report_engines.cpp
  src/report_verdict.cpp
  src/report_stats.cpp
  src/learned_model.cpp
  src/report_write.cpp
)
target_include_directories(gripsim_report PUBLIC include)
target_link_libraries(gripsim_report PUBLIC gripsim_campaign gripsim_core)
target_compile_definitions(gripsim_report PRIVATE GRIPSIM_REPORT_PLOTS="${CMAKE_CURRENT_SOURCE_DIR}/report_plots.py")
