# fibreFoam, the coupled solver: the only target that includes OpenFOAM (cmake/OpenFOAM.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/OpenFOAM.cmake)
openfoam_target(fibreFoam fibreFoam.C)
target_link_libraries(fibreFoam PRIVATE fibredem)
