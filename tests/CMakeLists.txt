include(GoogleTest)

# Tests mirror src/ (one *_test.cpp per concept) plus the two-body closed forms.
file(GLOB ROLLDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(rolldem_tests ${ROLLDEM_TEST_SOURCES})
target_link_libraries(rolldem_tests PRIVATE rolldem_scenes rolldem_sweep rolldem_study GTest::gtest_main)
# A hang fails the test instead of stalling CI.
gtest_discover_tests(rolldem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The executables' command-line contracts.
add_test(NAME pair_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pair_cli_test.sh $<TARGET_FILE:rolldem-pair>)
add_test(NAME panel_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/panel_cli_test.sh $<TARGET_FILE:rolldem-panel>)
add_test(NAME config_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/config_cli_test.sh $<TARGET_FILE:rolldem-panel> $<TARGET_FILE:rolldem-pair>)
add_test(NAME sweep_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli_test.sh $<TARGET_FILE:rolldem-sweep>)
add_test(NAME plot_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_sweep_test.sh $<TARGET_FILE:rolldem-sweep>)
set_tests_properties(pair_cli panel_cli config_cli sweep_cli plot_sweep PROPERTIES TIMEOUT 300)
target_compile_definitions(rolldem_tests PRIVATE ROLLDEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_test(NAME study_stability_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_stability_cli_test.sh $<TARGET_FILE:rolldem-study>)
set_tests_properties(study_stability_cli PROPERTIES TIMEOUT 120)
add_test(NAME study_two_body_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_two_body_cli_test.sh $<TARGET_FILE:rolldem-study>)
# rolldem-stream's one argument: a count of passes it checks before it measures anything.
add_test(NAME stream_cli COMMAND $<TARGET_FILE:rolldem-stream> 20x)
set_tests_properties(stream_cli PROPERTIES PASS_REGULAR_EXPRESSION
                     "rolldem-stream: passes must be a whole number from 1 to 1000")
# rolldem-wavefront's schedules give the step's bits (its measurements: docs/benchmarks.md).
add_test(NAME wavefront_probe COMMAND $<TARGET_FILE:rolldem-wavefront> --columns 141 --rows 71 --segment 256 --check-only)
add_test(NAME slope_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slope_cli_test.sh $<TARGET_FILE:rolldem-slope>)
# The field maps' colour scales (tools/plot_common.py), with the Python the pictures use.
add_test(NAME plot_common COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_common_test.py)
