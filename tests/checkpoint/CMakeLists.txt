# Some tests here run the valsalva program itself, as a user would (to kill it, or to see that
# bad input never crashes it): they find it through VALSALVA_EXECUTABLE.
add_compile_definitions(VALSALVA_EXECUTABLE="$<TARGET_FILE:valsalva_app>")
deal_ii_pickup_tests()
foreach(_test killed_checkpoint fault_catalogue)
  if(TARGET checkpoint.${_test}.release)
    add_dependencies(checkpoint.${_test}.release valsalva_app)
  endif()
endforeach()
