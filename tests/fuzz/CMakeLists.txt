# libFuzzer targets (configure with CC=clang -DGLS_FUZZ=ON; see
# scripts/fuzz.sh). The top-level CMakeLists adds the coverage and
# sanitizer flags to everything when GLS_FUZZ is on.
add_executable(fuzz_traj fuzz_traj.c)
target_compile_options(fuzz_traj PRIVATE ${GLS_WARNINGS})
target_link_options(fuzz_traj PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_traj PRIVATE glissando)

add_executable(fuzz_contours fuzz_contours.c)
target_compile_options(fuzz_contours PRIVATE ${GLS_WARNINGS})
target_link_options(fuzz_contours PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_contours PRIVATE glissando)
