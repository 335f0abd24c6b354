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
# The case parser's fuzz target (tests/fuzz): its corpus replayed by this build, and a bounded
# libFuzzer run of a separate clang build where clang++ has libFuzzer. (With FIBRENET_FUZZ=ON the
# top-level CMakeLists.txt adds tests/fuzz itself, for the libFuzzer binary only.)
if(NOT FIBRENET_FUZZ)
  add_subdirectory(fuzz)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reference/CMakeLists.txt)
  add_subdirectory(reference)
endif()
# The DEM library's folders include each other without a cycle (tests/architecture/folder_graph.py).
add_test(NAME architecture.folder_graph
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/folder_graph.py)
set_tests_properties(architecture.folder_graph PROPERTIES LABELS architecture)

# The C++ sources against .clang-format (tests/format/check_format.sh, docs/development.md).
add_test(NAME format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.sh)
set_tests_properties(format PROPERTIES LABELS format)
add_test(NAME postprocess
         COMMAND /usr/bin/python3 -m unittest discover -s tests/postprocess -t .
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(postprocess PROPERTIES LABELS postprocess
                     ENVIRONMENT "FIBRENET=$<TARGET_FILE:fibrenet>")
# One ctest test per class of a Python test module, so they run side by side; each gets the
# fibrenet program (FIBRENET) and a directory of its own (FIBRENET_TEST_DIR).
function(add_python_test_classes label module)
  foreach(cls ${ARGN})
    add_test(NAME ${label}.${cls} COMMAND /usr/bin/python3 -m unittest -v ${module}.${cls}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${label}.${cls} PROPERTIES LABELS ${label} ENVIRONMENT
      "FIBRENET=$<TARGET_FILE:fibrenet>;FIBRENET_TEST_DIR=${CMAKE_CURRENT_BINARY_DIR}/${label}/${cls}")
  endforeach()
endfunction()
# Faults of `fibrenet run`: concurrent runs, signals, SIGKILL, a full disk, --from, --resume.
add_python_test_classes(faults tests.faults.test_run_faults
                        ConcurrentRun Interrupt Kill WriteFailure FromAndResume)
# `fibrenet run --np 2` of a TOML case (docs/parallel.md).
add_python_test_classes(faults tests.faults.test_ranks Ranks)
set_tests_properties(faults.Ranks PROPERTIES PROCESSORS 2)
if(FIBRENET_WITH_OPENFOAM)
  # fibreFoam's validation (tests/coupling).
  add_python_test_classes(coupling tests.coupling.test_fibrefoam SphereTerminalVelocity
                          FibreSedimentation FixedBed MatPermeability JefferyOrbit ParallelRun Exchange
                          DryFormingCase)
  set_tests_properties(coupling.ParallelRun PROPERTIES PROCESSORS 2)
endif()
# The files fibrenet writes: the declared layout (dem/src/io/output_layout.cpp) against
# docs/output.md and against a tiny chain's files; that chain's XDMF files in ParaView's readers.
add_python_test_classes(output tests.output.test_layout Reference RealFiles)
add_python_test_classes(paraview tests.output.test_paraview ParaView)
# The DEM on 1, 2 and 3 MPI ranks (tests/mpi; oversubscribed on a 2-core machine).
add_executable(mpi_tests mpi/test_decomposition.cpp)
target_link_libraries(mpi_tests PRIVATE fibredem GTest::gtest)
foreach(ranks 1 2 3)
  add_test(NAME mpi.ranks_${ranks}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe
                   $<TARGET_FILE:mpi_tests>)
  set_tests_properties(mpi.ranks_${ranks} PROPERTIES LABELS mpi PROCESSORS ${ranks}
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
endforeach()
