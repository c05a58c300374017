// CITATION.cff: valid YAML that names the version being built and the paper's author, so a
// release cannot cite a stale version or lose the paper it implements.
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace {

const std::string kSource = DLC_SOURCE_DIR;

TEST(Citation, NamesThisVersionAndThePaper) {
  const YAML::Node cff = YAML::LoadFile(kSource + "/CITATION.cff");
  EXPECT_EQ(cff["cff-version"].as<std::string>(), "1.2.0");
  EXPECT_EQ(cff["version"].as<std::string>(), DLC_PROJECT_VERSION);
  EXPECT_EQ(cff["license"].as<std::string>(), "BSD-3-Clause");
  const YAML::Node paper = cff["preferred-citation"];
  ASSERT_TRUE(paper.IsMap());
  EXPECT_EQ(paper["type"].as<std::string>(), "article");
  ASSERT_TRUE(paper["authors"].IsSequence());
  ASSERT_EQ(paper["authors"].size(), 1u);
  EXPECT_EQ(paper["authors"][0]["family-names"].as<std::string>(), "Lee");
  EXPECT_EQ(paper["authors"][0]["given-names"].as<std::string>(), "Soo Cheol");
  EXPECT_NE(paper["authors"][0]["affiliation"].as<std::string>().find("Taegu University"),
            std::string::npos);
}

TEST(Citation, LicenseFileIsTheOneCited) {
  std::ifstream license(kSource + "/LICENSE");
  ASSERT_TRUE(license) << "LICENSE missing";
  std::string first_line;
  std::getline(license, first_line);
  EXPECT_EQ(first_line, "BSD 3-Clause License");
}

}  // namespace
