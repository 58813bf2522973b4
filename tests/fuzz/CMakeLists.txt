# SPDX-License-Identifier: Apache-2.0
# Fuzz targets (issue 17, docs/RELIABILITY.md): one per input the program parses. Each target is
# a file <name>_fuzz.cpp defining LLVMFuzzerTestOneInput; its seed corpus is corpus/<name>/ and
# its dictionary, where the format has keywords, dict/<name>.dict.
#
# - Preset `fuzz` (VELBENCH_FUZZ, clang-14): linked with libFuzzer (-fsanitize=fuzzer) under ASan
#   and UBSan. Tests: fuzz_corpus.<name> (replay, label fuzz_corpus) and fuzz_short.<name>
#   (fuzzing for VELBENCH_FUZZ_SECONDS, 10 s, label fuzz_short; new inputs go to the build tree).
# - Every other build: linked with replay_main.cpp (no engine); fuzz_corpus.<name> runs every
#   corpus file once, so that nothing found comes back.
set(VELBENCH_FUZZ_SECONDS 10 CACHE STRING "Seconds of fuzzing per target in the fuzz_short tests")

add_custom_target(velbench_fuzz_targets)

# velbench_fuzz_target(<name> LIBS <libs...>)
function(velbench_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  set(exe fuzz_${name})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(VELBENCH_FUZZ)
    add_executable(${exe} ${name}_fuzz.cpp)
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${exe} ${name}_fuzz.cpp replay_main.cpp)
  endif()
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${F_LIBS} velbench_warnings)
  target_compile_definitions(${exe} PRIVATE VELBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(velbench_fuzz_targets ${exe})
  if(VELBENCH_FUZZ)
    add_test(NAME fuzz_corpus.${name} COMMAND ${exe} -runs=0 ${corpus})
  else()
    add_test(NAME fuzz_corpus.${name} COMMAND ${exe} ${corpus})
  endif()
  set_tests_properties(fuzz_corpus.${name} PROPERTIES LABELS fuzz_corpus TIMEOUT 300)
  if(VELBENCH_FUZZ)
    add_test(NAME fuzz_short.${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:${exe}> ${name}
                     ${CMAKE_CURRENT_BINARY_DIR}/work ${VELBENCH_FUZZ_SECONDS})
    set_tests_properties(fuzz_short.${name} PROPERTIES LABELS fuzz_short
                         TIMEOUT 300)
  endif()
endfunction()

# The targets, in three groups (one file each): configuration files and URLs, text files
# (CSV, DBC, candump, NARX, fit logs), binary messages (cannelloni, process image, LCM commands).
include(config_targets.cmake)
include(text_targets.cmake)
include(binary_targets.cmake)
