// rigcook/pipeline.h: translate, process, write. Each step picks its plugin
// from the registry; outputs are written beside their destination under a
// temporary name and renamed into place, so an output is complete or absent.
#pragma once

#include <string>

#include "rigcook/plugin_host.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook {

// Reads any supported file with the reader its extension selects, and validates
// the result.
StatusOr<Scene> ReadScene(PluginRegistry& registry, const std::string& path,
                          const Options& options, Reporter& reporter);

// Checks that path can be written: its folder exists and is a folder, and it
// is not one of the inputs.
Status CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs);

// Writes with the writer the output's extension selects, through a temporary
// file in the same folder that is renamed over path only on success.
Status WriteSceneAtomically(PluginRegistry& registry, const Scene& scene, const std::string& path,
                            const Options& options, Reporter& reporter);

// convert: read input, write output.
Status Convert(PluginRegistry& registry, const std::string& input, const std::string& output,
               const Options& reader_options, const Options& writer_options, Reporter& reporter);

}  // namespace rigcook
