/* The reference loop with -ffast-math added (bench/CMakeLists.txt). */
#define REF_NAME gls_bench_ref_fast
#include "ref_loop.h"
