# Sender-side measuring tools over the observer library (sender/observe).
add_executable(mimic-observe mimic_observe_main.cc)
target_link_libraries(mimic-observe PRIVATE mimic_observe)
add_executable(mimic-fidelity mimic_fidelity_main.cc)
target_link_libraries(mimic-fidelity PRIVATE mimic_observe)
foreach(tool mimic-observe mimic-fidelity)
  target_compile_definitions(${tool} PRIVATE MIMIC_VERSION="${PROJECT_VERSION}")
endforeach()
