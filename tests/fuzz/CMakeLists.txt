# libFuzzer harnesses (COSMOS_FUZZ=ON, clang): one executable per input path, each feeding its
# input to the loader cosmos itself uses. README.md says how to seed and run them.
set(COSMOS_FUZZ_HARNESSES world urdf mesh octomap run_file mbm identify_log)
foreach(name IN LISTS COSMOS_FUZZ_HARNESSES)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE cosmos_app)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
endforeach()
list(TRANSFORM COSMOS_FUZZ_HARNESSES PREPEND fuzz_ OUTPUT_VARIABLE COSMOS_FUZZ_TARGETS)
add_custom_target(fuzz_all DEPENDS ${COSMOS_FUZZ_TARGETS})
