find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_executable(frustra_tests
  predicates_test.cpp
  polygon_test.cpp
  footprints_test.cpp
  splitter_test.cpp
  lights_test.cpp
  loader_test.cpp
  render_test.cpp
  ledger_test.cpp
  mirror_test.cpp
  glass_test.cpp
  directional_test.cpp
  dispersion_test.cpp
  medium_test.cpp
  texture_test.cpp
  degeneracy_test.cpp
  real_asset_test.cpp
  scene_generator_test.cpp
  debug_test.cpp
  shard_test.cpp
  bvh_test.cpp
  smooth_test.cpp
  smooth_optics_test.cpp
  staging_test.cpp
  material_test.cpp
  environment_test.cpp
  camera_test.cpp
  fog_test.cpp)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
# CGAL: the predicates' exact stage is checked against its exact predicate.
find_package(CGAL 5.5 REQUIRED)
# The internal build: the tests check the splitter, the predicates and their
# arithmetic directly, through the library's internal headers.
target_link_libraries(frustra_tests PRIVATE frustra::internal GTest::gtest_main nlohmann_json::nlohmann_json
  tinyobjloader::tinyobjloader_double CGAL::CGAL)
target_include_directories(frustra_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(frustra_tests PRIVATE -Wall -Wextra)
target_compile_definitions(frustra_tests PRIVATE FRUSTRA_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  FRUSTRA_RENDER_BIN="$<TARGET_FILE:frustra-render>" FRUSTRA_DEBUG_BIN="$<TARGET_FILE:frustra-debug>"
  FRUSTRA_MERGE_BIN="$<TARGET_FILE:frustra-merge>")
gtest_discover_tests(frustra_tests DISCOVERY_TIMEOUT 60)

# The app on bad input: each case must exit non-zero (not by a signal) with a
# message naming the problem.
set(BAD ${PROJECT_SOURCE_DIR}/data/bad)
set(CHECK ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
set(RENDER $<TARGET_FILE:frustra-render>)
function(bad_input name pattern)
  add_test(NAME app.bad_input.${name} COMMAND bash ${CHECK} "${pattern}" ${RENDER} ${ARGN} -q)
endfunction()
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/bad_out.exr)
bad_input(missing_file "no such file" ${BAD}/does_not_exist.gltf -o ${OUT})
bad_input(directory "is a directory" ${BAD} -o ${OUT})
bad_input(not_json "not a valid glTF file" ${BAD}/not_json.gltf -o ${OUT})
bad_input(truncated_glb "not a valid glTF file" ${BAD}/truncated.glb -o ${OUT})
bad_input(buffer_out_of_range "bufferViews\\[0\\]: bytes .* lie outside buffer 0" ${BAD}/buffer_out_of_range.gltf -o ${OUT})
bad_input(accessor_out_of_range "accessors\\[0\\]: 4 elements from byte 0 do not fit" ${BAD}/accessor_out_of_range.gltf -o ${OUT})
bad_input(index_out_of_range "meshes\\[0\\].primitives\\[0\\]: index 7 out of range \\(4 vertices\\)" ${BAD}/index_out_of_range.gltf -o ${OUT})
bad_input(nan_coordinate "POSITION: vertex 2 is NaN or infinite" ${BAD}/nan_coordinate.gltf -o ${OUT})
bad_input(huge_coordinate "exceeds 1e\\+15 in magnitude" ${BAD}/huge_coordinate.gltf -o ${OUT})
bad_input(required_extension "extension 'KHR_draco_mesh_compression' is required" ${BAD}/required_extension.gltf -o ${OUT})
bad_input(negative_light "intensity must be a finite, non-negative number" ${BAD}/negative_light.gltf -o ${OUT})
bad_input(unknown_camera "no camera named 'nope'" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o ${OUT} --camera nope)
bad_input(node_cycle "the node hierarchy has a cycle" ${BAD}/node_cycle.gltf -o ${OUT})
bad_input(bad_light_units "light-units" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o ${OUT} --light-units lumens)
bad_input(bad_width "width" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o ${OUT} --width abc)
bad_input(zero_spp "spp" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o ${OUT} --spp 0)
bad_input(missing_output "output" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf)
bad_input(bad_attenuation "materials\\[0\\]: KHR_materials_volume.attenuationColor must be numbers in \\[0, 1\\]" ${BAD}/bad_attenuation.gltf -o ${OUT})
bad_input(negative_dispersion "materials\\[0\\]: KHR_materials_dispersion.dispersion must be a finite number >= 0" ${BAD}/negative_dispersion.gltf -o ${OUT})
bad_input(too_few_bands "spectral" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o ${OUT} --spectral 2)
bad_input(rgb_and_spectral "excludes" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o ${OUT} --rgb --spectral 8)
bad_input(unwritable_output "cannot write" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o /nonexistent/dir/x.exr)
bad_input(shard_out_of_range "--shard: expected K/N with 0 <= K < N" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o ${OUT} --shard 4/4)
bad_input(shard_not_a_fraction "--shard: expected K/N" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o ${OUT} --shard two)
bad_input(shard_with_edge_spp "--edge-spp cannot be used with --shard" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o ${OUT} --shard 1/4 --edge-spp 64)
bad_input(version_1 "asset.version: glTF 1.0 is not supported" ${BAD}/version_1.gltf -o ${OUT})
bad_input(missing_buffer "buffers\\[0\\]: its file 'missing%20buffer.bin' was not found" ${BAD}/missing_buffer.gltf -o ${OUT})
bad_input(quantized_without_extension "POSITION: componentType 5122 .*KHR_mesh_quantization" ${BAD}/quantized_without_extension.gltf -o ${OUT})
bad_input(sun_not_a_list "--sun: expected X,Y,Z\\[,LUX\\]" ${BAD}/valid_minimal.gltf -o ${OUT} --sun 1,2)
bad_input(sun_zero "--sun: the direction must not be zero" ${BAD}/valid_minimal.gltf -o ${OUT} --sun 0,0,0)
bad_input(sun_negative "--sun: the light's strength must be >= 0" ${BAD}/valid_minimal.gltf -o ${OUT} --sun 0,1,0,-5)
bad_input(point_nan "--point: expected X,Y,Z\\[,CD\\]" ${BAD}/valid_minimal.gltf -o ${OUT} --point nan,1,0)
bad_input(look_from_and_camera "--look-from excludes --camera" ${BAD}/valid_minimal.gltf -o ${OUT} --look-from 1,2,3 --camera x)
bad_input(look_from_is_look_at "the look-from point \\(1, 2, 3\\) is the look-at point" ${BAD}/valid_minimal.gltf -o ${OUT} --look-from 1,2,3 --look-at 1,2,3)
bad_input(fov_out_of_range "--fov" ${BAD}/valid_minimal.gltf -o ${OUT} --fov 180)
bad_input(env_missing "does_not_exist.hdr: no such file" ${BAD}/valid_minimal.gltf -o ${OUT} --env ${BAD}/does_not_exist.hdr)
bad_input(env_not_hdr "not an OpenEXR or Radiance HDR image" ${BAD}/valid_minimal.gltf -o ${OUT} --env ${BAD}/valid_minimal.gltf)
bad_input(env_lights_zero "--env-lights" ${BAD}/valid_minimal.gltf -o ${OUT} --env ${PROJECT_SOURCE_DIR}/data/env/sky_32x16.hdr --env-lights 0)
bad_input(fog_not_a_list "--fog: expected SIGMA_S\\[,SIGMA_A\\[,G\\]\\]" ${BAD}/valid_minimal.gltf -o ${OUT} --fog 0.1,0.2,0.3,0.4)
bad_input(fog_negative "fog: the scattering and absorption coefficients must be finite numbers >= 0" ${BAD}/valid_minimal.gltf -o ${OUT} --fog 0.1,-1)
bad_input(fog_anisotropy "fog: the anisotropy g must lie in \\(-1, 1\\)" ${BAD}/valid_minimal.gltf -o ${OUT} --fog 0.1,0,1)
bad_input(unknown_kernel "--kernel: .*not in" ${PROJECT_SOURCE_DIR}/data/refs/s1_plane_point.gltf -o ${OUT} --kernel float)

# Files without a light or a camera render: what is added is announced.
function(staged name pattern)
  add_test(NAME app.staging.${name} COMMAND bash ${CHECK} --success "${pattern}" ${RENDER} ${ARGN} -q -w 64)
endfunction()
set(LOADER ${PROJECT_SOURCE_DIR}/data/loader)
staged(no_light "note: .*no_light.gltf: the scene has no light: added 'default sun'" ${LOADER}/no_light.gltf -o ${OUT})
staged(no_camera "note: .*no_camera.gltf: the scene has no camera: added 'staged camera'" ${LOADER}/no_camera.gltf -o ${OUT})
foreach(asset Avocado WaterBottle GlassBrokenWindow WaterBottleTextured)
  staged(asset_${asset} "the scene has no light: added 'default sun'.*the scene has no camera: added 'staged camera'"
    ${PROJECT_SOURCE_DIR}/data/assets/${asset}/${asset}.gltf -o ${CMAKE_CURRENT_BINARY_DIR}/asset_${asset}.exr)
endforeach()
staged(environment "added 16 suns \\('env 1' to 'env 16'\\) cut from the environment map .*sky_32x16.hdr \\(32x16\\)"
  ${LOADER}/no_light.gltf -o ${OUT} --env ${PROJECT_SOURCE_DIR}/data/env/sky_32x16.hdr --env-lights 16 --floor)
staged(fog "fog \\(scattering 0.2/m, absorption 0.05/m, g 0.3\\) fills the box from .*single scattering: [0-9]+ shafts"
  ${LOADER}/no_light.gltf -o ${OUT} --fog 0.2,0.05,0.3 --point 0,2,1)
foreach(file default_cube.glb painted_plane.gltf)
  staged(blender_${file} "the scene has no light: added 'default sun'" ${PROJECT_SOURCE_DIR}/data/blender/${file} -o ${OUT})
endforeach()
staged(requested "added 'sun 1', a sun shining from \\(0, 1, 0\\) at 5000 lux.*added 'point 1', a point light at \\(0, 2, 0\\) of 10 cd.*added 'staged camera' at \\(3, 3, 3\\) aimed at \\(0, 0, 0\\), vertical field of view 50 degrees.*added a floor"
  ${LOADER}/no_light.gltf -o ${OUT} --sun 0,2,0,5000 --point 0,2,0,10 --look-from 3,3,3 --look-at 0,0,0 --fov 50 --floor)

# frustra-fuzzgen on bad options.
set(FUZZGEN $<TARGET_FILE:frustra-fuzzgen>)
function(fuzzgen_bad_input name pattern)
  add_test(NAME fuzzgen.bad_input.${name} COMMAND bash ${CHECK} "${pattern}" ${FUZZGEN} ${ARGN})
endfunction()
fuzzgen_bad_input(unknown_kind "--kind: .*not in" --seed 1 --kind cubes -o ${CMAKE_CURRENT_BINARY_DIR}/gen.gltf)
fuzzgen_bad_input(no_seed "--seed is required" --kind soup -o ${CMAKE_CURRENT_BINARY_DIR}/gen.gltf)
fuzzgen_bad_input(bad_seed "--seed" --seed minus-one -o ${CMAKE_CURRENT_BINARY_DIR}/gen.gltf)
fuzzgen_bad_input(unwritable_output "cannot write" --seed 1 -o /nonexistent/dir/gen.gltf)

# frustra-debug on bad input and options.
set(DEBUGAPP $<TARGET_FILE:frustra-debug>)
set(DEBUG_SCENE ${PROJECT_SOURCE_DIR}/data/debug/mirror_floor.gltf)
set(DEBUG_OUT ${CMAKE_CURRENT_BINARY_DIR}/debug_bad.obj)
function(debug_bad_input name pattern)
  add_test(NAME debug.bad_input.${name} COMMAND bash ${CHECK} "${pattern}" ${DEBUGAPP} ${ARGN} -q)
endfunction()
debug_bad_input(missing_scene "no such file" ${BAD}/does_not_exist.gltf --obj ${DEBUG_OUT})
debug_bad_input(no_obj "--obj is required" ${DEBUG_SCENE})
debug_bad_input(unknown_kind "--kinds: unknown kind 'mirrors'" ${DEBUG_SCENE} --obj ${DEBUG_OUT} --kinds primary,mirrors)
debug_bad_input(light_out_of_range "--light 3: the scene has 1 lights" ${DEBUG_SCENE} --obj ${DEBUG_OUT} --light 3)
debug_bad_input(bad_pixel "--pixel 12: expected X,Y" ${DEBUG_SCENE} --obj ${DEBUG_OUT} --pixel 12)
debug_bad_input(pixel_outside "--pixel 700,10: outside the 640x427 image" ${DEBUG_SCENE} --obj ${DEBUG_OUT} --pixel 700,10)
add_test(NAME debug.staging.no_light COMMAND bash ${CHECK} --success "the scene has no light: added 'default sun'"
  ${DEBUGAPP} ${LOADER}/no_light.gltf --obj ${DEBUG_OUT} -q)
debug_bad_input(unwritable_obj "cannot write" ${DEBUG_SCENE} --obj /nonexistent/dir/tree.obj)

# The installed package works for a program outside the tree.
add_test(NAME package.find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/consumer_work ${PROJECT_SOURCE_DIR}/data/scenes/default.gltf)

# frustra-merge on bad input.
set(MERGE $<TARGET_FILE:frustra-merge>)
add_test(NAME merge.bad_input.missing_image COMMAND bash ${CHECK} "does_not_exist.exr" ${MERGE} ${BAD}/does_not_exist.exr -o ${CMAKE_CURRENT_BINARY_DIR}/merged.exr)
add_test(NAME merge.bad_input.ledgers_without_output COMMAND bash ${CHECK} "--ledgers and --ledger-json go together"
  ${MERGE} ${BAD}/does_not_exist.exr -o ${CMAKE_CURRENT_BINARY_DIR}/merged.exr --ledgers a.json)
