# Fuzz targets. Each target is a file defining LLVMFuzzerTestOneInput and a
# seed corpus in tests/fuzz/corpus/<name>/.
#   - With -DMIMIC_FUZZ=ON (needs CMAKE_CXX_COMPILER=clang++) each builds as a
#     libFuzzer binary in build/fuzz/; deploy/fuzz.sh runs them.
#   - Otherwise each builds with replay_main.cc as a CTest test that feeds
#     every corpus and regression file (regressions/<name>/, saved by
#     deploy/fuzz.sh when a run crashes) through the target, so crashes found
#     once stay fixed (label: fuzz-replay).
function(mimic_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(MIMIC_FUZZ)
    add_executable(${name} ${F_SOURCES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE ${F_LIBS})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  else()
    add_executable(${name}_replay ${F_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cc)
    target_link_libraries(${name}_replay PRIVATE ${F_LIBS})
    set_target_properties(${name}_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    add_test(NAME ${name}_replay COMMAND ${name}_replay ${corpus} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(${name}_replay PROPERTIES LABELS fuzz-replay)
  endif()
endfunction()

# Targets are added below as their decoders land:
# mimic_add_fuzzer(<name> SOURCES <name>.cc LIBS <libs>)
mimic_add_fuzzer(datagram_fuzzer SOURCES datagram_fuzzer.cc LIBS mimic_playout mimic_transport)
mimic_add_fuzzer(handshake_fuzzer SOURCES handshake_fuzzer.cc LIBS mimic_transport)
mimic_add_fuzzer(codec_decoder_fuzzer SOURCES codec_decoder_fuzzer.cc LIBS mimic_codec)
mimic_add_fuzzer(profile_loader_fuzzer SOURCES profile_loader_fuzzer.cc LIBS mimic_profile)
