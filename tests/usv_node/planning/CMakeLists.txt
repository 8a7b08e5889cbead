# Tests of the path planner (usv_node/planning), one executable per unit.
tandem_add_test(planner_config_test SOURCES planner_config_test.cpp LIBS tandem_planning)
tandem_add_test(hull_turning_test SOURCES hull_turning_test.cpp LIBS tandem_planning)
tandem_add_test(planning_path_test SOURCES path_test.cpp LIBS tandem_planning)
tandem_add_test(dubins_curve_test SOURCES dubins_curve_test.cpp LIBS tandem_planning)
tandem_add_test(collision_checker_test SOURCES collision_checker_test.cpp LIBS tandem_planning tandem_sim)
tandem_add_test(motion_primitives_test SOURCES motion_primitives_test.cpp LIBS tandem_planning)
tandem_add_test(trajectory_builder_test SOURCES trajectory_builder_test.cpp LIBS tandem_planning)
tandem_add_test(heuristics_test SOURCES heuristics_test.cpp LIBS tandem_planning tandem_sim)
