# The scenarios of tools/scenario/scenarios in their short (CI) form, label `scenario`.
# Each run writes its CSV and PNG to this build folder.
# load_walk carries 5 kg (compensation switched on while walking); its 10 kg form falls
# before compensation, a controller limitation (docs/results.md, "Scenarios").
if(NOT TARGET legd-scenario)
  return()
endif()
if(NOT TARGET legd-scenario)
  return()
endif()
foreach(name IN ITEMS stand push load walk load_walk)
  add_test(NAME scenario.${name}
           COMMAND legd-scenario ${PROJECT_SOURCE_DIR}/tools/scenario/scenarios/${name}.yaml
                   --short --out ${CMAKE_CURRENT_BINARY_DIR}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(scenario.${name} PROPERTIES TIMEOUT 300 LABELS scenario
                       ENVIRONMENT "LEGD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
