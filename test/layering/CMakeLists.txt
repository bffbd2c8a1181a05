# Source-tree checks (host-debug): the dependency rules, a proof that their checker can fail, and naming.
add_test(NAME layering COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layering_detects_planted_violations COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/planted_violations_test.sh)
set_tests_properties(layering layering_detects_planted_violations PROPERTIES TIMEOUT 600 LABELS checks)

find_program(IRBNAV_CLANG_TIDY clang-tidy)
if(IRBNAV_CLANG_TIDY)
  add_test(NAME naming COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-naming.sh ${PROJECT_BINARY_DIR})
  # The project's .clang-tidy must reject each planted name of the fixture (7 of them).
  add_test(NAME naming_detects_planted_violations
           COMMAND ${IRBNAV_CLANG_TIDY} --quiet ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/bad_names.cpp -- -std=c++20)
  set_tests_properties(naming_detects_planted_violations PROPERTIES
    PASS_REGULAR_EXPRESSION "invalid case style for namespace 'Irbnav_Bad'.*invalid case style for constexpr variable 'badConstant'.*invalid case style for struct 'bad_struct'.*invalid case style for public member 'Member'.*invalid case style for method 'BadMethod'.*invalid case style for private member 'value'.*invalid case style for function 'Bad_Function'")
  set_tests_properties(naming naming_detects_planted_violations PROPERTIES TIMEOUT 600 LABELS checks)
else()
  message(WARNING "clang-tidy not found: the naming checks are not registered (scripts/install-deps.sh)")
endif()
