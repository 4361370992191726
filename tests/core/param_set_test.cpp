#include "core/param_set.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace rlrepro {
namespace {

struct Hyper {
  double lr = 3e-4;
  int64_t steps = 1000;
  int batch = 256;
  bool auto_alpha = true;
  std::string variant = "v2";
  std::vector<int> hidden{256, 256};
};

ParamSet bind(Hyper& h) {
  ParamSet p("sac");
  p.add("lr", &h.lr, "learning rate");
  p.add("steps", &h.steps, "env steps");
  p.add("batch", &h.batch, "batch size");
  p.add("auto_alpha", &h.auto_alpha, "tune the temperature");
  p.add("variant", &h.variant, "v1 or v2");
  p.add("hidden", &h.hidden, "hidden sizes");
  return p;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ParamSet, CommandLineAssignmentsParseByType) {
  Hyper h;
  ParamSet p = bind(h);
  p.set_assignment("lr=1e-3");
  p.set_assignment("steps=1e6");
  p.set_assignment("batch=100");
  p.set_assignment("auto_alpha=false");
  p.set_assignment("variant=v1");
  p.set_assignment("hidden=64,64,32");
  EXPECT_DOUBLE_EQ(h.lr, 1e-3);
  EXPECT_EQ(h.steps, 1000000);
  EXPECT_EQ(h.batch, 100);
  EXPECT_FALSE(h.auto_alpha);
  EXPECT_EQ(h.variant, "v1");
  EXPECT_EQ(h.hidden, (std::vector<int>{64, 64, 32}));
}

TEST(ParamSet, UnknownKeyNamesItAndSuggests) {
  Hyper h;
  ParamSet p = bind(h);
  const std::string msg = error_of([&] { p.set_assignment("lrr=0.1"); });
  EXPECT_NE(msg.find("unknown parameter 'lrr'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'lr'"), std::string::npos) << msg;
}

TEST(ParamSet, WrongTypeNamesKeyAndValue) {
  Hyper h;
  ParamSet p = bind(h);
  EXPECT_NE(error_of([&] { p.set("batch", "big"); }).find("'batch' must be an integer, got 'big'"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set("batch", "2.5"); }).find("'batch'"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set("auto_alpha", "yes"); }).find("true or false"), std::string::npos);
  EXPECT_NE(error_of([&] { p.set("hidden", "64,x"); }).find("'hidden'"), std::string::npos);
  EXPECT_EQ(h.batch, 256);  // a rejected value leaves the default in place
}

TEST(ParamSet, TomlAppliesAndReportsLineOfBadKey) {
  Hyper h;
  ParamSet p = bind(h);
  p.apply_toml_text("lr = 0.01\nhidden = [32, 32]\nauto_alpha = false\nsteps = 5000\n", "a.toml");
  EXPECT_DOUBLE_EQ(h.lr, 0.01);
  EXPECT_EQ(h.hidden, (std::vector<int>{32, 32}));
  EXPECT_FALSE(h.auto_alpha);
  EXPECT_EQ(h.steps, 5000);
  const std::string unknown = error_of([&] { p.apply_toml_text("lr = 0.01\n\ntau = 0.5\n", "b.toml"); });
  EXPECT_NE(unknown.find("b.toml:3"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("'tau'"), std::string::npos) << unknown;
  const std::string typed = error_of([&] { p.apply_toml_text("batch = \"many\"\n", "c.toml"); });
  EXPECT_NE(typed.find("c.toml:1"), std::string::npos) << typed;
  EXPECT_NE(typed.find("'batch' must be an integer"), std::string::npos) << typed;
  const std::string syntax = error_of([&] { p.apply_toml_text("lr = = 3\n", "d.toml"); });
  EXPECT_NE(syntax.find("d.toml:1"), std::string::npos) << syntax;
}

TEST(ParamSet, JsonRoundTrip) {
  Hyper a;
  ParamSet pa = bind(a);
  pa.set_assignment("lr=0.125");
  pa.set_assignment("hidden=8,4");
  pa.set_assignment("variant=v1");
  Hyper b;
  ParamSet pb = bind(b);
  pb.apply_json(pa.to_json(), "config.json");
  EXPECT_EQ(pb.to_json(), pa.to_json());
  EXPECT_DOUBLE_EQ(b.lr, 0.125);
  EXPECT_EQ(b.hidden, (std::vector<int>{8, 4}));
}

enum class Mode { Fast, Careful };

// A choice is parsed once into its enum and written back by name, so TOML, --set and config.json
// (and therefore run hashes) see the same strings a plain string parameter would show.
TEST(ParamSet, AChoiceParsesIntoItsEnumAndIsWrittenByName) {
  Mode mode = Mode::Fast;
  ParamSet p("algo");
  p.add_choice("mode", &mode, {{Mode::Fast, "fast"}, {Mode::Careful, "careful"}}, "how to go");
  EXPECT_EQ(p.to_json(), nlohmann::json({{"mode", "fast"}}));
  p.set_assignment("mode=careful");
  EXPECT_EQ(mode, Mode::Careful);
  EXPECT_EQ(p.to_json()["mode"], "careful");
  p.apply_toml_text("mode = \"fast\"\n", "t.toml");
  EXPECT_EQ(mode, Mode::Fast);
  p.apply_json({{"mode", "careful"}}, "config.json");
  EXPECT_EQ(mode, Mode::Careful);
  const std::string bad = error_of([&] { p.set("mode", "reckless"); });
  EXPECT_NE(bad.find("parameter 'mode' must be one of fast, careful, got 'reckless'"), std::string::npos) << bad;
  EXPECT_EQ(mode, Mode::Careful);
  const std::string typed = error_of([&] { p.apply_toml_text("mode = 3\n", "t.toml"); });
  EXPECT_NE(typed.find("t.toml:1"), std::string::npos) << typed;
  EXPECT_NE(typed.find("must be one of fast, careful"), std::string::npos) << typed;
  // Moving the set keeps the binding (the choice's storage does not move with it).
  ParamSet moved = std::move(p);
  moved.set("mode", "fast");
  EXPECT_EQ(mode, Mode::Fast);
}

// A key added later is absent from to_json (and so from a run's hash) while it holds its neutral
// value, present otherwise, and a document without it leaves the neutral value in place.
TEST(ParamSet, AKeyAddedLaterIsWrittenOnlyAwayFromItsNeutralValue) {
  Hyper h;
  bool sample_eval = false;
  ParamSet p = bind(h);
  const nlohmann::json before = p.to_json();  // the identity of a run made before the key existed
  p.add_later("sample_eval", &sample_eval, "evaluate by sampling", false);
  EXPECT_EQ(p.to_json(), before);
  EXPECT_TRUE(p.has("sample_eval"));
  p.set_assignment("sample_eval=true");
  EXPECT_EQ(p.to_json().at("sample_eval"), true);
  EXPECT_EQ(p.to_json().size(), before.size() + 1);
  p.set_assignment("sample_eval=false");
  EXPECT_EQ(p.to_json(), before);
  // An old run's config.json does not name the key: a set rebuilt from it takes the neutral value,
  // even where the default has since moved away from it.
  Hyper h2;
  bool sample_eval2 = true;  // a later default
  ParamSet q = bind(h2);
  q.add_later("sample_eval", &sample_eval2, "evaluate by sampling", false);
  EXPECT_EQ(q.to_json().at("sample_eval"), true);
  q.apply_json(before, "config.json");
  EXPECT_FALSE(sample_eval2);
  EXPECT_EQ(q.to_json(), before);
}

}  // namespace
}  // namespace rlrepro
