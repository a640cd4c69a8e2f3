# Benchmarks (Google Benchmark). Not CTest tests: deploy/bench.sh runs them
# with repetitions and collects medians into build/bench/results.json.
function(mimic_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

mimic_add_bench(wire_bench SOURCES wire_bench.cc LIBS mimic_proto mimic_motor)
mimic_add_bench(track_bench SOURCES track_bench.cc LIBS mimic_track)
mimic_add_bench(codec_bench SOURCES codec_bench.cc LIBS mimic_codec mimic_surface)
target_compile_definitions(codec_bench PRIVATE MIMIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mimic_add_bench(mapping_bench SOURCES mapping_bench.cc LIBS mimic_map)
mimic_add_bench(face_bench SOURCES face_bench.cc LIBS mimic_face)
mimic_add_bench(render_bench SOURCES render_bench.cc LIBS mimic_render mimic_face)
mimic_add_bench(calibration_bench SOURCES calibration_bench.cc LIBS mimic_calib mimic_capture)
