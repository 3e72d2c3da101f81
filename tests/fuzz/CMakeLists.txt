# libFuzzer targets (make fuzz; clang only). Each reads one kind of user input; the seed corpora
# are in corpus/<name>/.
set(CDAS_FUZZ_TARGETS config safetensors bundle checkpoint episodes)
foreach(name ${CDAS_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_config PRIVATE cdas_config)
target_link_libraries(fuzz_episodes PRIVATE cdas_windows cdas_config)
foreach(name safetensors bundle checkpoint)
  target_link_libraries(fuzz_${name} PRIVATE cdas_models)
endforeach()
