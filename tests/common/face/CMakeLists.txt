mimic_add_test(face_geometry_test SOURCES face_geometry_test.cc LIBS mimic_face)
mimic_add_test(face_model_test SOURCES face_model_test.cc LIBS mimic_face)
mimic_add_test(face_dynamics_test SOURCES face_dynamics_test.cc LIBS mimic_face)
mimic_add_test(expressions_test SOURCES expressions_test.cc LIBS mimic_face)
