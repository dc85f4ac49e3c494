# Valsalva: immersed-boundary finite-element model of the aortic root on deal.II.
# One shared library (libvalsalva) and thin executables; tests and benches link the library.
cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release" FORCE)
endif()
deal_ii_initialize_cached_variables()
# C: ITK's configuration probes HDF5 with a C test program.
project(valsalva C CXX)

foreach(_feature MPI P4EST TRILINOS)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR "Valsalva needs deal.II configured with ${_feature}.")
  endif()
endforeach()

file(GLOB_RECURSE VALSALVA_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/source/*.cc)
add_library(valsalva SHARED ${VALSALVA_SOURCES})
target_include_directories(valsalva PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(valsalva PUBLIC VALSALVA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(valsalva)
# CT images (source/image only): Debian's ITK, its IO modules registered in code.
find_package(ITK 5 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONIFTI ITKIOMeta ITKIONRRD ITKIOGDCM ITKIOPNG
             ITKAnisotropicSmoothing ITKLevelSets ITKDistanceMap
             HINTS /usr/lib/cmake/ITK-5.2)
# /usr/include as -I would break the C++ headers' #include_next: keep only ITK's own folders.
set(_itk_includes ${ITK_INCLUDE_DIRS})
list(REMOVE_ITEM _itk_includes /usr/include)
foreach(_source ${VALSALVA_SOURCES})
  if(_source MATCHES "/source/image/")
    set_property(SOURCE ${_source} APPEND PROPERTY INCLUDE_DIRECTORIES ${_itk_includes})
  endif()
endforeach()
target_link_libraries(valsalva ${ITK_LIBRARIES})

add_subdirectory(app)
add_subdirectory(bench/cpp)

enable_testing()
add_subdirectory(tests)
