# `swarm experiment` end to end: real runs of the tiny scenario, aggregation, plots and the report.
if(SWARM_TESTS AND TARGET swarm)
    add_test(NAME integration_experiment_test
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/experiment_test.sh $<TARGET_FILE:swarm>)
    set_tests_properties(integration_experiment_test PROPERTIES LABELS integration TIMEOUT 180)
endif()
