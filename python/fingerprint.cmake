# Writes modalkin/_build.py with SOURCE_HASH, the fingerprint of the sources the package is built from,
# so that the tests can tell a module built from older sources (tests/with_venv.py computes the same).
# The fingerprint: SHA-256 of "<path relative to ROOT> <SHA-256 of the file>\n" over the files, sorted.
#   cmake -DROOT=<source dir> -DOUTPUT=<file> -P fingerprint.cmake
file(GLOB_RECURSE files RELATIVE ${ROOT} ${ROOT}/include/*.hpp ${ROOT}/instances/* ${ROOT}/python/src/* ${ROOT}/python/modalkin/*.py)
list(APPEND files python/CMakeLists.txt)
list(SORT files)
set(lines "")
foreach(f IN LISTS files)
  file(SHA256 ${ROOT}/${f} h)
  string(APPEND lines "${f} ${h}\n")
endforeach()
string(SHA256 fingerprint "${lines}")
file(WRITE ${OUTPUT}.tmp "# Generated at build time by python/fingerprint.cmake: the sources this package was built from.\nSOURCE_HASH = \"${fingerprint}\"\n")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.tmp)
