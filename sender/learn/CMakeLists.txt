# mimic_learn: views learned during the call — the labelled
# sample store and the worker that cuts views and refits read-outs.
add_library(mimic_learn STATIC sample_store.cc online_learner.cc)
target_link_libraries(mimic_learn PUBLIC mimic_calib mimic_track mimic_map mimic_observe
  mimic_base Eigen3::Eigen opencv_core Threads::Threads)
