#pragma once

#include <string>
#include <vector>

namespace dlc {

/// The files an MJCF model loads besides itself, as its XML names them: every `include file`
/// (read in turn for what it names), and the asset files of `mesh`, `hfield`, `skin` (under
/// `compiler meshdir`) and `texture` (file and the six cube faces, under `compiler
/// texturedir`). Paths as MuJoCo 2.2 resolves them: relative to the folder of the main model
/// file, in the order first named, each once. Read from the text, without MuJoCo (the scenario
/// layer does not link it); comments are skipped. A file named by an absolute path is left out
/// (it is the same on every machine or nowhere). A URDF names no such files here (its meshes
/// are not read). Throws ScenarioError naming the file for one it cannot read, and for a path
/// that leaves the model's folder (a copy keeping the layout could not hold it).
std::vector<std::string> MjcfDependencies(const std::string& model_path);

}  // namespace dlc
