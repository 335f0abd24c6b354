# libfibredem: the fibre DEM library, and the `fibrenet` command.
file(GLOB_RECURSE FIBREDEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(fibredem STATIC ${FIBREDEM_SOURCES})
target_include_directories(fibredem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(fibredem PUBLIC Eigen3::Eigen fmt::fmt PkgConfig::TOMLPP fibrecfd
                      PRIVATE ${HDF5_C_LIBRARIES} MPI::MPI_C ${ZOLTAN_LIBRARY})
target_include_directories(fibredem PRIVATE ${HDF5_C_INCLUDE_DIRS} ${ZOLTAN_INCLUDE_DIR})
set_target_properties(fibredem PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(OpenMP_CXX_FOUND)
  target_link_libraries(fibredem PRIVATE OpenMP::OpenMP_CXX)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp)
  add_executable(fibrenet app/main.cpp app/openfoam_case.cpp)
  target_link_libraries(fibrenet PRIVATE fibredem CLI11::CLI11)
  if(FIBRENET_WITH_OPENFOAM)
    target_compile_definitions(fibrenet PRIVATE
                               FIBRENET_FIBREFOAM="${PROJECT_BINARY_DIR}/cfd_coupling/foam/fibreFoam")
  endif()
endif()
