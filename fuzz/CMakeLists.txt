# libFuzzer targets (fuzz/README.md; `make fuzz` builds them with clang into
# build-fuzz/, the project's libraries compiled with -fsanitize=fuzzer-no-link
# and the sanitizers).
set(vsonar_fuzzers fuzz_tm fuzz_col fuzz_config fuzz_image fuzz_odometry fuzz_poses fuzz_world
    fuzz_vision fuzz_model)
foreach(name ${vsonar_fuzzers})
  add_executable(${name} fuzz/${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE VSONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE vsonar_sim_io vsonar_io vsonar)
endforeach()
add_custom_target(fuzzers DEPENDS ${vsonar_fuzzers})
