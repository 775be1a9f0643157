# Writes version.cpp with the commit the sources are at now (git describe), at every build, so
# that `dunes --version` and the outputs' `source` name the code that was compiled, not the
# commit of the last configure. configure_file leaves the file alone when nothing changed.
# Usage: cmake -DSOURCE_DIR=... -DINPUT=version.cpp.in -DOUTPUT=version.cpp
#              -DPROJECT_VERSION=x.y.z -P git_version.cmake
execute_process(
  COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE DUNES_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DUNES_GIT_COMMIT)
  set(DUNES_GIT_COMMIT "unknown")
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)
