# libFuzzer harnesses, one per input reader, built only with clang and
# -DGRIPSIM_FUZZ=ON (which also instruments the libraries, see the top CMakeLists.txt).
# Each corpus under corpus/<name> is also a regression test: `fuzz_<name> -runs=0 DIR`
# executes every committed input once. tools/fuzz.sh runs them for a fixed time.
foreach(name contour_file image campaign_file)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${name}_corpus COMMAND fuzz_${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
endforeach()
target_link_libraries(fuzz_contour_file PRIVATE gripsim_io gripsim_core)
target_link_libraries(fuzz_image PRIVATE gripsim_io gripsim_core)
target_link_libraries(fuzz_campaign_file PRIVATE gripsim_campaign)
