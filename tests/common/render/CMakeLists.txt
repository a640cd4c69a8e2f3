find_package(PNG REQUIRED)  # the round-trip test reads PNGs with libpng directly
add_library(mimic_render_test_mesh STATIC test_mesh.cc)
target_link_libraries(mimic_render_test_mesh PUBLIC mimic_base Eigen3::Eigen)
mimic_add_test(png_test SOURCES png_test.cc LIBS mimic_render PNG::PNG)
mimic_add_test(camera_test SOURCES camera_test.cc LIBS mimic_render)
mimic_add_test(materials_test SOURCES materials_test.cc LIBS mimic_render mimic_face)
mimic_add_test(render_no_display_test SOURCES no_display_test.cc LIBS mimic_render)
mimic_add_test(render_test SOURCES render_test.cc LIBS mimic_render mimic_render_test_mesh
               LABELS gl XVFB)
mimic_add_test(face_render_test SOURCES face_render_test.cc LIBS mimic_render mimic_face
               LABELS gl XVFB)
# The tool end to end (needs a display for its rendering cases).
add_test(NAME mimic_face_cli_test
  COMMAND ${PROJECT_SOURCE_DIR}/deploy/with-display.sh bash
          ${CMAKE_CURRENT_SOURCE_DIR}/mimic_face_cli_test.sh $<TARGET_FILE:mimic-face>)
set_tests_properties(mimic_face_cli_test PROPERTIES LABELS "gl;apps")
mimic_add_test(image_window_test SOURCES image_window_test.cc LIBS mimic_render LABELS gl XVFB)
mimic_add_test(text_painter_test SOURCES text_painter_test.cc LIBS mimic_render)
mimic_add_test(overlay_window_test SOURCES overlay_window_test.cc LIBS mimic_render
               mimic_render_test_mesh LABELS gl XVFB)
mimic_add_test(face_texture_render_test SOURCES face_texture_render_test.cc
               LIBS mimic_render mimic_face mimic_appearance opencv_core opencv_imgcodecs
               LABELS gl XVFB)
