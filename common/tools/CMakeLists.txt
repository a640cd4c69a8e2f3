add_executable(mimic-motor mimic_motor_main.cc)
target_link_libraries(mimic-motor PRIVATE mimic_motor)
