# Shared compile settings and helpers for hilbench targets.

add_library(hilbench_warnings INTERFACE)
target_compile_options(hilbench_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  $<$<BOOL:${HILBENCH_WERROR}>:-Werror>)

if(HILBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HILBENCH_FUZZ needs clang (libFuzzer); use the 'asan' preset, which sets clang-14")
  endif()
endif()

# hilbench_fuzz_coverage(SOURCES...): libFuzzer's coverage feedback
# (HILBENCH_FUZZ) in the sources the harnesses of tests/fuzz exercise (the
# codecs, the loaders and what they parse with), and only there. The rest
# of the tree runs its ASan tests without the coverage callbacks, which cost
# about a third of an ASan run's time when every source had them. Each such
# source compiles on its own, outside the unity batches.
function(hilbench_fuzz_coverage)
  if(HILBENCH_FUZZ)
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link
                                SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
endfunction()

if(HILBENCH_SANITIZE)
  add_compile_options(-fsanitize=${HILBENCH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${HILBENCH_SANITIZE})
endif()

# hilbench_library(NAME folder SOURCES ...) : a library target
# hilbench_<folder> with alias hilbench::<folder>, public include dir
# <folder>/include.
function(hilbench_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_library(hilbench_${name} ${ARG_SOURCES})
  add_library(hilbench::${name} ALIAS hilbench_${name})
  target_include_directories(hilbench_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(hilbench_${name} PRIVATE hilbench_warnings)
  set_target_properties(hilbench_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# hilbench_portable_core(target): firmware-grade core. No exceptions, no RTTI,
# and after every build the object code is checked for heap, iostream and
# throw symbols (in the spirit of libcanard's poison check). The check runs on
# the compiled library, so it also catches what a header pulled in.
function(hilbench_portable_core target)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:${target}> -DNM=${CMAKE_NM}
            -P ${PROJECT_SOURCE_DIR}/cmake/CheckPortableCore.cmake
    COMMENT "Checking ${target} for heap, iostream and throw use"
    VERBATIM)
endfunction()

# hilbench_gtest(NAME src... LIBS ... [LABELS ...]) : one googletest binary,
# registered with ctest. A test that calls GTEST_SKIP is reported by ctest as
# skipped (not as passed), so CI can refuse skipped vcan tests.
function(hilbench_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS;ENV" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main hilbench_warnings)
  if(NOT HILBENCH_BUILD_VCAN_TESTS AND "vcan" IN_LIST ARG_LABELS)
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
  endif()
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  set_tests_properties(${name} PROPERTIES
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
    LABELS "${ARG_LABELS}"
    ENVIRONMENT "${ARG_ENV}")
endfunction()
