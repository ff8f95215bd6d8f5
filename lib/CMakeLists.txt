find_package(CGAL 5.5 REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(OpenEXR 3 CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# The library's objects, compiled once for both of its builds below.
add_library(frustra_objects OBJECT
  src/predicates.cpp
  src/fma_dispatch.cpp
  src/exact_constructions.cpp
  src/polygon.cpp
  src/ray_field.cpp
  src/scene.cpp
  src/scene_generator.cpp
  src/gltf_loader.cpp
  src/staging.cpp
  src/environment.cpp
  src/medium.cpp
  src/beam_mesh.cpp
  src/bvh.cpp
  src/lights.cpp
  src/surface_optics.cpp
  src/spectrum.cpp
  src/texture.cpp
  src/kernel.cpp
  src/splitter.cpp
  src/splitter_exact.cpp
  src/ledger.cpp
  src/report.cpp
  src/footprints.cpp
  src/tracer.cpp
  src/camera.cpp
  src/direct_view.cpp
  src/film.cpp
  src/image_io.cpp
  src/shafts.cpp
  src/renderer.cpp
)
set_target_properties(frustra_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(frustra_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(frustra_objects PUBLIC cxx_std_20)
target_compile_options(frustra_objects PRIVATE -Wall -Wextra)
# The predicates' error-free transformations and error bounds need every
# operation rounded on its own: no contraction into fused multiply-adds, even
# when built for a machine that has them (-march=native).
target_compile_options(frustra_objects PRIVATE -ffp-contract=off)
# Calls inside the library (the predicates, billions of them) go direct rather
# than through the PLT: nothing interposes frustra's own symbols.
target_compile_options(frustra_objects PRIVATE -fno-semantic-interposition)
set(FRUSTRA_PRIVATE_DEPS CGAL::CGAL OpenEXR::OpenEXR TinyGLTF::TinyGLTF TBB::tbb PkgConfig::STB
    nlohmann_json::nlohmann_json)
target_link_libraries(frustra_objects PUBLIC glm::glm PRIVATE ${FRUSTRA_PRIVATE_DEPS})

# The shared library: the public API of include/frustra only (hidden
# visibility, FRUSTRA_API in export.h), for the apps and for users.
add_library(frustra SHARED $<TARGET_OBJECTS:frustra_objects>)
add_library(frustra::frustra ALIAS frustra)
set_target_properties(frustra PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(frustra PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(frustra PUBLIC cxx_std_20)
target_link_options(frustra PRIVATE -Wl,-Bsymbolic-functions)
# Public headers use GLM's vector types; everything else is private.
target_link_libraries(frustra PUBLIC glm::glm PRIVATE ${FRUSTRA_PRIVATE_DEPS})

# The same objects as a static library with the internal headers of src/, for
# frustra's tests, benchmarks, fuzzers and developer tools, which check the
# splitter, the predicates and the generator directly. Never installed.
add_library(frustra_internal STATIC $<TARGET_OBJECTS:frustra_objects>)
add_library(frustra::internal ALIAS frustra_internal)
target_include_directories(frustra_internal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(frustra_internal PUBLIC cxx_std_20)
target_link_libraries(frustra_internal PUBLIC glm::glm ${FRUSTRA_PRIVATE_DEPS})

install(TARGETS frustra EXPORT frustraTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/frustra DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT frustraTargets NAMESPACE frustra:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/frustra)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/frustraConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/frustraConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/frustra)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/frustraConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/frustraConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/frustraConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/frustra)
