#pragma once

namespace octoarm {

// The project version, from CMake's project(VERSION); every output file carries it.
const char* Version();

}  // namespace octoarm
