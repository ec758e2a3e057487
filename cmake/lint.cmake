# catkin_lint finds no error in the package (scripts/check_lint, which says
# why the remaining warnings stay). catkin's run_tests.py runs each COMMAND
# list item as its own shell command: the script and its result path are one
# string.
if(CATKIN_ENABLE_TESTING)
  catkin_run_tests_target(lint catkin_lint lint-catkin_lint.xml
    COMMAND
      "${PROJECT_SOURCE_DIR}/scripts/check_lint ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/lint-catkin_lint.xml"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
