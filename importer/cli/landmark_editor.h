// `rigcook landmarks edit MESH [--like OTHER] [--port N] [--no-open]`: the
// landmark editor, a local web page.
//
// The server listens on 127.0.0.1 only and prints the page's URL as the first
// line of stdout. Every path lies under a random per-session token
// (http://127.0.0.1:PORT/TOKEN/), requests whose Host is not that address are
// refused (no DNS rebinding), and a POST whose Origin is another site is
// refused. It serves the page, three.js's files from the copy installed beside
// the executable (editor/three, a fixed list), the two characters' surfaces
// and landmarks, and writes only MESH.landmarks.json (atomically) and its own
// temporary folder (previews). It stops cleanly on SIGINT or SIGTERM.
#pragma once

#include <string>

#include "rigcook/pipeline.h"
#include "rigcook/plugin_host.h"

namespace rigcook::cli {

struct EditorOptions {
  std::string mesh, like;
  int port = 0;        // 0: any free port
  bool open = true;    // start the user's browser (xdg-open)
  std::string three_dir;  // three.js's files (editor/three beside the executable)
  Options reader_options;
};

// Runs until interrupted; returns the process's exit status.
int RunLandmarkEditor(PluginRegistry& registry, const EditorOptions& options, Reporter& reporter);

}  // namespace rigcook::cli
