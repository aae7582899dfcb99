# One test program per module; shared checks in testutil.h.
set(GLS_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data/real" CACHE PATH
    "Real measurements beside the checkout (read, never copied)")
function(gls_test name)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE ${GLS_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    GLS_SHARED_DATA="${GLS_SHARED_DATA}"
    GLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GLS_CLI="$<TARGET_FILE:glissando_cli>")
  target_link_libraries(${name} PRIVATE glissando)
  add_test(NAME ${name} COMMAND ${name})
endfunction()
# A command-line test: tests/NAME.sh GLISSANDO [ARGS...], sourcing lib.sh.
function(gls_cli_test name)
  add_test(NAME ${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh
                   $<TARGET_FILE:glissando_cli> ${ARGN})
  set_property(TEST ${name} PROPERTY LABELS cli)
  if("${GLS_SHARED_DATA}" IN_LIST ARGN)
    set_property(TEST ${name} APPEND PROPERTY LABELS real)
  endif()
endfunction()

gls_test(test_model)
gls_test(test_schedule)
# Counts the library's allocations (an update must not allocate).
target_link_options(test_schedule PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc
                    -Wl,--wrap=realloc)
gls_test(test_rk4)
# The forward run against the SPEC's equations integrated independently;
# gls_simulate_batch's lanes against single runs.
gls_test(test_forward)
target_include_directories(test_forward PRIVATE ${CMAKE_SOURCE_DIR}/src)
gls_test(test_video)
set_tests_properties(test_video PROPERTIES TIMEOUT 600)
gls_test(test_glottis)
set_tests_properties(test_glottis PROPERTIES TIMEOUT 600)
add_test(NAME test_glottis_stability COMMAND test_glottis stability)
set_tests_properties(test_glottis_stability PROPERTIES SKIP_RETURN_CODE 77)
# The extraction's bars on the real clips with reference masks (video-ref).
gls_test(test_glottis_ref)
set_tests_properties(test_glottis_ref PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
gls_test(test_glottis_draw)
gls_test(test_glottis_masks)
# The sampling kernels are private: the test sees src/.
gls_test(test_glottis_sample)
target_include_directories(test_glottis_sample PRIVATE ${CMAKE_SOURCE_DIR}/src)
set_tests_properties(test_glottis_sample PROPERTIES SKIP_RETURN_CODE 77)
gls_cli_test(test_cli_extract)
# Masks made elsewhere (extract --masks); masktool makes bad ones.
add_executable(masktool masktool.c)
target_compile_options(masktool PRIVATE ${GLS_WARNINGS})
target_link_libraries(masktool PRIVATE glissando)
gls_cli_test(test_cli_extract_masks $<TARGET_FILE:masktool> ${GLS_SHARED_DATA})
gls_cli_test(test_cli_simulate)
# Trajectory files, audio input and contour import (io helper).
gls_test(test_table)
gls_test(test_params)
gls_test(test_traj)
gls_test(test_formats)
# Warnings as data: the table, the list and its JSON.
gls_test(test_warning)
target_link_libraries(test_warning PRIVATE PkgConfig::CJSON)
# The stages as library calls (glissando/pipeline.h).
gls_test(test_pipeline)
gls_test(test_audio)
gls_test(test_contours)
gls_test(test_signal)
# Their real-data parts (../shared/data/real), as tests of their own.
foreach(t test_audio test_contours test_signal)
  add_test(NAME ${t}_real COMMAND ${t} real)
endforeach()
gls_test(test_metrics)
gls_test(test_measures)
gls_test(test_pvg)
# The number writer is private: the test sees src/.
target_include_directories(test_pvg PRIVATE ${CMAKE_SOURCE_DIR}/src)
gls_cli_test(test_cli_analyze ${GLS_SHARED_DATA})
gls_cli_test(test_cli_measure)
gls_cli_test(test_cli_import_contours ${GLS_SHARED_DATA})
# Figures (cairo) and voice files (libsndfile); the figures' CLI.
gls_test(test_plot)
# The PNG writer is private: the test sees src/.
target_include_directories(test_plot PRIVATE ${CMAKE_SOURCE_DIR}/src)
gls_test(test_wav)
gls_cli_test(test_cli_plot)
gls_test(test_similarity)
gls_test(test_invert)
gls_test(test_invert_asym)
gls_test(test_invert_status)
gls_test(test_invert_both)
add_test(NAME test_verify_fast COMMAND glissando_cli verify)
add_test(NAME test_verify_paper COMMAND glissando_cli verify --method paper --case fig3)
gls_cli_test(test_cli_invert)
gls_cli_test(test_cli_invert_rest)
gls_cli_test(test_cli_invert_a02)
gls_cli_test(test_cli_coverage)
gls_cli_test(test_cli_invert_asym)
gls_cli_test(test_cli_bad_input ${CMAKE_SOURCE_DIR} analyze invert)
gls_cli_test(test_cli_real_invert ${GLS_SHARED_DATA})
# The contour clips through two independent conversions (import-contours
# and tests/contours_medial.py, which needs NumPy) against the fit's bars;
# every real video clip, extracted and inverted or refused by its cycles.
gls_cli_test(test_cli_real_contours ${GLS_SHARED_DATA} "${GLS_PYTHON}")
gls_cli_test(test_cli_real_clips ${GLS_SHARED_DATA} "${GLS_PYTHON}")
# Ps against the independent body-cover model (tools/bcm).
gls_cli_test(test_bcm_scale $<TARGET_FILE:bcm_sim> "${GLS_PYTHON}")
gls_cli_test(test_cli_invert_reach ${GLS_SHARED_DATA} synthetic)
# Its real-data part (FD003_pre), as a test of its own.
add_test(NAME test_cli_invert_reach_real
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_invert_reach.sh
                 $<TARGET_FILE:glissando_cli> ${GLS_SHARED_DATA} real)
gls_cli_test(test_cli_video_e2e)
gls_cli_test(test_cli_options ${CMAKE_SOURCE_DIR})
gls_cli_test(test_cli_run)
set_tests_properties(test_cli_run PROPERTIES TIMEOUT 900)
# A batch past one machine (docs/cluster.md): shards merged, under a
# one-node Slurm started for the test, and with Snakemake; the last two
# skip where their tools cannot run.
gls_cli_test(test_cli_run_shard)
set_tests_properties(test_cli_run_shard PROPERTIES TIMEOUT 900)
gls_cli_test(test_cli_run_slurm ${CMAKE_SOURCE_DIR})
set_tests_properties(test_cli_run_slurm PROPERTIES TIMEOUT 900)
gls_cli_test(test_cli_run_snakemake ${CMAKE_SOURCE_DIR})
set_tests_properties(test_cli_run_snakemake PROPERTIES TIMEOUT 900)
# The PNG comparisons of the report and run tests.
add_executable(pngtool pngtool.c)
target_compile_options(pngtool PRIVATE ${GLS_WARNINGS})
target_link_libraries(pngtool PRIVATE glissando)
gls_cli_test(test_cli_report $<TARGET_FILE:pngtool>)
gls_cli_test(test_cli_run_html $<TARGET_FILE:pngtool>)
# Warnings as data: the test build's own warning in stderr, the summary
# JSON, the report and the run's index. The test build is the program's
# objects linked once more with cli/messages.c built with GLS_TESTING (its
# test-only hook: GLS_TEST_WARNING=1 raises the table's test warning);
# the installed program has no such hook.
add_executable(glissando_testhooks ${CMAKE_SOURCE_DIR}/cli/messages.c
               $<FILTER:$<TARGET_OBJECTS:glissando_cli>,EXCLUDE,/messages\.c\.o$>)
target_include_directories(glissando_testhooks PRIVATE
                           ${CMAKE_BINARY_DIR}/generated ${CMAKE_SOURCE_DIR}/src)
target_compile_options(glissando_testhooks PRIVATE ${GLS_WARNINGS})
target_compile_definitions(glissando_testhooks PRIVATE GLS_TESTING)
target_link_libraries(glissando_testhooks PRIVATE glissando)
add_test(NAME test_cli_warnings
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_warnings.sh
                 $<TARGET_FILE:glissando_testhooks> $<TARGET_FILE:glissando_cli>)
set_property(TEST test_cli_warnings PROPERTY LABELS cli)
# What a user sees claims no more than the fit knows: the Q(t) figure,
# the fit's verdict and the index, clips without a whole cycle, videos
# without a calibration.
gls_cli_test(test_cli_fit_claims $<TARGET_FILE:pngtool> ${GLS_SHARED_DATA})
set_tests_properties(test_cli_fit_claims PROPERTIES TIMEOUT 600)
# What users trip over, one section each.
gls_cli_test(test_cli_ux ${CMAKE_SOURCE_DIR} ${GLS_SHARED_DATA})
set_tests_properties(test_cli_ux PROPERTIES TIMEOUT 900)
# The words fit what the user ran and what the file holds.
gls_cli_test(test_cli_claims ${CMAKE_SOURCE_DIR})
# What a new user meets: inputs, the package's safeguards, the README's
# tour on a fresh clone, exit codes, temporaries and determinism.
gls_cli_test(test_cli_newuser ${CMAKE_SOURCE_DIR} "${GLS_PYTHON}")
set_tests_properties(test_cli_newuser PROPERTIES TIMEOUT 900)

# Installation and the man pages.
gls_cli_test(test_man ${CMAKE_BINARY_DIR}/man)
# The outside program is compiled by the build's compiler, with the
# sanitizers' flags in a GLS_SANITIZE build (the library then needs their
# runtime in the program).
set(GLS_TEST_CFLAGS "")
if(GLS_SANITIZE)
  set(GLS_TEST_CFLAGS "-fsanitize=address,undefined,float-cast-overflow")
endif()
gls_cli_test(test_install ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
             ${CMAKE_C_COMPILER} "${GLS_TEST_CFLAGS}")
# The shared library exports what the headers declare, and only that.
gls_cli_test(test_abi ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
             ${CMAKE_C_COMPILER} "${GLS_TEST_CFLAGS}")
# Every column name of the CSV formats spelled once (tools/check_formats.sh).
gls_cli_test(test_formats_names ${CMAKE_SOURCE_DIR})
# Dependencies run one way, on the objects the build compiles.
add_test(NAME test_layers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_layers.sh
                 $<TARGET_FILE:glissando_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}
                 ${CMAKE_C_COMPILER} "${GLS_PYTHON}"
                 $<TARGET_OBJECTS:glissando_core_objects>
                 $<TARGET_OBJECTS:glissando_objects> $<TARGET_OBJECTS:glissando_cli>
         COMMAND_EXPAND_LISTS)
# The Python package (python/), from the build tree and installed. An
# uninstrumented python cannot load a sanitizer build's library: those
# builds skip it (the plain build of the same CI run runs it).
if(GLS_SANITIZE OR GLS_FUZZ)
  set(GLS_PYTHON_MODE_SUFFIX ":sanitized")
else()
  set(GLS_PYTHON_MODE_SUFFIX "")
endif()
gls_cli_test(test_python "${GLS_PYTHON}" ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
             build${GLS_PYTHON_MODE_SUFFIX})
add_test(NAME test_python_installed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_python.sh
                 $<TARGET_FILE:glissando_cli> "${GLS_PYTHON}" ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} installed${GLS_PYTHON_MODE_SUFFIX})

# Every test may skip (keep this last): exit 77 says what it could not
# run (the real data of ../shared/data/real absent, GLS_SHARED_DATA), and
# CTest lists it as skipped, not failed, so that a clone without them
# passes.
get_property(gls_all_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${gls_all_tests} PROPERTIES SKIP_RETURN_CODE 77)
# Tests by kind (ctest -L / -LE): cli (a command-line script; the rest are
# unit: a C test program or the program's own verify), real (reads
# ../shared/data/real), slow (8 s or more on the 2-core CI machine).
# scripts/test.sh --fast runs all but the slow ones.
set(gls_slow_tests test_cli_ux test_bcm_scale test_cli_run test_glottis
    test_cli_claims test_cli_real_contours test_cli_fit_claims
    test_cli_real_clips test_cli_invert_a02 test_cli_real_invert
    test_cli_options test_invert test_cli_extract_masks test_cli_extract
    test_verify_paper test_cli_report test_cli_bad_input test_cli_video_e2e
    test_cli_newuser test_cli_run_shard test_cli_run_slurm test_cli_run_snakemake
    test_python_installed test_man test_cli_run_html)
foreach(t ${gls_all_tests})
  get_test_property(${t} LABELS labels)
  if(NOT labels)
    set_property(TEST ${t} PROPERTY LABELS unit)
  endif()
  if(t MATCHES "_real$|_ref$|_real_")
    set_property(TEST ${t} APPEND PROPERTY LABELS real)
  endif()
  if(t IN_LIST gls_slow_tests)
    set_property(TEST ${t} APPEND PROPERTY LABELS slow)
  endif()
endforeach()
# cairo's fontconfig cache lives until exit; LeakSanitizer (GLS_SANITIZE)
# would report it, so only that library's allocations are suppressed, in
# every test (figures, kymograms, phonovibrograms and overlays all draw
# text), and without the suppression statistics LeakSanitizer would print
# on stderr (tests check that some runs print nothing there).
set_tests_properties(${gls_all_tests} PROPERTIES ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_fontconfig.supp:print_suppressions=0")
# The new user's Python and cc steps cannot load a sanitizer build's
# library (GLS_SANITIZED: they skip; the plain build runs them).
if(GLS_SANITIZE OR GLS_FUZZ)
  set_property(TEST test_cli_newuser APPEND PROPERTY ENVIRONMENT "GLS_SANITIZED=1")
endif()
