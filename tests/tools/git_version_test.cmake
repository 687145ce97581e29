# cmake/GitVersion.cmake degrades gracefully: outside a git checkout (a
# source tarball) the commit is "unknown", a packager's ATLAS_GIT_COMMIT
# wins, and inside the checkout it is HEAD's abbreviated hash.
#
#   cmake -DSCRIPT=cmake/GitVersion.cmake -DSOURCE_DIR=. -DWORK=build/t -P this
file(MAKE_DIRECTORY "${WORK}/no-git")
set(out "${WORK}/git_commit.cc")

function(expect_commit expected)
  file(READ "${out}" text)
  if(NOT text MATCHES "return \"${expected}\";")
    message(FATAL_ERROR "expected commit '${expected}' in ${out}:\n${text}")
  endif()
endfunction()

unset(ENV{ATLAS_GIT_COMMIT})
execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${WORK}/no-git -DOUTPUT=${out} -P ${SCRIPT}
                RESULT_VARIABLE failed)
if(failed)
  message(FATAL_ERROR "GitVersion.cmake failed outside a checkout")
endif()
expect_commit("unknown")

execute_process(COMMAND ${CMAKE_COMMAND} -E env ATLAS_GIT_COMMIT=v0.1.0-tarball
                        ${CMAKE_COMMAND} -DSOURCE_DIR=${WORK}/no-git -DOUTPUT=${out} -P ${SCRIPT})
expect_commit("v0.1.0-tarball")

find_program(GIT git)
if(GIT AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed)
  if(NOT failed)
    execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${SOURCE_DIR} -DOUTPUT=${out} -P ${SCRIPT})
    expect_commit("${head}(-dirty)?")
  endif()
endif()
