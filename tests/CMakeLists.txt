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

gls_test(test_model)
gls_test(test_schedule)
gls_test(test_rk4)
gls_test(test_video)
set_tests_properties(test_video PROPERTIES TIMEOUT 600)
add_test(NAME test_cli_extract
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_extract.sh
                 $<TARGET_FILE:glissando_cli>)
add_test(NAME test_cli_simulate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_simulate.sh
                 $<TARGET_FILE:glissando_cli>)
# Trajectory files, audio input and contour import (io helper).
gls_test(test_traj)
gls_test(test_audio)
gls_test(test_contours)
gls_test(test_signal)
add_test(NAME test_cli_analyze
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_analyze.sh
                 $<TARGET_FILE:glissando_cli> ${GLS_SHARED_DATA})
add_test(NAME test_cli_import_contours
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_import_contours.sh
                 $<TARGET_FILE:glissando_cli> ${GLS_SHARED_DATA})
# Figures (cairo) and voice files (libsndfile); the figures' CLI.
gls_test(test_plot)
add_test(NAME test_cli_plot
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_plot.sh
                 $<TARGET_FILE:glissando_cli>)
gls_test(test_similarity)
gls_test(test_invert)
add_test(NAME test_verify_fast COMMAND glissando_cli verify)
add_test(NAME test_verify_paper COMMAND glissando_cli verify --method paper --case fig3)
add_test(NAME test_cli_invert
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_invert.sh
                 $<TARGET_FILE:glissando_cli> ${GLS_SHARED_DATA})
# cairo's fontconfig cache lives until exit; LeakSanitizer (GLS_SANITIZE)
# would report it, so only that library's allocations are suppressed.
set_tests_properties(test_plot test_cli_plot test_cli_invert PROPERTIES ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_fontconfig.supp")
add_test(NAME test_cli_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_bad_input.sh
                 $<TARGET_FILE:glissando_cli> ${CMAKE_SOURCE_DIR} analyze invert)
add_test(NAME test_cli_real_invert
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_real_invert.sh
                 $<TARGET_FILE:glissando_cli> ${GLS_SHARED_DATA})
add_test(NAME test_cli_video_e2e
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_video_e2e.sh
                 $<TARGET_FILE:glissando_cli>)
# Issue 13's items (what users trip over), one section each.
add_test(NAME test_cli_ux
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_ux.sh
                 $<TARGET_FILE:glissando_cli> ${CMAKE_SOURCE_DIR} ${GLS_SHARED_DATA}
                 2 3 7 13 16 17 19 20)
set_tests_properties(test_cli_ux PROPERTIES TIMEOUT 900 ENVIRONMENT
  "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_fontconfig.supp")
