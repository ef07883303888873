#pragma once
// `topomap view [DIR | SOURCE TARGET] [--port P] [-o DIR]`: starts the viewer's server on
// 127.0.0.1 (view_server.h), prints its URL and serves until Ctrl-C.
#include "cli/arguments.h"
#include "view/view_server.h"

namespace topomap::view {

// The command's specification (for the table of commands) and the command itself; `run_map`
// runs the map command in this process.
cli::CommandSpec view_spec();
int run_view(const cli::Arguments& args, const MapRunner& run_map);

}  // namespace topomap::view
