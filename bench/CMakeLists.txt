find_package(benchmark CONFIG REQUIRED)
add_executable(frustra_bench frustra_bench.cpp)
target_link_libraries(frustra_bench PRIVATE frustra::internal benchmark::benchmark)
target_include_directories(frustra_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(frustra_bench PRIVATE -Wall -Wextra)
target_compile_definitions(frustra_bench PRIVATE FRUSTRA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# Not a Google Benchmark: a table of accuracy against the refraction tolerance.
add_executable(frustra_tolerance_convergence tolerance_convergence.cpp)
target_link_libraries(frustra_tolerance_convergence PRIVATE frustra::internal)
target_include_directories(frustra_tolerance_convergence PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(frustra_tolerance_convergence PRIVATE -Wall -Wextra)
target_compile_definitions(frustra_tolerance_convergence PRIVATE FRUSTRA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# Not a Google Benchmark: degenerate scenes under each kernel (see its header).
find_package(CLI11 CONFIG REQUIRED)
add_executable(frustra-robustness robustness.cpp)
target_link_libraries(frustra-robustness PRIVATE frustra::internal CLI11::CLI11)
target_compile_options(frustra-robustness PRIVATE -Wall -Wextra)
# In CI: generated degenerate scenes break nothing under filtered and exact
# (the program exits non-zero if they do).
if(FRUSTRA_BUILD_TESTS)
  add_test(NAME robustness.generated_scenes COMMAND frustra-robustness -k 40 --timeout 300)
endif()

# Not a Google Benchmark: time and memory against scene size (see its header).
add_executable(frustra-scale scale.cpp)
target_link_libraries(frustra-scale PRIVATE frustra::internal CLI11::CLI11)
target_include_directories(frustra-scale PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(frustra-scale PRIVATE -Wall -Wextra)
target_compile_definitions(frustra-scale PRIVATE FRUSTRA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
