# Benchmarks print figures; they are built but never run as tests.
function(gls_bench name)
  add_executable(${name} ${name}.c ${ARGN})
  target_compile_options(${name} PRIVATE ${GLS_WARNINGS})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE glissando)
endfunction()
# The reference loop of the same equations (ref_loop.h), built twice into
# bench_simulate: the plain limit of one trajectory on this machine
# (-O3 -march=native) and the same with -ffast-math.
set_source_files_properties(ref_loop_plain.c PROPERTIES
                            COMPILE_OPTIONS "-O3;-march=native")
set_source_files_properties(ref_loop_fast.c PROPERTIES
                            COMPILE_OPTIONS "-O3;-march=native;-ffast-math")
gls_bench(bench_simulate ref_loop_plain.c ref_loop_fast.c)
# It times the batch integrator's builds one by one (a private header).
target_include_directories(bench_simulate PRIVATE ${CMAKE_SOURCE_DIR}/src)
gls_bench(bench_analyze)
gls_bench(bench_extract)
gls_bench(bench_invert)
