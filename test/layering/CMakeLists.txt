# Source-tree checks (host-debug): the dependency rules, a proof that their checker can fail, and naming.
add_test(NAME layering COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layering_detects_planted_violations COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/planted_violations_test.sh)
set_tests_properties(layering layering_detects_planted_violations PROPERTIES TIMEOUT 120 LABELS checks)
