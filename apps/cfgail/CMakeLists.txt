add_executable(cfgail main.cc data_commands.cc train_commands.cc bench_command.cc
  render_command.cc)
target_include_directories(cfgail PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cfgail PRIVATE cfgail_eval cfgail_viz cfgail_bench CLI11::CLI11)
set_property(TARGET cfgail PROPERTY JOB_POOL_COMPILE heavy)
