# The layer check: a file compiled against a layer's library may include the headers of the
# layers below it, and an include of a layer above fails with "No such file" (see cdas_layer in
# the top CMakeLists.txt). Each probe is a target outside `all`, built by its test.
function(cdas_layer_probe name library header outcome)
  add_library(layer_probe_${name} OBJECT EXCLUDE_FROM_ALL probe.cpp)
  target_link_libraries(layer_probe_${name} PRIVATE ${library})
  target_compile_definitions(layer_probe_${name} PRIVATE CDAS_PROBE_HEADER="${header}")
  add_test(NAME Layers.${name} COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layer_probe_${name})
  set_tests_properties(Layers.${name} PROPERTIES RESOURCE_LOCK cmake_build)
  if(outcome STREQUAL "refused")
    # Passes on the compiler's message only, not on any failure.
    set_tests_properties(Layers.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${header}.*(No such file|not found)")
  endif()
endfunction()

cdas_layer_probe(CoreCannotIncludeSim cdas_core "sim/grid.h" refused)
cdas_layer_probe(SimCannotIncludePolicies cdas_sim "policies/eig.h" refused)
cdas_layer_probe(PoliciesCannotIncludeEval cdas_policies "eval/evaluate.h" refused)
cdas_layer_probe(PoliciesCanIncludeSim cdas_policies "sim/team.h" builds)
cdas_layer_probe(DatasetsCannotIncludeModels cdas_datasets "models/factory.h" refused)
cdas_layer_probe(ModelsCannotIncludeTrainers cdas_models "trainers/trainer.h" refused)
cdas_layer_probe(PlannerCannotIncludeTrainers cdas_planner "trainers/trainer.h" refused)
cdas_layer_probe(TrainersCannotIncludePlanner cdas_trainers "planner/guided_sampler.h" refused)
cdas_layer_probe(PlannerCannotIncludeTheWholeConfig cdas_planner "config/config.h" refused)
cdas_layer_probe(PlannerCanIncludeModels cdas_planner "models/checkpoint.h" builds)

# No include climbs out of its folder by a relative path, which would bypass the layer views.
add_test(NAME Layers.NoRelativeIncludes
         COMMAND sh -c "! grep -rnE '#include \"\\.\\./' src models trainers datasets apps bench tests"
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
