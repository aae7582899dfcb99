cmake_minimum_required(VERSION 3.16)
project(glissando VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GLS_WERROR "Treat warnings as errors" OFF)
option(GLS_SANITIZE "Build with AddressSanitizer and UBSan (with float-cast-overflow)" OFF)
option(GLS_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

add_compile_definitions(_DEFAULT_SOURCE)
set(GLS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
if(GLS_WERROR)
  list(APPEND GLS_WARNINGS -Werror)
endif()
if(GLS_SANITIZE)
  # float-cast-overflow (a double out of range converted to an integer) is
  # not part of -fsanitize=undefined in GCC or clang; both support it.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow
                      -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# libFuzzer targets (tests/fuzz): everything instrumented for coverage and
# checked by ASan + UBSan; scripts/fuzz.sh configures and runs this.
if(GLS_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GLS_FUZZ=ON needs clang: configure with CC=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow
                      -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
# Figures (PNG, SVG, PDF) need cairo; without it the build still works and
# --plot says that it cannot draw.
pkg_check_modules(CAIRO IMPORTED_TARGET cairo)
# PNG files written with libpng directly (faster settings than cairo's
# writer, the same pixels: src/extract/png_write.h); cairo's writer where
# there is no libpng.
if(CAIRO_FOUND)
  pkg_check_modules(LIBPNG IMPORTED_TARGET libpng)
endif()
# Video decoding and encoding (extract, render): FFmpeg's libraries.
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec
                  libswscale libavutil)

include(GNUInstallDirs)

# The library is compiled once, position-independent, into object
# libraries; the static archives (glissando_core, glissando: the program,
# the tests and the benchmarks link them) and the installed shared
# library libglissando.so are both made from the same objects. GCC's
# -fno-semantic-interposition keeps calls inside the library inlinable
# under -fPIC (no one interposes the library's own functions).
set(GLS_PIC_OPTIONS)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  list(APPEND GLS_PIC_OPTIONS -fno-semantic-interposition)
endif()

# The physics and numerics, which the build-time table generator needs.
add_library(glissando_core_objects OBJECT
  src/common/status.c
  src/common/grow.c
  src/common/block.c
  src/common/source_date.c
  src/common/numfmt.c
  src/common/warning.c
  src/common/read_text.c
  src/model/model.c
  src/model/schedule.c
  src/model/rk4.c
  src/model/rk4_batch.c
  src/model/camera.c
  src/model/simulate.c
  src/model/similarity_alloc.c
  src/model/similarity.c
  src/model/similarity_measure.c
  src/model/similarity_rest2.c
  src/model/similarity_ray.c
)
set_target_properties(glissando_core_objects PROPERTIES
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(glissando_core_objects PUBLIC include PRIVATE src)
target_compile_options(glissando_core_objects PRIVATE ${GLS_WARNINGS}
                       ${GLS_PIC_OPTIONS})
target_link_libraries(glissando_core_objects PUBLIC PkgConfig::GSL m)
# The RK4 kernels (src/model/rk4_lanes.h) select instead of branching: GCC
# turns those selections into vector blends only when it may assume that
# floating-point exceptions are not trapped (the library never enables
# traps; results are the same to the bit, only the flags could differ).
set_source_files_properties(src/model/rk4.c src/model/rk4_batch.c PROPERTIES
                            COMPILE_OPTIONS "-fno-trapping-math")
add_library(glissando_core STATIC $<TARGET_OBJECTS:glissando_core_objects>)
target_include_directories(glissando_core PUBLIC include)
target_link_libraries(glissando_core PUBLIC PkgConfig::GSL m)

# The similarity law's table F(p), H(p), measured once at build time.
add_executable(gen_similarity tools/gen_similarity.c)
target_compile_options(gen_similarity PRIVATE ${GLS_WARNINGS})
# The generator's sweeps run on threads (build time, not the library).
find_package(Threads REQUIRED)
target_link_libraries(gen_similarity PRIVATE glissando_core Threads::Threads)
# A sanitizer or fuzzing build may take the table another build of the
# same checkout made (its build/similarity_table.c, a source file: the same
# bytes from gcc and clang, plain or instrumented), instead of running an
# instrumented generator (4 s plain, 14 s under ASan, 65 s for fuzzing).
set(GLS_SIMILARITY_TABLE "" CACHE FILEPATH
    "a similarity_table.c generated by another build of this checkout, used instead of running the generator")
if(GLS_SIMILARITY_TABLE)
  if(NOT EXISTS "${GLS_SIMILARITY_TABLE}")
    message(FATAL_ERROR "GLS_SIMILARITY_TABLE: ${GLS_SIMILARITY_TABLE} does not exist")
  endif()
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/similarity_table.c
    COMMAND ${CMAKE_COMMAND} -E copy ${GLS_SIMILARITY_TABLE}
            ${CMAKE_CURRENT_BINARY_DIR}/similarity_table.c
    DEPENDS ${GLS_SIMILARITY_TABLE}
    COMMENT "The similarity table of another build (GLS_SIMILARITY_TABLE)")
else()
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/similarity_table.c
    COMMAND gen_similarity ${CMAKE_CURRENT_BINARY_DIR}/similarity_table.c
    DEPENDS gen_similarity
    COMMENT "Measuring the standard model's steady states (similarity table)")
endif()

# The rest of the library, by pipeline stage (the folders of src/):
# I/O, extraction from video, signal analysis, inversion, figures.
set(GLS_IO_SOURCES
  src/io/columns.c
  src/io/table.c
  src/io/output.c
  src/io/schedule_csv.c
  src/io/simulate_csv.c
  src/io/traj.c
  src/io/audio.c
  src/io/wav.c
  src/io/contours.c
  src/io/warning_json.c
)
set(GLS_EXTRACT_SOURCES
  src/extract/video.c
  src/extract/video_read.c
  src/extract/video_write.c
  src/extract/glottis_common.c
  src/extract/glottis.c
  src/extract/glottis_locate.c
  src/extract/glottis_segment.c
  src/extract/glottis_sample.c
  src/extract/glottis_finish.c
  src/extract/glottis_masks.c
  src/extract/glottis_traj.c
  src/extract/glottis_static.c
  src/extract/glottis_draw.c
  src/extract/png_write.c
  src/extract/synthvideo.c
)
set(GLS_ANALYSIS_SOURCES
  src/analysis/workspace.c
  src/analysis/signal.c
  src/analysis/signal_csv.c
  src/analysis/f0.c
  src/analysis/envelope.c
  src/analysis/cycles.c
  src/analysis/metrics.c
  src/analysis/measures.c
  src/analysis/measures_csv.c
  src/analysis/pvg.c
  src/analysis/pvg_glottis.c
)
# The inversion: the driver and the machinery every method shares, then
# one file per method (the table is src/inversion/methods.c).
set(GLS_INVERSION_SOURCES
  src/inversion/invert.c
  src/inversion/result.c
  src/inversion/camera_estimate.c
  src/inversion/invert_traj.c
  src/inversion/methods.c
  src/inversion/workspace.c
  src/inversion/forward.c
  src/inversion/measure.c
  src/inversion/band.c
  src/inversion/analyzer.c
  src/inversion/fast.c
  src/inversion/paper.c
  src/inversion/status.c
  src/inversion/pressure.c
  src/inversion/gaps.c
  src/inversion/uncertainty.c
  src/inversion/scale.c
  src/inversion/params.c
  src/inversion/fit.c
  src/inversion/summary.c
  src/inversion/rest.c
  src/inversion/stationary.c
)
set(GLS_FIGURES_SOURCES
  src/figures/figure.c
  src/figures/figure_layout.c
  src/figures/figure_draw.c
  src/figures/seed_figures.c
  src/figures/pvg_draw.c
  src/figures/record_figures.c
  src/figures/doc.c
)
# The stages of one recording as library calls (what the program's
# subcommands and the Python package share).
set(GLS_PIPELINE_SOURCES
  src/pipeline/pipeline_common.c
  src/pipeline/invert_warnings.c
  src/pipeline/measure_stage.c
  src/pipeline/contours_stage.c
  src/pipeline/extract_stage.c
  src/pipeline/invert_outputs.c
  src/pipeline/invert_stage.c
  src/pipeline/ps_words.c
  src/pipeline/report.c
  src/pipeline/run.c
  src/pipeline/folder.c
)
add_library(glissando_objects OBJECT
  ${GLS_IO_SOURCES}
  ${GLS_EXTRACT_SOURCES}
  ${GLS_ANALYSIS_SOURCES}
  ${GLS_INVERSION_SOURCES}
  ${GLS_FIGURES_SOURCES}
  ${GLS_PIPELINE_SOURCES}
  ${CMAKE_CURRENT_BINARY_DIR}/similarity_table.c
  src/model/similarity_builtin.c
)
set_target_properties(glissando_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(glissando_objects PUBLIC include PRIVATE src)
target_compile_options(glissando_objects PRIVATE ${GLS_WARNINGS}
                       ${GLS_PIC_OPTIONS})
set(GLS_DEPENDENCIES PkgConfig::GSL PkgConfig::FFTW PkgConfig::SNDFILE
    PkgConfig::CJSON PkgConfig::FFMPEG m)
# pkg-config names of the same, for glissando.pc's Requires.private.
set(GLS_PC_REQUIRES "gsl fftw3 sndfile libcjson libavformat libavcodec libswscale libavutil")
if(CAIRO_FOUND)
  list(APPEND GLS_DEPENDENCIES PkgConfig::CAIRO)
  string(APPEND GLS_PC_REQUIRES " cairo")
  target_compile_definitions(glissando_objects PRIVATE GLS_HAVE_CAIRO=1)
  if(LIBPNG_FOUND)
    list(APPEND GLS_DEPENDENCIES PkgConfig::LIBPNG)
    string(APPEND GLS_PC_REQUIRES " libpng")
    target_compile_definitions(glissando_objects PRIVATE GLS_HAVE_LIBPNG=1)
  endif()
endif()
target_link_libraries(glissando_objects PUBLIC ${GLS_DEPENDENCIES})

# The static archive, for the program, the tests and the benchmarks.
add_library(glissando STATIC $<TARGET_OBJECTS:glissando_objects>)
target_include_directories(glissando PUBLIC include)
target_link_libraries(glissando PUBLIC glissando_core ${GLS_DEPENDENCIES})
if(CAIRO_FOUND)
  target_compile_definitions(glissando PUBLIC GLS_HAVE_CAIRO=1)
endif()

# The installed library: libglissando.so.X.Y.Z with the SONAME
# libglissando.so.0.1 while the version is 0.x (every minor release may
# change the ABI), libglissando.so.MAJOR from 1.0 on.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(GLS_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(GLS_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
add_library(glissando_shared SHARED $<TARGET_OBJECTS:glissando_objects>
            $<TARGET_OBJECTS:glissando_core_objects>)
set_target_properties(glissando_shared PROPERTIES
  OUTPUT_NAME glissando
  EXPORT_NAME glissando
  VERSION ${PROJECT_VERSION}
  SOVERSION ${GLS_SOVERSION})
target_include_directories(glissando_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(glissando_shared PRIVATE ${GLS_DEPENDENCIES})
# Every undefined symbol resolved at link time, not at a user's dlopen
# (but for the sanitizers' runtime, which clang leaves to the program).
if(NOT GLS_SANITIZE AND NOT GLS_FUZZ)
  target_link_options(glissando_shared PRIVATE -Wl,--no-undefined)
endif()
# Only what include/glissando/ declares is exported (a version script made
# from the headers by tools/abi_map.sh; tests/test_abi.sh checks it).
file(GLOB GLS_PUBLIC_HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include/glissando/*.h)
set(GLS_ABI_MAP ${CMAKE_CURRENT_BINARY_DIR}/glissando.map)
add_custom_command(OUTPUT ${GLS_ABI_MAP}
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/abi_map.sh ${CMAKE_C_COMPILER}
          ${CMAKE_CURRENT_SOURCE_DIR}/include ${GLS_ABI_MAP}
  DEPENDS ${GLS_PUBLIC_HEADERS} ${CMAKE_CURRENT_SOURCE_DIR}/tools/abi_map.sh
  COMMENT "Export list of libglissando.so from the public headers")
add_custom_target(glissando_abi_map DEPENDS ${GLS_ABI_MAP})
add_dependencies(glissando_shared glissando_abi_map)
target_link_options(glissando_shared PRIVATE -Wl,--version-script=${GLS_ABI_MAP})
set_property(TARGET glissando_shared APPEND PROPERTY LINK_DEPENDS ${GLS_ABI_MAP})
add_library(glissando::glissando ALIAS glissando_shared)

# The program's version, from project() above, as a configured header.
# The library's version (gls_version, the folders' stamps).
set_source_files_properties(src/pipeline/folder.c PROPERTIES
                            COMPILE_DEFINITIONS GLS_VERSION_TEXT="${PROJECT_VERSION}")
configure_file(cli/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/glissando_version.h @ONLY)
set(GLS_CLI_SOURCES
  cli/main.c
  cli/opts.c
  cli/help.c
  cli/man.c
  cli/messages.c
  cli/paths.c
  cli/cmd_simulate.c
  cli/cmd_extract.c
  cli/cmd_render.c
  cli/cmd_invert.c
  cli/cmd_verify.c
  cli/invert_out.c
  cli/cmd_plot.c
  cli/cmd_import_contours.c
  cli/cmd_analyze.c
  cli/cmd_measure.c
  cli/pipeline.c
  cli/pipeline_kind.c
  cli/cmd_report.c
  cli/cmd_run.c
  cli/run_summary.c
  cli/run_shard.c
)
add_executable(glissando_cli ${GLS_CLI_SOURCES})
set_target_properties(glissando_cli PROPERTIES OUTPUT_NAME glissando)
# src/: the program may call the library's private helpers (as the tests).
target_include_directories(glissando_cli PRIVATE
                           ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(glissando_cli PRIVATE ${GLS_WARNINGS})
target_link_libraries(glissando_cli PRIVATE glissando)

# Installation (GNUInstallDirs places), the man pages, pkg-config and
# CMake package files, the Python package: cmake/install.cmake.
include(cmake/install.cmake)

# tools/bcm: an independent body-cover model, a measuring stick for the
# inversion (links only libm, never the glissando library).
add_executable(bcm_sim tools/bcm/bcm_sim.c)
target_compile_options(bcm_sim PRIVATE ${GLS_WARNINGS})
target_link_libraries(bcm_sim PRIVATE m)

enable_testing()
add_subdirectory(tests)
if(GLS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
# Benchmarks print figures and are never run as tests: the sanitizer and
# fuzzing builds, which only run tests, leave them out.
if(NOT GLS_SANITIZE AND NOT GLS_FUZZ)
  add_subdirectory(bench)
endif()
