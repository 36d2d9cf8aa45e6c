include(GoogleTest)

# Tests mirror src/: one file per source concept, plus the two-body closed forms.
add_executable(rolldem_tests
  contact_law_test.cpp
)
target_link_libraries(rolldem_tests PRIVATE rolldem_scenes GTest::gtest_main)
gtest_discover_tests(rolldem_tests DISCOVERY_TIMEOUT 60)
