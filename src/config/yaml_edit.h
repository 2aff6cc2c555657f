#pragma once
/// @file
/// A YAML file's values named by their paths, for what-if sweeps: the
/// scalar leaves of a document ("profiles.paper.camera.position_std_cm",
/// "dh[1].a_cm") and a copy of the document with one of them set. The
/// edited document is read back by the file's own loader, which checks the
/// value as it checks any file.

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace mearm::config {

/// Every scalar leaf's path, in document order (maps by key, sequences by [i]).
std::vector<std::string> ScalarLeafPaths(const YAML::Node& root);

/// Sets the scalar at `path` to `value` (in place: `root` shares its nodes).
/// Throws std::invalid_argument when `path` is not a scalar leaf of `root`.
void SetScalarAt(YAML::Node root, const std::string& path, const std::string& value);

/// The scalar at `path` as text. Throws std::invalid_argument when `path`
/// is not a scalar leaf of `root`.
std::string ScalarAt(const YAML::Node& root, const std::string& path);

/// The document as YAML text (comments are not kept).
std::string EmitYaml(const YAML::Node& root);

}  // namespace mearm::config
