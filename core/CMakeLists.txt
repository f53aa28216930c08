# Shared vocabulary (units, scenario, session, trajectory) and file I/O.
octoarm_add_library(NAME core
  SRCS
    bend.cc
    camera.cc
    check.cc
    polyline.cc
    scenario.cc
    signal.cc
    statistics.cc
    trajectory.cc
    logging.cc
    progress.cc
    io/json_reader.cc
    io/overrides.cc
    io/render_io.cc
    io/scenario_io.cc
    io/session_io.cc
    io/output_writer.cc
    io/trajectory_io.cc
    io/tracking_io.cc
    io/stage_io.cc
  PUBLIC_LINK_LIBS Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE_LINK_LIBS spdlog::spdlog OpenSSL::Crypto)
target_compile_definitions(octoarm_core PRIVATE OCTOARM_VERSION="${PROJECT_VERSION}")

octoarm_add_test(NAME core/scenario_io_test SRCS io/scenario_io_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/session_io_test SRCS io/session_io_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/output_writer_test SRCS io/output_writer_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/camera_test SRCS camera_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/render_io_test SRCS io/render_io_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/signal_test SRCS signal_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/bend_test SRCS bend_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/statistics_test SRCS statistics_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/tracking_io_test SRCS io/tracking_io_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/polyline_test SRCS polyline_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/check_test SRCS check_test.cc LINK_LIBS octoarm::core)
