# cb_report: reads flattening trial records and writes tables, CSVs, JSON and SVG plots
# (among them Kaplan-Meier curves of censored time-to-event figures, km_plot.h).
add_library(cb_report
  flatten_report.cpp
  flatten_report_plots.cpp
  km_plot.cpp
  svg.cpp
  trials.cpp
)
target_include_directories(cb_report PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_report PUBLIC cb_stats cb_cell cb_episode nlohmann_json::nlohmann_json)
cb_warnings(cb_report)
