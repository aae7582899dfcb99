/* The reference loop built plainly: -O3 -march=native (bench/CMakeLists.txt). */
#define REF_NAME gls_bench_ref_plain
#include "ref_loop.h"
