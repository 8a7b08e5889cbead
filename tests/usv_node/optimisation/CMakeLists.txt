# Tests of the trajectory optimiser (usv_node/optimisation).
tandem_add_test(trajectory_optimiser_test SOURCES trajectory_optimiser_test.cpp LIBS tandem_optimisation tandem_sim)
tandem_add_test(optimised_tracking_test SOURCES optimised_tracking_test.cpp
                LIBS tandem_optimisation tandem_control tandem_sim)
