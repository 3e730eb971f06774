// The `animcurve` command (app.cpp holds the command line).
#include "cli.hpp"

int main(int argc, char** argv) { return animcurve::cli::run_command(argc, argv); }
