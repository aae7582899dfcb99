# Benchmarks print figures; they are built but never run as tests.
function(gls_bench name)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE ${GLS_WARNINGS})
  target_link_libraries(${name} PRIVATE glissando)
endfunction()
gls_bench(bench_simulate)
gls_bench(bench_analyze)
gls_bench(bench_extract)
