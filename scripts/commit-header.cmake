# Writes OUTPUT, a header defining SPH_COMMIT as the source tree's git commit (with "+changes"
# when the tree differs from it; "unknown" outside a git checkout), rewriting it only when that
# changed so that nothing rebuilds needlessly. Run by the build at every build (src/CMakeLists.txt).
#   cmake -DSOURCE_DIR=<top folder> -DOUTPUT=<header> -P scripts/commit-header.cmake
cmake_minimum_required(VERSION 3.25)
set(commit "unknown")
find_program(GIT git)
if(GIT)
  execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} rev-parse --short=12 HEAD
                  RESULT_VARIABLE status OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(status EQUAL 0)
    set(commit "${head}")
    execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE changes ERROR_QUIET)
    if(NOT changes STREQUAL "")
      string(APPEND commit "+changes")
    endif()
  endif()
endif()
set(content "#pragma once\n#define SPH_COMMIT \"${commit}\"\n")
set(old "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT old STREQUAL content)
  file(WRITE ${OUTPUT} "${content}")
endif()
