// The generic YAML archive: any struct that names its fields is read and
// written, with errors that name the file, the line and the field.
#include "config/archive.h"

#include <gtest/gtest.h>

namespace mearm::config {
namespace {

enum class Shade { kLight, kDark };
const std::array<std::pair<Shade, const char*>, 2>& EnumNames(Shade) {
  static const std::array<std::pair<Shade, const char*>, 2> n = {{{Shade::kLight, "light"}, {Shade::kDark, "dark"}}};
  return n;
}

struct Inner {
  double gain = 1.0;
  std::array<double, 2> range{0, 1};
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(gain));
    a->Visit(MEARM_NVP(range));
  }
  void Validate() const {
    if (range[0] > range[1]) throw std::invalid_argument("range must be [min, max]");
  }
};

struct Outer {
  std::string name = "x";
  int count = 3;
  bool on = true;
  std::uint64_t seed = 7;
  Shade shade = Shade::kLight;
  Inner inner;
  std::vector<Inner> more;
  std::optional<double> maybe;
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(name));
    a->Visit(MEARM_NVP(count));
    a->Visit(MEARM_NVP(on));
    a->Visit(MEARM_NVP(seed));
    a->Visit(MEARM_NVP(shade));
    a->Visit(MEARM_NVP(inner));
    a->Visit(MEARM_NVP(more));
    a->Visit(MEARM_NVP(maybe));
  }
};

TEST(Archive, ReadsWhatItWroteAndKeepsDefaultsForMissingKeys) {
  Outer o;
  o.name = "cell";
  o.count = -2;
  o.on = false;
  o.seed = 18446744073709551615ULL;
  o.shade = Shade::kDark;
  o.inner = {0.1 + 0.2, {-1.5, 2.25}};
  o.more = {{3, {0, 4}}};
  o.maybe = 1e-300;
  const Outer back = ParseYaml<Outer>(ToYaml(o), "round trip");
  EXPECT_EQ(back.name, "cell");
  EXPECT_EQ(back.count, -2);
  EXPECT_FALSE(back.on);
  EXPECT_EQ(back.seed, 18446744073709551615ULL);
  EXPECT_EQ(back.shade, Shade::kDark);
  EXPECT_EQ(back.inner.gain, 0.1 + 0.2);  // every bit
  EXPECT_EQ(back.inner.range[1], 2.25);
  ASSERT_EQ(back.more.size(), 1u);
  EXPECT_EQ(back.more[0].range[1], 4);
  EXPECT_EQ(back.maybe, 1e-300);
  const Outer defaults = ParseYaml<Outer>("count: 5\n", "partial");
  EXPECT_EQ(defaults.count, 5);
  EXPECT_EQ(defaults.name, "x");
  EXPECT_FALSE(defaults.maybe.has_value());
}

void ExpectError(const std::string& yaml, const std::string& needle, Missing missing = Missing::kKeepDefault) {
  try {
    ParseYaml<Outer>(yaml, "t.yaml", missing);
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Archive, BadValuesAreNamedByFileLineAndField) {
  ExpectError("count: 2\ninner:\n  gain: fast\n", "t.yaml:3: inner.gain: must be a finite number, got 'fast'");
  ExpectError("inner: {gain: .nan}\n", "inner.gain: must be a finite number");
  ExpectError("inner: {gain: 1e309}\n", "inner.gain: must be a finite number");
  ExpectError("inner: {range: [1]}\n", "inner.range: must be a list of 2");
  ExpectError("inner: {range: [2, 1]}\n", "inner: range must be [min, max]");
  ExpectError("shade: grey\n", "shade: 'grey' is not one of: light, dark");
  ExpectError("seed: -1\n", "seed: must be a whole number from 0 to 2^64-1, got '-1'");
  ExpectError("seed: 18446744073709551616\n", "seed: must be a whole number from 0 to 2^64-1");
  ExpectError("cuont: 2\n", "t.yaml:1: cuont: unknown key (expected one of: count, inner, maybe, more, name, on, seed, shade)");
  ExpectError("on: maybe\n", "on: must be true or false");
  ExpectError("count: 2.5\n", "count: must be a whole number");
  ExpectError("more: {gain: 1}\n", "more: must be a list");
  ExpectError("- 1\n- 2\n", "(top level): must be a mapping");
  ExpectError("name: x\n", "count: is required", Missing::kError);
  ExpectError("count: [\n", "t.yaml:2: not valid YAML");
}

TEST(Archive, AFileThatIsAFolderOrMissingIsNamed) {
  try {
    LoadYamlFile<Outer>(::testing::TempDir());
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder, not a YAML file"), std::string::npos) << e.what();
  }
  try {
    LoadYamlFile<Outer>("/nonexistent/x.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.yaml: cannot open the file"), std::string::npos) << e.what();
  }
}

TEST(Archive, APathInsideTheFileSelectsTheValue) {
  const YamlSource source("p.yaml");
  const YAML::Node root = source.Parse("profiles:\n  a: {gain: 2}\n  b: {gain: 3}\n");
  EXPECT_EQ(ReadYaml<Inner>(source, root, "profiles.b").gain, 3);
  try {
    ReadYaml<Inner>(source, root, "profiles.c");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("profiles.c: no such entry (have: a, b)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mearm::config
