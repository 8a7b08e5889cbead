# Tests of the trajectory optimiser (usv_node/optimisation).
tandem_add_test(trajectory_optimiser_test SOURCES trajectory_optimiser_test.cpp LIBS tandem_optimisation tandem_sim)
