// The files an MJCF model loads (dlc/scenario/plant_types/mjcf_dependencies.h), read from its
// text as MuJoCo 2.2 resolves them: includes from the main model's folder, meshes and height
// fields under meshdir, textures under texturedir (wherever <compiler> stands), each once.
#include "dlc/scenario/plant_types/mjcf_dependencies.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dlc/common/scenario_error.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using test::FreshDir;

void Write(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

TEST(MjcfDependencies, IncludesAndAssetsUnderTheCompilersFolders) {
  const FreshDir dir("mjcf_dependencies");
  Write(dir / "arm.xml",
        "<mujoco><asset><mesh name='a' file='link.stl'/>"
        "<texture name='sky' type='skybox' fileright='r.png' fileleft='l.png' fileup='u.png' "
        "filedown='d.png' filefront='f.png' fileback='b.png'/>"
        "<hfield name='ground' file='ground.png'/><mesh name='b' file='link.stl'/>"
        "<mesh name='c' file='/abs/elsewhere.stl'/></asset>"
        "<!-- <include file='old.xml'/> -->"
        "<include file='parts/tool.xml'/><include file=\"parts/tool.xml\"/></mujoco>");
  // Its <compiler> comes last and from an included file, and applies to the whole model.
  Write(dir / "parts" / "tool.xml",
        "<mujoco><include file='parts/settings.xml'/><asset>"
        "<texture name='t' file='wood.png'/></asset></mujoco>");
  Write(dir / "parts" / "settings.xml",
        "<mujoco><compiler meshdir=\"meshes\" texturedir='textures/'/></mujoco>");
  EXPECT_THAT(MjcfDependencies((dir / "arm.xml").string()),
              ElementsAre("parts/tool.xml", "parts/settings.xml", "meshes/link.stl",
                          "textures/r.png", "textures/l.png", "textures/u.png", "textures/d.png",
                          "textures/f.png", "textures/b.png", "meshes/ground.png",
                          "textures/wood.png"));
}

TEST(MjcfDependencies, AModelThatLoadsNothingHasNone) {
  EXPECT_TRUE(
      MjcfDependencies(std::string(DLC_SOURCE_DIR) + "/scenarios/models/ur5e_class_arm.xml")
          .empty());
}

TEST(MjcfDependencies, AMissingIncludeIsNamedWithWhoIncludesIt) {
  const FreshDir dir("mjcf_missing_include");
  Write(dir / "arm.xml", "<mujoco><include file='parts/gone.xml'/></mujoco>");
  try {
    MjcfDependencies((dir / "arm.xml").string());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot read " + (dir / "parts/gone.xml").string() +
                                    " (included by " + (dir / "arm.xml").string() + ")"));
  }
}

// A file outside the model's folder could not keep its place in a copy of that folder.
TEST(MjcfDependencies, AFileOutsideTheModelsFolderIsNamed) {
  const FreshDir dir("mjcf_outside");
  Write(dir / "model" / "arm.xml",
        "<mujoco><compiler meshdir='../meshes'/><asset><mesh file='a.stl'/></asset></mujoco>");
  try {
    MjcfDependencies((dir / "model" / "arm.xml").string());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("names ../meshes/a.stl, outside the model's folder"));
  }
}

}  // namespace
}  // namespace dlc
