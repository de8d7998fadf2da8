# Benchmarks behind `cfgail bench`: each file measures one thing against its limit and returns JSON.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(bench_sources)
  cfgail_library(cfgail_bench SOURCES ${bench_sources}
    DEPS cfgail_run)
endif()
