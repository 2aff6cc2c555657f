// A YAML document's values by path, and a copy with one set: what sweeps
// edit. Paths through maps and lists; a path that is not a value is refused.
#include <gtest/gtest.h>

#include "config/yaml_edit.h"

namespace mearm::config {
namespace {

const char* kDoc = "ik:\n  kp: 0.1\n  solver: pdpij\ndh:\n  - {a_cm: 3.0, d_cm: 17.5}\n  - {a_cm: 22.3, d_cm: 0}\nlux: [750, 750]\n";

TEST(YamlEdit, EveryValueHasItsPathAndOneCanBeSet) {
  YAML::Node root = YAML::Load(kDoc);
  const std::vector<std::string> want = {"ik.kp", "ik.solver", "dh[0].a_cm", "dh[0].d_cm", "dh[1].a_cm", "dh[1].d_cm",
                                         "lux[0]", "lux[1]"};
  EXPECT_EQ(ScalarLeafPaths(root), want);
  YAML::Node copy = YAML::Clone(root);
  SetScalarAt(copy, "dh[1].a_cm", "25");
  SetScalarAt(copy, "lux[1]", "900");
  const YAML::Node back = YAML::Load(EmitYaml(copy));
  EXPECT_EQ(back["dh"][1]["a_cm"].as<double>(), 25.0);
  EXPECT_EQ(back["lux"][1].as<double>(), 900.0);
  EXPECT_EQ(back["dh"][0]["a_cm"].as<double>(), 3.0);
  EXPECT_EQ(root["dh"][1]["a_cm"].as<double>(), 22.3);  // the original is untouched
}

TEST(YamlEdit, APathThatIsNotAValueIsRefused) {
  YAML::Node root = YAML::Load(kDoc);
  for (const char* bad : {"ik", "ik.kd", "dh[2].a_cm", "dh[0]", "lux[", "", "dh.a_cm", "ik.kp.x"}) {
    EXPECT_THROW(SetScalarAt(root, bad, "1"), std::invalid_argument) << bad;
  }
  EXPECT_EQ(EmitYaml(root), EmitYaml(YAML::Load(kDoc)));  // nothing was added by a refused path
}

}  // namespace
}  // namespace mearm::config
