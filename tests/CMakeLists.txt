# deal.II-style tests: <folder>/<name>.cc + <name>[.mpirun=N].output, compared with numdiff.
set(TEST_LIBRARIES valsalva)
set(TEST_TARGET valsalva_app)
set(TEST_TIME_LIMIT 900)
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
foreach(_folder base fluid scene circulation structure coupling checkpoint image)
  add_subdirectory(${_folder})
endforeach()

# The benches' own checks, with Debian's python (the benches' interpreter): their command line,
# the leaflets' swept volume of the sealing bench, the flow and closing volumes, and the folds' measures.
foreach(_check check_options check_surface_volume check_flow_volumes check_leaflet_folds)
  add_test(NAME bench/${_check} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/${_check}.py)
endforeach()
