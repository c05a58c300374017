#include "dlc/scenario/plant_types/mjcf_dependencies.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "dlc/common/scenario_error.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path, const std::string& named_by) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ScenarioError("plant.model: cannot read " + path.string() + " (" + named_by +
                        "); give the file there or remove what names it");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Each element's name and attributes, in document order, comments left out.
struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
};

std::vector<Element> Elements(std::string text) {
  static const std::regex comment("<!--[\\s\\S]*?-->");
  static const std::regex tag("<\\s*([A-Za-z_][\\w.:-]*)([^>]*)>");
  static const std::regex attribute("([A-Za-z_][\\w.:-]*)\\s*=\\s*(\"([^\"]*)\"|'([^']*)')");
  text = std::regex_replace(text, comment, " ");
  std::vector<Element> elements;
  for (auto t = std::sregex_iterator(text.begin(), text.end(), tag); t != std::sregex_iterator();
       ++t) {
    Element element{(*t)[1].str(), {}};
    const std::string body = (*t)[2].str();
    for (auto a = std::sregex_iterator(body.begin(), body.end(), attribute);
         a != std::sregex_iterator(); ++a) {
      element.attributes[(*a)[1].str()] = (*a)[3].matched ? (*a)[3].str() : (*a)[4].str();
    }
    elements.push_back(std::move(element));
  }
  return elements;
}

// The model's files, from its folder: includes first (read as they are met), then, once every
// <compiler> is known (its directories apply to the whole model wherever it stands), assets.
class Scan {
 public:
  explicit Scan(const fs::path& model) : folder_(model.parent_path()) {
    Read(model, "the model file");
    for (const auto& [element, file] : elements_) {
      const auto attribute = [&element = element](const char* name) -> const std::string* {
        const auto found = element.attributes.find(name);
        return found == element.attributes.end() ? nullptr : &found->second;
      };
      if (element.name == "mesh" || element.name == "hfield" || element.name == "skin") {
        if (const std::string* name = attribute("file")) Add(mesh_dir_, *name, file);
      } else if (element.name == "texture") {
        for (const char* face : {"file", "fileright", "fileleft", "fileup", "filedown",
                                 "filefront", "fileback"}) {
          if (const std::string* name = attribute(face)) Add(texture_dir_, *name, file);
        }
      }
    }
  }

  const std::vector<std::string>& files() const { return files_; }

 private:
  void Read(const fs::path& file, const std::string& named_by) {
    for (Element& element : Elements(ReadText(file, named_by))) {
      std::map<std::string, std::string>& attributes = element.attributes;
      if (element.name == "compiler") {
        if (attributes.count("meshdir")) mesh_dir_ = attributes["meshdir"];
        if (attributes.count("texturedir")) texture_dir_ = attributes["texturedir"];
      } else if (element.name == "include") {
        if (const std::optional<std::string> included = Add("", attributes["file"], file)) {
          Read(folder_ / *included, "included by " + file.string());
        }
      } else {
        elements_.emplace_back(std::move(element), file);
      }
    }
  }

  // Records `name` (under `dir`, both as written in `by`) relative to the model's folder;
  // returns it when new, nothing when seen before or absolute.
  std::optional<std::string> Add(const std::string& dir, const std::string& name,
                                 const fs::path& by) {
    const fs::path written = fs::path(dir) / name;
    if (name.empty() || written.is_absolute()) return std::nullopt;
    const fs::path path = written.lexically_normal();
    if (path.empty() || *path.begin() == "..") {
      throw ScenarioError("plant.model: " + by.string() + " names " + written.string() +
                          ", outside the model's folder " + folder_.string() +
                          "; dlc split copies that folder as it is: keep the files the model "
                          "loads in it or below");
    }
    if (!seen_.insert(path.generic_string()).second) return std::nullopt;
    files_.push_back(path.generic_string());
    return files_.back();
  }

  fs::path folder_;
  std::string mesh_dir_, texture_dir_;
  std::vector<std::pair<Element, fs::path>> elements_;  // those that may name an asset
  std::set<std::string> seen_;
  std::vector<std::string> files_;
};

}  // namespace

std::vector<std::string> MjcfDependencies(const std::string& model_path) {
  const fs::path model(model_path);
  return Scan(model).files();
}

}  // namespace dlc
