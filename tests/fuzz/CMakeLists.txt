# Fuzz targets. Each target is a file defining LLVMFuzzerTestOneInput and a
# seed corpus in tests/fuzz/corpus/<name>/.
#   - Each builds with replay_main.cc as a CTest test that feeds every corpus
#     and regression file (regressions/<name>/, saved by deploy/fuzz.sh when a
#     run crashes) through the target, so crashes found once stay fixed
#     (label: fuzz-replay).
#   - With -DMIMIC_FUZZ=ON (needs CMAKE_CXX_COMPILER=clang++) each also builds
#     as a libFuzzer binary in <build>/fuzz/; deploy/fuzz.sh runs them. The
#     replay then runs on the same sanitized libraries (build-asan/).
function(mimic_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(MIMIC_FUZZ)
    mimic_fuzz_instrument(${F_LIBS})
    add_executable(${name} ${F_SOURCES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE ${F_LIBS})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
  add_executable(${name}_replay ${F_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cc)
  target_link_libraries(${name}_replay PRIVATE ${F_LIBS})
  set_target_properties(${name}_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name}_replay COMMAND ${name}_replay ${corpus} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  set_tests_properties(${name}_replay PROPERTIES LABELS fuzz-replay)
endfunction()

# With MIMIC_FUZZ, libFuzzer's coverage hooks (-fsanitize=fuzzer-no-link) go
# on every library the fuzz targets link, so libFuzzer is guided by the
# decoders' branches, not only by a target's own file; and on those only:
# they keep small functions from being inlined, and on every library the
# sanitizer tests of the other code ran several times slower (the face's
# physics test over 7 minutes instead of 2).
function(mimic_fuzz_instrument)
  set(todo ${ARGN})
  set(seen)
  while(todo)
    list(POP_FRONT todo lib)
    if(NOT TARGET ${lib} OR lib IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${lib})
    get_target_property(imported ${lib} IMPORTED)
    get_target_property(type ${lib} TYPE)
    if(imported OR type STREQUAL "INTERFACE_LIBRARY")
      continue()
    endif()
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
    get_target_property(deps ${lib} LINK_LIBRARIES)
    if(deps)
      list(APPEND todo ${deps})
    endif()
  endwhile()
endfunction()

# Targets are added below as their decoders land:
# mimic_add_fuzzer(<name> SOURCES <name>.cc LIBS <libs>)
mimic_add_fuzzer(datagram_fuzzer SOURCES datagram_fuzzer.cc LIBS mimic_playout mimic_transport)
mimic_add_fuzzer(handshake_fuzzer SOURCES handshake_fuzzer.cc LIBS mimic_transport)
mimic_add_fuzzer(codec_decoder_fuzzer SOURCES codec_decoder_fuzzer.cc LIBS mimic_codec)
# Its seeds from real encoder output (make_codec_seeds.cc says how to run it).
add_executable(codec_seeds make_codec_seeds.cc)
target_link_libraries(codec_seeds PRIVATE mimic_codec mimic_surface)
set_target_properties(codec_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
mimic_add_fuzzer(profile_loader_fuzzer SOURCES profile_loader_fuzzer.cc LIBS mimic_profile)
mimic_add_fuzzer(appearance_parser_fuzzer SOURCES appearance_parser_fuzzer.cc
                 LIBS mimic_appearance mimic_face)
