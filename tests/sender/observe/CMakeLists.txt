mimic_add_test(observation_test SOURCES observation_test.cc LIBS mimic_observe)
mimic_add_test(fidelity_test SOURCES fidelity_test.cc LIBS mimic_observe)
# Loads the 100 MB landmark model once (a few seconds).
mimic_add_test(landmark_detector_test SOURCES landmark_detector_test.cc
               LIBS mimic_observe opencv_imgcodecs opencv_imgproc)
