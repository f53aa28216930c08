# Every file format: strict JSON and CSV readers, camera calibrations, --set overrides, the
# writers of scenarios, sessions, trajectories and tracks, atomic writes and
# the SHA-256 of inputs. nlohmann-json is public (the headers use it);
# OpenSSL and toml++ (anipose's calibration.toml) are private.
octoarm_add_library(NAME io
  SRCS
    interrupt.cc
    calibration_io.cc
    csv_fields.cc
    json_reader.cc
    overrides.cc
    scenario_io.cc
    session_io.cc
    output_writer.cc
    number_text.cc
    trajectory_io.cc
    tracking_io.cc
    stage_io.cc
    tables.cc
  PUBLIC_LINK_LIBS octoarm::core octoarm::analysis nlohmann_json::nlohmann_json
  PRIVATE_LINK_LIBS OpenSSL::Crypto tomlplusplus::tomlplusplus)

octoarm_add_test(NAME core/io/scenario_io_test SRCS scenario_io_test.cc LINK_LIBS octoarm::io)
octoarm_add_test(NAME core/io/session_io_test SRCS session_io_test.cc LINK_LIBS octoarm::io)
octoarm_add_test(NAME core/io/output_writer_test SRCS output_writer_test.cc LINK_LIBS octoarm::io)
octoarm_add_test(NAME core/io/tracking_io_test SRCS tracking_io_test.cc LINK_LIBS octoarm::io)
octoarm_add_test(NAME core/io/trajectory_io_test SRCS trajectory_io_test.cc LINK_LIBS octoarm::io)
octoarm_add_test(NAME core/io/tables_test SRCS tables_test.cc LINK_LIBS octoarm::io)
octoarm_add_test(NAME core/io/number_text_test SRCS number_text_test.cc LINK_LIBS octoarm::io)
octoarm_add_test(NAME core/io/calibration_io_test SRCS calibration_io_test.cc LINK_LIBS octoarm::io)
