#include "shared/core/config_reader.hpp"

#include <gtest/gtest.h>

namespace tandem::core {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigReader, ReadsTypedValuesAndKeepsDefaults) {
  auto r = ConfigReader::from_string("a: 2.5\nname: usv\nflag: true\nsub: {n: 3}\n", "t.yaml");
  double a = 0, missing = 7;
  std::string name;
  bool flag = false;
  int n = 0;
  r.read("a", a, positive<double>());
  r.read("missing", missing);
  r.read("name", name, not_empty());
  r.read("flag", flag);
  auto sub = r.section("sub");
  sub.read("n", n, in_range(0, 10));
  r.finish();
  EXPECT_EQ(a, 2.5);
  EXPECT_EQ(missing, 7);
  EXPECT_EQ(name, "usv");
  EXPECT_TRUE(flag);
  EXPECT_EQ(n, 3);
}

TEST(ConfigReader, UnknownKeyAnywhereIsAnErrorWithFileLineAndPath) {
  auto r = ConfigReader::from_string("a: 1\nsub:\n  n: 3\n  typo: 4\n", "t.yaml");
  double a = 0;
  int n = 0;
  r.read("a", a);
  auto sub = r.section("sub");
  sub.read("n", n);
  EXPECT_EQ(error_of([&] { r.finish(); }),
            "t.yaml:4: unknown key 'sub.typo' (misspelt, or not a setting of this component)");
}

// Found by the scenario fuzz target: a list used as a key ("{x: 1, [2, 3]: 4}")
// escaped as a yaml-cpp conversion error and ended the process.
TEST(ConfigReader, AKeyThatIsNotAWordIsAConfigError) {
  auto r = ConfigReader::from_string("goal: {x_m: 70, [64, 59]: 1}\n", "t.yaml");
  auto goal = r.section("goal");
  double x = 0;
  goal.read("x_m", x);
  const std::string e = error_of([&] { r.finish(); });
  EXPECT_NE(e.find("t.yaml:1"), std::string::npos) << e;
  EXPECT_NE(e.find("not a plain word"), std::string::npos) << e;
}

TEST(ConfigReader, WrongTypeOrRangeNamesKeyAndExpectation) {
  auto r = ConfigReader::from_string("a: fast\nb: -1\nc: [1, 2]\nmode: warp\n", "t.yaml");
  double a = 0, b = 0, c = 0;
  std::string mode;
  EXPECT_EQ(error_of([&] { r.read("a", a); }), "t.yaml:1: key 'a': expected a number, got 'fast'");
  EXPECT_EQ(error_of([&] { r.read("b", b, positive<double>()); }),
            "t.yaml:2: key 'b': expected a positive number, got '-1'");
  EXPECT_EQ(error_of([&] { r.read("c", c); }), "t.yaml:3: key 'c': expected a number, got a list");
  EXPECT_EQ(error_of([&] {
              r.read("mode", mode, one_of({"loopback", "field"}));
            }),
            "t.yaml:4: key 'mode': expected one of loopback, field, got 'warp'");
  EXPECT_EQ(a, 0);  // a failed read leaves the default
}

TEST(ConfigReader, MissingRequiredKeyAndNonFiniteNumbers) {
  auto r = ConfigReader::from_string("x: .nan\n", "t.yaml");
  double x = 0, y = 0;
  EXPECT_EQ(error_of([&] { r.require("y", y); }), "t.yaml: key 'y' is missing: expected a number");
  EXPECT_EQ(error_of([&] { r.read("x", x); }), "t.yaml:1: key 'x': expected a finite number, got '.nan'");
}

TEST(ConfigReader, BrokenYamlAndMissingFileAreErrors) {
  EXPECT_NE(error_of([] { ConfigReader::from_string("a: [1, 2\n", "bad.yaml"); }).find("bad.yaml: not valid YAML"),
            std::string::npos);
  EXPECT_EQ(error_of([] { ConfigReader::from_string("- 1\n- 2\n", "list.yaml"); }),
            "list.yaml: expected a mapping of keys to values at the top level");
  EXPECT_EQ(error_of([] { ConfigReader::from_file("/nonexistent.yaml"); }), "/nonexistent.yaml: cannot open the file");
}

TEST(ConfigReader, NegativeNumberForUnsignedIsRejected) {
  auto r = ConfigReader::from_string("n: -3\n", "t.yaml");
  unsigned n = 5;
  EXPECT_FALSE(error_of([&] { r.read("n", n); }).empty());
  EXPECT_EQ(n, 5u);
}

TEST(ConfigReader, RelativePathsResolveAgainstTheConfigFile) {
  auto r = ConfigReader::from_string("", "/etc/tandem/usv.yaml");
  EXPECT_EQ(r.resolve_path("vessel/otter.yaml"), "/etc/tandem/vessel/otter.yaml");
  EXPECT_EQ(r.resolve_path("/abs/otter.yaml"), "/abs/otter.yaml");
}

}  // namespace
}  // namespace tandem::core

namespace tandem::core {
namespace {

TEST(ConfigReader, ListsOfMappingsAreReadAndCheckedForUnknownKeys) {
  auto r =
      ConfigReader::from_string("items:\n  - {kind: block, size: [1, 2]}\n  - {kind: pier, hieght: 3}\n", "s.yaml");
  auto items = r.list("items");
  ASSERT_EQ(items.size(), 2u);
  std::string kind;
  std::vector<double> size;
  double height = 0;
  items[0].read("kind", kind);
  items[0].read("size", size);
  items[1].read("kind", kind);
  items[1].read("height", height);
  EXPECT_EQ(kind, "pier");
  EXPECT_EQ(size, (std::vector<double>{1, 2}));
  EXPECT_EQ(error_of([&] { r.finish(); }),
            "s.yaml:3: unknown key 'items[1].hieght' (misspelt, or not a setting of this component)");
  double bad = 0;
  auto r2 = ConfigReader::from_string("items:\n  - {h: x}\n", "s.yaml");
  auto items2 = r2.list("items");
  EXPECT_EQ(error_of([&] { items2[0].read("h", bad); }), "s.yaml:2: key 'items[0].h': expected a number, got 'x'");
  auto r3 = ConfigReader::from_string("items: 3\n", "s.yaml");
  EXPECT_EQ(error_of([&] { r3.list("items"); }), "s.yaml:1: key 'items': expected a list of mappings, got '3'");
}

}  // namespace
}  // namespace tandem::core
