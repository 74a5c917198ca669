add_test(NAME fabric_sim_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fabric_sim_cli_test.sh
         $<TARGET_FILE:fabric-sim> ${PROJECT_SOURCE_DIR}/examples)
