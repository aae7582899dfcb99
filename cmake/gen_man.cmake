# Writes the man pages of glissando into DIR from the program itself:
# 'glissando help --man' (glissando.1) and 'glissando help --man CMD'
# (glissando-CMD.1) for every command 'glissando help --commands' lists,
# so that a new command gets its page without a change here.
# Usage: cmake -DGLISSANDO=PROGRAM -DDIR=DIR -P gen_man.cmake
file(MAKE_DIRECTORY "${DIR}")
file(GLOB old_pages "${DIR}/*.1")
if(old_pages)
  file(REMOVE ${old_pages})
endif()
execute_process(COMMAND "${GLISSANDO}" help --commands
                OUTPUT_VARIABLE commands RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "glissando help --commands failed (${rc})")
endif()
string(REGEX REPLACE "\n$" "" commands "${commands}")
string(REPLACE "\n" ";" commands "${commands}")
execute_process(COMMAND "${GLISSANDO}" help --man
                OUTPUT_FILE "${DIR}/glissando.1" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "glissando help --man failed (${rc})")
endif()
foreach(cmd IN LISTS commands)
  execute_process(COMMAND "${GLISSANDO}" help --man "${cmd}"
                  OUTPUT_FILE "${DIR}/glissando-${cmd}.1" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "glissando help --man ${cmd} failed (${rc})")
  endif()
endforeach()
