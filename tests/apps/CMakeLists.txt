# Every program in build/bin honours the shared command-line contract.
add_test(NAME cli_contract_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_contract_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(cli_contract_test PROPERTIES LABELS apps)
