# mimic_render: draws a FaceMesh with OpenGL 3.3 core (GLFW for the window
# or hidden context, libepoxy for GL entry points), writes PNGs (libpng) and
# rasterises text (FreeType) for the call's windows.
# Platform glue (glfw_context) and GL drawing (gl_face_pass) are separate;
# camera, materials, image and png need no GL. Never links OpenCV.
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
add_library(mimic_render STATIC
  image.cc png.cc camera.cc materials.cc glfw_context.cc gl_face_pass.cc gl_overlay.cc face_renderer.cc text_painter.cc)
target_link_libraries(mimic_render
  PUBLIC mimic_motor mimic_base Eigen3::Eigen
  PRIVATE glfw PkgConfig::EPOXY PNG::PNG Freetype::Freetype)
target_sources(mimic_render PRIVATE image_window.cc)
