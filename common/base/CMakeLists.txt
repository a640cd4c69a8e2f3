add_library(mimic_base STATIC status.cc clock.cc log.cc flags.cc file.cc progress.cc crc32.cc thread_priority.cc)
target_include_directories(mimic_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mimic_base PUBLIC Threads::Threads)
target_compile_definitions(mimic_base PRIVATE MIMIC_VERSION="${PROJECT_VERSION}")
