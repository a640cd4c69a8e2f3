mimic_add_test(appearance_test SOURCES appearance_test.cc
               LIBS mimic_appearance mimic_face opencv_core opencv_imgcodecs opencv_imgproc)
