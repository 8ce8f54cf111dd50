// YamlParamSource: what rosparam load makes of the YAML files (flattened keys, later files
// replace, a map replaces a leaf's sub-keys), wrong types refused by name, prefixed views.
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "aerial_phri/common/yaml_param_source.h"

using aerial_phri::ParamSource;
using aerial_phri::YamlParamSource;

namespace {
std::string writeTemp(const std::string& text) {
  char name[] = "/tmp/param_source_XXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  std::ofstream(name) << text;
  return name;
}
}  // namespace

TEST(YamlParamSource, FlattensLaterFilesReplaceAndOverridesWin) {
  const std::string a = writeTemp("law: geometric\nloss_of_control:\n  max_tilt: 1.0\n  time: 0.2\nk: [1, 2.5, 3]\n");
  const std::string b = writeTemp("loss_of_control:\n  max_tilt: 0.8\n");
  YamlParamSource p;
  p.load(a);
  p.load(b);
  double tilt = 0.0, time = 0.0;
  EXPECT_TRUE(p.get("loss_of_control/max_tilt", &tilt));
  EXPECT_DOUBLE_EQ(tilt, 0.8);  // the later file's
  EXPECT_TRUE(p.get("loss_of_control/time", &time));
  EXPECT_DOUBLE_EQ(time, 0.2);  // kept: the later file set only its sibling
  std::vector<double> k;
  EXPECT_TRUE(p.get("k", &k));
  ASSERT_EQ(k.size(), 3u);
  EXPECT_DOUBLE_EQ(k[1], 2.5);
  std::string law;
  EXPECT_TRUE(p.get("law", &law));
  EXPECT_EQ(law, "geometric");
  p.set("law", std::string("super_twisting"));
  EXPECT_TRUE(p.get("law", &law));
  EXPECT_EQ(law, "super_twisting");
  double missing = 7.0;
  EXPECT_FALSE(p.get("nothing/here", &missing));
  EXPECT_DOUBLE_EQ(missing, 7.0);  // a missing key keeps the default
  std::unique_ptr<ParamSource> loc = p.under("loss_of_control");
  EXPECT_TRUE(loc->get("max_tilt", &tilt));
  EXPECT_DOUBLE_EQ(tilt, 0.8);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(YamlParamSource, WrongTypesAreRefusedNamingFileAndKey) {
  const std::string a = writeTemp("gain: fast\nflag: 3\nlist: 2.0\n");
  YamlParamSource p;
  p.load(a, "controller");
  double gain = 0.0;
  try {
    p.get("controller/gain", &gain);
    FAIL() << "a string read as a number";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(a + ": `controller/gain` must be a number"), std::string::npos) << e.what();
  }
  bool flag = false;
  EXPECT_THROW(p.get("controller/flag", &flag), std::runtime_error);
  std::vector<double> list;
  EXPECT_THROW(p.get("controller/list", &list), std::runtime_error);
  EXPECT_THROW(p.load("/nonexistent/file.yaml"), std::runtime_error);
  std::remove(a.c_str());
}
