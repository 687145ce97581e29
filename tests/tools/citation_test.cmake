# CITATION.cff cites the version CMakeLists.txt builds, names the license,
# and cites the paper by its title and author.
file(READ "${CITATION}" text)
foreach(needed
    "\nversion: ${VERSION}\n"
    "\nlicense: BSD-3-Clause\n"
    "title: \"Curvature–Driven Dynamics on S³: A Geometric Atlas\""
    "family-names: Mityushov")
  string(FIND "${text}" "${needed}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "CITATION.cff lacks '${needed}'")
  endif()
endforeach()
