find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(greenwater_tests
  test_flood_fill.cpp
  test_fluid_solver.cpp
  test_fluid_solver_instantiations.cpp
  test_free_body.cpp
  test_geometry.cpp
  test_neighbour_search.cpp
  test_krylov.cpp
  test_operators.cpp
  test_poisson.cpp
  test_waves.cpp
  test_weighting.cpp)
target_link_libraries(greenwater_tests PRIVATE greenwater::core GTest::gtest GTest::gtest_main)
gtest_discover_tests(greenwater_tests DISCOVERY_TIMEOUT 60)
