find_package(PNG REQUIRED)  # the round-trip test reads PNGs with libpng directly
add_library(mimic_render_test_mesh STATIC test_mesh.cc)
target_link_libraries(mimic_render_test_mesh PUBLIC mimic_base Eigen3::Eigen)
mimic_add_test(png_test SOURCES png_test.cc LIBS mimic_render PNG::PNG)
mimic_add_test(camera_test SOURCES camera_test.cc LIBS mimic_render)
mimic_add_test(materials_test SOURCES materials_test.cc LIBS mimic_render)
mimic_add_test(render_no_display_test SOURCES no_display_test.cc LIBS mimic_render)
mimic_add_test(render_test SOURCES render_test.cc LIBS mimic_render mimic_render_test_mesh
               LABELS gl XVFB)
