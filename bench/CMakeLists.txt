# bench/: Google Benchmark cases for the runtime sampler against its peers (see scripts/bench).
find_package(benchmark CONFIG)
if(NOT benchmark_FOUND)
  message(STATUS "bench: Google Benchmark (libbenchmark-dev) not found; no benchmark")
  return()
endif()

add_executable(animcurve_bench sampler_bench.cpp)
target_link_libraries(animcurve_bench PRIVATE animcurve::animcurve animcurve::parallel
                      benchmark::benchmark animcurve_warnings)

# GSL is the peer a user would otherwise reach for; without it the benchmark still runs and
# says the peer is missing.
find_package(GSL)
if(GSL_FOUND)
  target_link_libraries(animcurve_bench PRIVATE GSL::gsl)
  target_compile_definitions(animcurve_bench PRIVATE ANIMCURVE_HAVE_GSL=1)
else()
  message(STATUS "bench: GSL (libgsl-dev) not found; the benchmark runs without the GSL peer")
endif()

# Boost.Math's makima (header-only; Debian libboost-math-dev) is the second peer, a modern C++
# library a user would pick instead.
find_path(ANIMCURVE_BOOST_MAKIMA_DIR boost/math/interpolators/makima.hpp)
if(ANIMCURVE_BOOST_MAKIMA_DIR)
  target_include_directories(animcurve_bench SYSTEM PRIVATE ${ANIMCURVE_BOOST_MAKIMA_DIR})
  target_compile_definitions(animcurve_bench PRIVATE ANIMCURVE_HAVE_BOOST_MATH=1)
  set(HAVE_BOOST_MATH ON)
else()
  set(HAVE_BOOST_MATH OFF)
  message(STATUS "bench: Boost.Math (libboost-math-dev) not found; no Boost.Math peer")
endif()

# The smoke test: a tiny workload through --json, every key checked (no timing judged).
if(ANIMCURVE_BUILD_TESTS)
  add_test(NAME bench_smoke
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:animcurve_bench> -DHAVE_GSL=${GSL_FOUND}
                   -DHAVE_BOOST_MATH=${HAVE_BOOST_MATH}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.cmake)
endif()
