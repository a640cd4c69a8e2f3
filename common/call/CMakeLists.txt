# mimic-call: one party of a two-party call — its receiver and sender as
# child processes (call_party.h), with mimic-send's calibration flags.
add_executable(mimic-call mimic_call_main.cc call_party.cc call_voice.cc)
target_link_libraries(mimic-call PRIVATE mimic_calibration_flags mimic_transport mimic_map
  mimic_base)
