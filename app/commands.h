#pragma once
// The subcommands of `octoarm`, one entry point each (COLMAP's command table):
// parse the command line, read inputs through core/io, call the stage, write
// outputs, return an exit code of app/cli.h.

namespace octoarm::app {

int ValidateMain(int argc, char** argv);
int SimulateMain(int argc, char** argv);
int EquilibriumMain(int argc, char** argv);
int SynthMain(int argc, char** argv);
int TrackMain(int argc, char** argv);
int ReconstructMain(int argc, char** argv);
int CompareMain(int argc, char** argv);
int FitMain(int argc, char** argv);
int PursuitMain(int argc, char** argv);
int StabilityMain(int argc, char** argv);
int ReproduceMain(int argc, char** argv);
int RunMain(int argc, char** argv);
int SweepMain(int argc, char** argv);
int IndexMain(int argc, char** argv);

}  // namespace octoarm::app
