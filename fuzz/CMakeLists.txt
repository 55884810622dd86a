# libFuzzer harnesses of vtolkit's input parsers (fuzz/README.md), part of the sanitizer build
# (`cmake --preset sanitize`: clang++, VTOLKIT_SANITIZE=ON, VTOLKIT_FUZZ=ON). The library they link,
# vtolkit_app, is compiled there with ASan + UBSan including float-cast-overflow; the parser and
# registry sources also carry libFuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link, set
# in the top-level CMakeLists.txt), so the fuzzer sees which branches of vtolkit an input reaches.
# fuzz/run.sh runs them: ctest `fuzz_short` in `make test-sanitize`, `make fuzz` for longer.
foreach(h scenario override campaign aero_csv)
  add_executable(${h}_fuzzer ${h}_fuzzer.cpp)
  target_link_libraries(${h}_fuzzer PRIVATE vtolkit_app vtolkit_warnings)
  target_compile_options(${h}_fuzzer PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${h}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${h}_fuzzer PRIVATE VTOLKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE vtolkit_app vtolkit_warnings)

add_custom_target(fuzzers DEPENDS scenario_fuzzer override_fuzzer campaign_fuzzer aero_csv_fuzzer make_seeds)
