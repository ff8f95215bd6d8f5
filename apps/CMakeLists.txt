find_package(CLI11 CONFIG REQUIRED)

add_executable(frustra-render frustra_render.cpp progress.cpp)
target_link_libraries(frustra-render PRIVATE frustra::frustra CLI11::CLI11)
target_compile_options(frustra-render PRIVATE -Wall -Wextra)
install(TARGETS frustra-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# A developer's tool: the scene generator is internal, linked in statically.
add_executable(frustra-fuzzgen frustra_fuzzgen.cpp)
target_link_libraries(frustra-fuzzgen PRIVATE frustra::internal CLI11::CLI11)
target_compile_options(frustra-fuzzgen PRIVATE -Wall -Wextra)
install(TARGETS frustra-fuzzgen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

find_package(nlohmann_json CONFIG REQUIRED)
add_executable(frustra-debug frustra_debug.cpp progress.cpp)
target_link_libraries(frustra-debug PRIVATE frustra::frustra CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(frustra-debug PRIVATE -Wall -Wextra)
install(TARGETS frustra-debug RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(frustra-merge frustra_merge.cpp)
target_link_libraries(frustra-merge PRIVATE frustra::frustra CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(frustra-merge PRIVATE -Wall -Wextra)
install(TARGETS frustra-merge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
