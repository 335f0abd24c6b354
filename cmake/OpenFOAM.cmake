# Building against Debian's OpenFOAM (ESI v1912) without wmake (docs/coupling.md, "Building").
# The packages openfoam/libopenfoam ship the libraries in /usr/lib but no headers; the matching
# source package (`apt-get source openfoam`, fetched by `make deps`) has them. wmake compiles
# against per-library lnInclude folders (links to every .H and .C of the library, since templates
# include their .C); they are made here once, as symlink farms in the build tree.
#
#   openfoam_target(NAME SOURCES... )   an executable with OpenFOAM's flags and libraries
set(FIBRENET_OPENFOAM_SOURCE "" CACHE PATH
    "OpenFOAM 1912 source tree (apt-get source openfoam); empty: the newest .deps/openfoam-*")
if(NOT FIBRENET_OPENFOAM_SOURCE)
  file(GLOB candidates LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/.deps/openfoam-1912*)
  list(SORT candidates)
  list(POP_BACK candidates FIBRENET_OPENFOAM_SOURCE)
endif()
if(NOT EXISTS "${FIBRENET_OPENFOAM_SOURCE}/src/OpenFOAM/include/OSspecific.H")
  message(FATAL_ERROR "FIBRENET_WITH_OPENFOAM: no OpenFOAM 1912 source tree at "
                      "'${FIBRENET_OPENFOAM_SOURCE}'; `make deps` fetches it into .deps/ "
                      "(apt-get source openfoam), or set FIBRENET_OPENFOAM_SOURCE")
endif()

set(_of_libraries OpenFOAM finiteVolume meshTools Pstream)
foreach(lib IN LISTS _of_libraries)
  find_library(OPENFOAM_${lib}_LIBRARY NAMES ${lib} PATHS /usr/lib NO_DEFAULT_PATH REQUIRED)
  add_library(OpenFOAM::${lib} SHARED IMPORTED)
  set_target_properties(OpenFOAM::${lib} PROPERTIES IMPORTED_LOCATION ${OPENFOAM_${lib}_LIBRARY})
endforeach()

# lnInclude of each source folder the solver's headers come from.
set(_of_include_roots OpenFOAM OSspecific/POSIX finiteVolume meshTools)
set(_of_include_dirs "")
foreach(root IN LISTS _of_include_roots)
  set(link_dir ${CMAKE_BINARY_DIR}/openfoam-include/${root}/lnInclude)
  if(NOT EXISTS ${link_dir}/.complete)
    message(STATUS "OpenFOAM: linking the headers of src/${root}")
    file(REMOVE_RECURSE ${link_dir})
    file(MAKE_DIRECTORY ${link_dir})
    file(GLOB_RECURSE files ${FIBRENET_OPENFOAM_SOURCE}/src/${root}/*.H
                            ${FIBRENET_OPENFOAM_SOURCE}/src/${root}/*.C)
    foreach(f IN LISTS files)
      get_filename_component(name ${f} NAME)
      if(NOT EXISTS ${link_dir}/${name})  # wmakeLnInclude keeps the first of equal names
        file(CREATE_LINK ${f} ${link_dir}/${name} SYMBOLIC)
      endif()
    endforeach()
    file(TOUCH ${link_dir}/.complete)
  endif()
  list(APPEND _of_include_dirs ${link_dir})
endforeach()
list(APPEND _of_include_dirs ${FIBRENET_OPENFOAM_SOURCE}/src/OpenFOAM/include)

function(openfoam_target name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} SYSTEM PRIVATE ${_of_include_dirs})
  # wmake's linux64Gcc DP Int32 Opt rules; OpenFOAM 1912 compiles as C++14 (not 20).
  target_compile_definitions(${name} PRIVATE OPENFOAM=1912 WM_DP WM_LABEL_SIZE=32 NoRepository
                             linux64 WM_ARCH_OPTION=64)
  target_compile_options(${name} PRIVATE -ftemplate-depth-100)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 14)
  # Debian links --as-needed by default, which drops the libraries whose only use is to register
  # boundary conditions and schemes at load time.
  target_link_options(${name} PRIVATE -Wl,--add-needed -Wl,--no-as-needed)
  foreach(lib IN LISTS _of_libraries)
    target_link_libraries(${name} PRIVATE OpenFOAM::${lib})
  endforeach()
  target_link_libraries(${name} PRIVATE dl m)
endfunction()
