// Options by name: parsing over defaults, range checks, unknown names, the registry.
#include <gtest/gtest.h>

#include "solvers/method.hpp"
#include "solvers/options.hpp"

namespace rrb {
namespace {

struct DemoOptions {
  double r = 0.23;
  double k = 0.9;
  int max_iterations = 100;
  bool flag = false;
  std::string rule = "consecutive";

  static void declare(OptionBinder<DemoOptions>& b) {
    b.real("r", &DemoOptions::r, "band half-width", Range::open(0.0, 1.0));
    b.real("k", &DemoOptions::k, "reduction factor", Range::open(0.0, 1.0));
    b.integer("max_iterations", &DemoOptions::max_iterations, "loop bound", 1, 100000);
    b.boolean("flag", &DemoOptions::flag, "a switch");
    b.choice("rule", &DemoOptions::rule, "pair rule", {"consecutive", "extremes"});
  }
  static std::string validate(const DemoOptions& o) { return o.r + o.k > 1.8 ? "r + k <= 1.8" : ""; }
};

OptionBinder<DemoOptions> binder() {
  OptionBinder<DemoOptions> b;
  DemoOptions::declare(b);
  return b;
}

std::string error_of(const OptionText& t) {
  try {
    binder().parse(t);
  } catch (const OptionError& e) {
    return e.what();
  }
  return "";
}

TEST(Options, ParseOverDefaultsAndRecordAll) {
  const auto o = binder().parse({{"r", "0.3"}, {"max_iterations", "12"}, {"flag", "true"}, {"rule", "extremes"}});
  EXPECT_EQ(o.r, 0.3);
  EXPECT_EQ(o.k, 0.9);  // default kept
  EXPECT_EQ(o.max_iterations, 12);
  EXPECT_TRUE(o.flag);
  EXPECT_EQ(o.rule, "extremes");
  const auto j = binder().to_json(o);
  EXPECT_EQ(j.size(), 5u);  // every option, defaults included
  EXPECT_EQ(j["k"], 0.9);
  const auto docs = binder().docs();
  ASSERT_EQ(docs.size(), 5u);
  EXPECT_EQ(docs[0].name, "r");
  EXPECT_EQ(docs[0].default_value, "0.23");
}

TEST(Options, BadValuesAreNamed) {
  EXPECT_NE(error_of({{"k", "1"}}).find("option k: expected a number in (0, 1), found 1"), std::string::npos)
      << error_of({{"k", "1"}});
  EXPECT_NE(error_of({{"r", "0"}}), "");
  EXPECT_NE(error_of({{"r", "0.5x"}}).find("found 0.5x"), std::string::npos);
  EXPECT_NE(error_of({{"r", ""}}).find("found nothing"), std::string::npos);
  EXPECT_NE(error_of({{"r", "nan"}}), "");
  EXPECT_NE(error_of({{"max_iterations", "2.5"}}), "");
  EXPECT_NE(error_of({{"max_iterations", "0"}}), "");
  EXPECT_NE(error_of({{"flag", "yes"}}), "");
  EXPECT_NE(error_of({{"rule", "random"}}).find("consecutive | extremes"), std::string::npos);
  const std::string unknown = error_of({{"kk", "0.5"}});
  EXPECT_NE(unknown.find("option kk"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("r, k, max_iterations, flag, rule"), std::string::npos) << unknown;
  EXPECT_NE(error_of({{"r", "0.95"}, {"k", "0.95"}}).find("r + k <= 1.8"), std::string::npos);
  EXPECT_EQ(error_of({{"r", "0.5"}, {"k", "0.95"}}), "");
}

// An enum-like option: parsed once by its name table, recorded by name.
enum class Shape { line, circle, spline };
struct EnumOptions {
  Shape shape = Shape::circle;
  static void declare(OptionBinder<EnumOptions>& b) {
    b.choice("shape", &EnumOptions::shape, "path shape",
             ChoiceTable<Shape>{{"line", Shape::line}, {"circle", Shape::circle}, {"spline", Shape::spline}});
  }
};

TEST(Options, EnumChoiceParsesByNameAndRecordsTheName) {
  OptionBinder<EnumOptions> b;
  EnumOptions::declare(b);
  EXPECT_EQ(b.parse({}).shape, Shape::circle);
  EXPECT_EQ(b.to_json(b.parse({})), nlohmann::json({{"shape", "circle"}}));
  const EnumOptions o = b.parse({{"shape", "spline"}});
  EXPECT_EQ(o.shape, Shape::spline);
  EXPECT_EQ(b.to_json(o)["shape"], "spline");
  ASSERT_EQ(b.docs().size(), 1u);
  EXPECT_EQ(b.docs()[0].default_value, "\"circle\"");
  EXPECT_EQ(b.docs()[0].accepted, "line | circle | spline");
  try {
    b.parse({{"shape", "arc"}});
    ADD_FAILURE() << "an unknown name must throw";
  } catch (const OptionError& e) {
    EXPECT_EQ(std::string(e.what()), "option shape: expected one of line | circle | spline, found arc");
  }
}

TEST(Options, SplitMethodSpec) {
  const auto [name, opts] = split_method_spec("tma:r=0.3,k=0.95");
  EXPECT_EQ(name, "tma");
  ASSERT_EQ(opts.size(), 2u);
  EXPECT_EQ(opts.at("r"), "0.3");
  EXPECT_EQ(opts.at("k"), "0.95");
  EXPECT_TRUE(split_method_spec("hs-pinv").second.empty());
  EXPECT_THROW(split_method_spec("tma:r"), OptionError);
  EXPECT_THROW(split_method_spec("tma:r=1,r=2"), OptionError);
  EXPECT_THROW(split_method_spec("tma:=3"), OptionError);
}

TEST(Registry, MethodsByNameWithDocumentedDefaults) {
  const auto& reg = method_registry();
  ASSERT_TRUE(reg.contains("hs-pinv"));
  EXPECT_THROW(reg.make("no-such-method", {}), UnknownMethodError);
  EXPECT_THROW(reg.make("hs-pinv", {{"bogus", "1"}}), OptionError);
  EXPECT_THROW(reg.make("hs-pinv", {{"min_rcond", "2"}}), OptionError);
  const MadeMethod m = reg.make("hs-pinv", {{"min_rcond", "1e-7"}});
  ASSERT_NE(m.method, nullptr);
  EXPECT_EQ(m.options["min_rcond"], 1e-7);
  for (const auto& info : reg.list()) {
    EXPECT_FALSE(info.summary.empty()) << info.name;
    for (const auto& o : info.options) {
      EXPECT_FALSE(o.doc.empty()) << info.name << ":" << o.name;
      EXPECT_FALSE(o.default_value.empty()) << info.name << ":" << o.name;
    }
  }
}

}  // namespace
}  // namespace rrb
