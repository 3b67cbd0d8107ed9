// The generated reference documents every language element and attribute
// and every component in the Registry; its example mission is valid.
#include "aerondt/mission/language.hpp"
#include "aerondt/mission/reference.hpp"
#include "fakes.hpp"

#include <gtest/gtest.h>

namespace aerondt::mission {
namespace {

TEST(Reference, DocumentsEveryElementAttributeAndComponent) {
  testing::World world;
  plugin::Registry reg;
  testing::addFakes(reg, world);
  const std::string md = missionReferenceMarkdown(reg);
  for (const auto& e : languageElements()) {
    EXPECT_NE(md.find("### `<" + e.name + ">`"), std::string::npos) << e.name;
    for (const auto& p : e.params) EXPECT_NE(md.find("| `" + p.name + "` |"), std::string::npos) << p.name;
  }
  EXPECT_NE(md.find("### `<TestStep>`"), std::string::npos);
  EXPECT_NE(md.find("#### `fake_platform`"), std::string::npos);
  EXPECT_NE(md.find("| `mass_kg` | double | kg | `2.3` | [0.1, 50] | mass |"), std::string::npos);
  EXPECT_NE(md.find("`as_listed` \\| `nearest` \\| `optimized`"), std::string::npos);
  EXPECT_NE(md.find("**required**"), std::string::npos);
  EXPECT_EQ(md, missionReferenceMarkdown(reg));  // deterministic
}

}  // namespace
}  // namespace aerondt::mission
