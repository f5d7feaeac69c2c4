apprentice_test(plot_test SOURCES plot_test.cc DEPS apprentice_monitor LABELS unit)
target_compile_definitions(plot_test PRIVATE APPRENTICE_MONITOR="$<TARGET_FILE:apprentice-monitor>")
add_dependencies(plot_test apprentice-monitor)
apprentice_test(monitor_test SOURCES monitor_test.cc DEPS apprentice_monitor LABELS integration TIMEOUT 120)
target_compile_definitions(monitor_test PRIVATE APPRENTICE_MONITOR="$<TARGET_FILE:apprentice-monitor>"
  APPRENTICE_CTL="$<TARGET_FILE:apprentice-ctl>")
add_dependencies(monitor_test apprentice-monitor apprentice-ctl)
