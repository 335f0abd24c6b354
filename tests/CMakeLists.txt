# Every tests/<kind>/test_*.cpp joins the GoogleTest binary of its kind; ctest lists each test.
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(kind unit validation)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/test_*.cpp)
  if(sources)
    add_executable(${kind}_tests ${sources})
    target_link_libraries(${kind}_tests PRIVATE fibredem fibrecfd GTest::gtest_main)
    target_compile_definitions(${kind}_tests PRIVATE FIBRENET_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               FIBRENET_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${kind}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${kind})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reference/CMakeLists.txt)
  add_subdirectory(reference)
endif()
add_test(NAME postprocess
         COMMAND /usr/bin/python3 -m unittest discover -s tests/postprocess -t .
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(postprocess PROPERTIES LABELS postprocess)
if(FIBRENET_WITH_OPENFOAM)
  # fibreFoam's validation (tests/coupling): one ctest test per class, so they run side by side.
  foreach(cls SphereTerminalVelocity FibreSedimentation FixedBed JefferyOrbit ParallelRun Exchange
              DryFormingCase)
    add_test(NAME coupling.${cls}
             COMMAND /usr/bin/python3 -m unittest -v tests.coupling.test_fibrefoam.${cls}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(coupling.${cls} PROPERTIES LABELS coupling ENVIRONMENT
      "FIBRENET=$<TARGET_FILE:fibrenet>;FIBRENET_TEST_DIR=${CMAKE_CURRENT_BINARY_DIR}/coupling/${cls}")
  endforeach()
  set_tests_properties(coupling.ParallelRun PROPERTIES PROCESSORS 2)
endif()
