#pragma once
// The subcommands of `octoarm`, one function each (COLMAP's command table):
// parse the command line, read inputs through core/io, call the stage, write
// outputs, return an exit code of app/cli.h.

namespace octoarm::app {

int RunValidate(int argc, char** argv);
int RunSimulate(int argc, char** argv);
int RunEquilibrium(int argc, char** argv);
int RunSynth(int argc, char** argv);
int RunTrack(int argc, char** argv);
int RunReconstruct(int argc, char** argv);
int RunCompare(int argc, char** argv);
int RunRun(int argc, char** argv);

}  // namespace octoarm::app
