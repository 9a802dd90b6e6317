# Debian's SuiteSparse 5.x ships no CMake config: locate the libraries by hand.
find_path(SUITESPARSE_INCLUDE_DIR amd.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib amd colamd ccolamd cholmod spqr suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY NAMES ${lib} REQUIRED)
  add_library(SuiteSparse::${lib} UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::${lib} PROPERTIES
    IMPORTED_LOCATION "${SUITESPARSE_${lib}_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SUITESPARSE_INCLUDE_DIR}")
endforeach()
