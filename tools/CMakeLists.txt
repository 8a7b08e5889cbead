# Tools around the perception network.
# The scenes it is trained and tested on (shared with its benchmark and tests).
add_library(tandem_dataset STATIC dataset_scenes.cpp)
target_link_libraries(tandem_dataset PUBLIC tandem_sim PRIVATE tandem_warnings)

# The labelled data set (used by tools/train_segmenter.sh).
add_executable(render_dataset render_dataset.cpp)
target_link_libraries(render_dataset PRIVATE tandem_dataset CLI11::CLI11 ${OpenCV_LIBS} tandem_warnings)

# Fits the classical baseline segmenter to the same training images.
add_executable(fit_classical_segmenter fit_classical_segmenter.cpp)
target_link_libraries(fit_classical_segmenter PRIVATE tandem_perception CLI11::CLI11 tandem_warnings)

# A mission's record and its report (plots, figures), the same for a run over
# DDS (recorder) and an in-process one; the experiments' comparison figures.
add_library(tandem_report STATIC mission_log.cpp mission_report.cpp plot.cpp experiment_figures.cpp)
target_link_libraries(tandem_report PUBLIC tandem_sim tandem_tracking ${OpenCV_LIBS} PRIVATE tandem_warnings)
add_executable(recorder recorder.cpp)
target_link_libraries(recorder PRIVATE tandem_report tandem_dds tandem_warnings)
add_executable(make_report make_report.cpp)
target_link_libraries(make_report PRIVATE tandem_report CLI11::CLI11 tandem_warnings)

# One mission in one process on simulated time (the nodes' libraries stepped
# together), and its command-line front end.
add_library(tandem_runner STATIC mission_runner.cpp)
target_link_libraries(tandem_runner PUBLIC tandem_report tandem_usv_config tandem_uav_config tandem_sim_config
                      PRIVATE spdlog::spdlog tandem_warnings)
add_executable(run_mission run_mission.cpp)
target_link_libraries(run_mission PRIVATE tandem_runner CLI11::CLI11 tandem_warnings)

# The encounters with other vessels scored by the rules of the road, and the
# tool that sails the encounter scenarios and tables their scores.
add_library(tandem_encounters STATIC encounter_scores.cpp encounter_figure.cpp)
target_link_libraries(tandem_encounters PUBLIC tandem_report tandem_planning PRIVATE tandem_warnings)
add_library(tandem_encounter_set STATIC encounter_set.cpp)
target_link_libraries(tandem_encounter_set PUBLIC tandem_runner tandem_encounters PRIVATE tandem_warnings)
add_executable(run_encounters run_encounters.cpp)
target_link_libraries(run_encounters PRIVATE tandem_encounter_set CLI11::CLI11 spdlog::spdlog tandem_warnings)

# The paper's experiments: batches of in-process missions, their CSV and tables.
add_library(tandem_experiments STATIC experiments.cpp)
target_link_libraries(tandem_experiments PUBLIC tandem_runner PRIVATE tandem_warnings)
add_executable(run_experiments run_experiments.cpp)
target_link_libraries(run_experiments PRIVATE tandem_experiments tandem_encounter_set CLI11::CLI11 spdlog::spdlog tandem_warnings)
