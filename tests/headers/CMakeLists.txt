# Every header of src/ compiles on its own (it includes what it uses): one syntax-only compile of
# each header alone, with the include paths and definitions of the library that owns it, no
# precompiled header and no unity batch. Built by the test build/headers (label "build"), not by
# `all`.
set(stamps)
foreach(module core mocap model io eval analysis synth viz)
  file(GLOB headers RELATIVE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/src/${module}/*.h)
  set(includes "$<TARGET_PROPERTY:mfgp_${module},INCLUDE_DIRECTORIES>")
  set(defines "$<TARGET_PROPERTY:mfgp_${module},COMPILE_DEFINITIONS>")
  foreach(header IN LISTS headers)
    string(REPLACE "/" "_" stem ${header})
    set(stamp ${CMAKE_CURRENT_BINARY_DIR}/${stem}.ok)
    add_custom_command(OUTPUT ${stamp}
      COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -Wall -Wextra -Werror
              "$<$<BOOL:${includes}>:-I$<JOIN:${includes},;-I>>" "$<$<BOOL:${defines}>:-D$<JOIN:${defines},;-D>>"
              -include ${CMAKE_SOURCE_DIR}/src/${header} -x c++ /dev/null
      COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
      DEPENDS ${CMAKE_SOURCE_DIR}/src/${header}
      COMMENT "Header alone: ${header}"
      COMMAND_EXPAND_LISTS VERBATIM)
    list(APPEND stamps ${stamp})
  endforeach()
endforeach()
add_custom_target(header-check DEPENDS ${stamps})
add_test(NAME build/headers COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target header-check -j2)
set_tests_properties(build/headers PROPERTIES LABELS "build" TIMEOUT 900)
