// Registry: duplicates, required and unknown parameters, lookups, rollback.
#include "aerondt/plugin/registry.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace aerondt::plugin {
namespace {

class FixedSensor final : public NdtSensor {
 public:
  explicit FixedSensor(double t) : t_(t) {}
  void reset() override {}
  NdtMeasurement process(const RawNdtReading&) override {
    NdtMeasurement m;
    m.valid = true;
    m.thickness_mm = t_;
    return m;
  }

 private:
  double t_;
};

void addFixed(Registry& r, const std::string& name) {
  ParamDecl req = ParamDecl::real("thickness_mm", 0.0, "mm", "wall to report", 0.0, 100.0);
  req.required = true;
  r.add<NdtSensor>(
      name, "returns a fixed thickness", {req, ParamDecl::text("mode", "a", "", {"a", "b"})},
      [](const ParamSet& p) { return std::make_unique<FixedSensor>(p.real("thickness_mm")); });
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Registry, CreatesWithCompletedParameters) {
  Registry r;
  addFixed(r, "Fixed");
  ParamSet p;
  p.set("thickness_mm", 6.5);
  auto s = r.create<NdtSensor>("Fixed", p);
  ASSERT_NE(s, nullptr);
  EXPECT_DOUBLE_EQ(s->process({}).thickness_mm, 6.5);
  const ComponentInfo* info = r.find(Kind::NdtSensor, "Fixed");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->params.size(), 2u);
  EXPECT_EQ(r.find(Kind::Platform, "Fixed"), nullptr);  // same name, other kind
  EXPECT_EQ(r.names(Kind::NdtSensor), std::vector<std::string>{"Fixed"});
}

TEST(Registry, DuplicateComponentNamesThePluginThatHasIt) {
  Registry r;
  r.setOrigin("first", "libfirst.so");
  addFixed(r, "Fixed");
  r.setOrigin("second", "libsecond.so");
  const std::string e = errorOf([&] { addFixed(r, "Fixed"); });
  EXPECT_NE(e.find("duplicate NdtSensor component 'Fixed'"), std::string::npos) << e;
  EXPECT_NE(e.find("'first'"), std::string::npos) << e;
  EXPECT_EQ(r.find<NdtSensor>("Fixed")->library, "libfirst.so");
}

TEST(Registry, RequiredParameterMissingIsAnError) {
  Registry r;
  addFixed(r, "Fixed");
  const std::string e = errorOf([&] { (void)r.create<NdtSensor>("Fixed", {}); });
  EXPECT_NE(e.find("needs parameter 'thickness_mm'"), std::string::npos) << e;
  EXPECT_NE(e.find("NdtSensor 'Fixed'"), std::string::npos) << e;
}

TEST(Registry, UnknownParameterIsAnError) {
  Registry r;
  addFixed(r, "Fixed");
  ParamSet p;
  p.set("thickness_mm", 1.0);
  p.set("thicknes_mm", 1.0);
  const std::string e = errorOf([&] { (void)r.create<NdtSensor>("Fixed", p); });
  EXPECT_NE(e.find("has no parameter 'thicknes_mm'"), std::string::npos) << e;
}

TEST(Registry, UnknownComponentListsTheAvailableOnes) {
  Registry r;
  EXPECT_NE(errorOf([&] { (void)r.create<NdtSensor>("X", {}); }).find("none loaded"),
            std::string::npos);
  addFixed(r, "Alpha");
  addFixed(r, "Beta");
  const std::string e = errorOf([&] { (void)r.create<NdtSensor>("Gamma", {}); });
  EXPECT_NE(e.find("no NdtSensor named 'Gamma'"), std::string::npos) << e;
  EXPECT_NE(e.find("Alpha Beta"), std::string::npos) << e;
}

TEST(Registry, RemovePluginRemovesOnlyItsComponents) {
  Registry r;
  r.setOrigin("keep", "a.so");
  addFixed(r, "Kept");
  r.setOrigin("drop", "b.so");
  addFixed(r, "Dropped");
  r.removePlugin("drop");
  EXPECT_NE(r.find<NdtSensor>("Kept"), nullptr);
  EXPECT_EQ(r.find<NdtSensor>("Dropped"), nullptr);
  EXPECT_EQ(r.components().size(), 1u);
}

}  // namespace
}  // namespace aerondt::plugin
