# The tracker (shared/tracking): the assignment solver, GOSPA and the scorer,
# the filters, the measurements, the tracker, and scenario runs on the
# simulator's world (tracking_harness.hpp, shared with bench/tracking).
tandem_add_test(tracking_test
  SOURCES assignment_test.cpp gospa_test.cpp motion_filter_test.cpp measurements_test.cpp tracker_test.cpp
  LIBS tandem_tracking)
tandem_add_test(tracking_scenarios_test SOURCES tracking_scenarios_test.cpp LIBS tandem_tracking tandem_sim)
