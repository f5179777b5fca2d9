# Writes the source tree's `git rev-parse --short HEAD` (or "unknown" outside a clone) as a
# C string literal into OUT, touching OUT only when the revision changed, so a rebuild
# after a pull or a commit records the new revision and an unchanged one rebuilds nothing.
#   cmake -DSOURCE_DIR=<repository> -DOUT=<file> -P GitRevision.cmake
execute_process(COMMAND git -C ${SOURCE_DIR} rev-parse --short HEAD
  OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rev)
  set(rev unknown)
endif()
set(text "\"${rev}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUT} "${text}")
endif()
