// The authored MJCF against ENV-SPECS.md Part A: sizes, masses per body (the spec's check values),
// dimensions and timing of each env, and that model_xml() is exactly what was loaded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "mujoco_test_helpers.hpp"

namespace rlrepro {
namespace {

struct ModelFacts {
  const char* env;
  int nq, nv, nu, nbody, obs_dim, frame_skip;
  double dt;
  std::vector<std::pair<const char*, const char*>> masses;  // ENV-SPECS check values, per named body
  const char* total_mass;  // HalfCheetah: exactly 14 by settotalmass, so printed with many decimals
};

// ENV-SPECS prints each check value rounded to some number of decimals: the value must round to
// it, i.e. lie within half a unit of its last printed digit.
void expect_mass(double actual, const char* printed) {
  const std::string s(printed);
  const auto dot = s.find('.');
  const int decimals = dot == std::string::npos ? 0 : int(s.size() - dot - 1);
  EXPECT_NEAR(actual, std::stod(s), 0.5 * std::pow(10.0, -decimals) + 1e-12) << printed;
}

const std::vector<ModelFacts>& facts() {
  static const std::vector<ModelFacts> f = {
      {"Hopper-v4", 6, 6, 3, 5, 11, 4, 0.008,
       {{"torso", "3.66519"}, {"thigh", "4.05789"}, {"leg", "2.78136"}, {"foot", "5.31557"}}, "15.82001"},
      {"Walker2d-v4", 9, 9, 6, 8, 17, 4, 0.008,
       {{"torso", "3.66519"}, {"thigh", "4.05789"}, {"leg", "2.78136"}, {"foot", "3.16673"},
        {"thigh_left", "4.05789"}, {"leg_left", "2.78136"}, {"foot_left", "3.16673"}}, "23.67714"},
      {"HalfCheetah-v4", 9, 9, 6, 8, 17, 5, 0.05,
       {{"torso", "6.25021"}, {"bthigh", "1.54351"}, {"bshin", "1.58745"}, {"bfoot", "1.09540"},
        {"fthigh", "1.43808"}, {"fshin", "1.20084"}, {"ffoot", "0.88452"}}, "14.0000000000"},
      {"Ant-v4", 15, 14, 8, 14, 27, 5, 0.05,
       {{"torso", "0.327249"}, {"front_left_leg", "0.0391578"}, {"aux_1", "0.0391578"}, {"front_right_leg", "0.0391578"},
        {"aux_2", "0.0391578"}, {"back_leg", "0.0391578"}, {"aux_3", "0.0391578"}, {"right_back_leg", "0.0391578"},
        {"aux_4", "0.0391578"}}, "0.910880"},
      {"Swimmer-v4", 5, 5, 2, 4, 8, 4, 0.04, {{"torso", "35.6047"}, {"mid", "35.6047"}, {"back", "35.6047"}}, "106.814"},
      {"Humanoid-v4", 24, 23, 17, 14, 376, 5, 0.015,
       {{"torso", "8.90746"}, {"lwaist", "2.26195"}, {"pelvis", "6.61619"}, {"right_thigh", "4.75175"},
        {"left_thigh", "4.75175"}, {"right_shin", "2.75570"}, {"left_shin", "2.75570"}, {"right_foot", "1.76715"},
        {"left_foot", "1.76715"}, {"right_upper_arm", "1.66108"}, {"left_upper_arm", "1.66108"},
        {"right_lower_arm", "1.22954"}, {"left_lower_arm", "1.22954"}}, "42.11603"},
      {"InvertedPendulum-v4", 2, 2, 1, 3, 4, 2, 0.04, {{"cart", "10.4720"}, {"pole", "5.01859"}}, "15.4906"},
      {"InvertedDoublePendulum-v4", 3, 3, 1, 4, 11, 5, 0.05,
       {{"cart", "10.4720"}, {"pole", "4.19874"}, {"pole2", "4.19874"}}, "18.8695"},
  };
  return f;
}

TEST(MujocoModel, SizesMassesAndDimensionsMatchTheSpec) {
  for (const auto& f : facts()) {
    SCOPED_TRACE(f.env);
    auto env = test::make_mujoco(f.env);
    const mjModel* m = env->model();
    EXPECT_EQ(m->nq, f.nq);
    EXPECT_EQ(m->nv, f.nv);
    EXPECT_EQ(m->nu, f.nu);
    EXPECT_EQ(m->nbody, f.nbody);
    EXPECT_EQ(env->observation_space().flat_dim(), f.obs_dim);
    EXPECT_EQ(env->action_space().flat_dim(), f.nu);
    EXPECT_EQ(env->frame_skip(), f.frame_skip);
    EXPECT_NEAR(env->dt(), f.dt, 1e-15);
    EXPECT_EQ(env->max_episode_steps(), 1000);
    for (const auto& [body, mass] : f.masses) {
      const int id = mj_name2id(m, mjOBJ_BODY, body);
      ASSERT_GE(id, 0) << body;
      SCOPED_TRACE(body);
      expect_mass(m->body_mass[id], mass);
    }
    double total = 0;
    for (int b = 0; b < m->nbody; ++b) total += m->body_mass[b];
    expect_mass(total, f.total_mass);
    EXPECT_EQ(m->body_mass[0], 0.0);  // world geoms add no mass
    const Vec& obs = env->reset(1);
    EXPECT_EQ(obs.size(), f.obs_dim);
  }
}

TEST(MujocoModel, AntFeetAndSpecialSizes) {
  auto ant = test::make_mujoco("Ant-v4");
  // The four unnamed foot bodies: bodies 4, 7, 10, 13 (world, torso, then upper/aux/foot per leg).
  for (int b : {4, 7, 10, 13}) expect_mass(ant->model()->body_mass[b], "0.0675922");
  // Actuator order hip_4, ankle_4, hip_1, ... (ENV-SPECS A4).
  const char* joints[] = {"hip_4", "ankle_4", "hip_1", "ankle_1", "hip_2", "ankle_2", "hip_3", "ankle_3"};
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(ant->model()->actuator_trnid[2 * i], mj_name2id(ant->model(), mjOBJ_JOINT, joints[i])) << i;
  auto idp = test::make_mujoco("InvertedDoublePendulum-v4");
  EXPECT_EQ(idp->model()->nsite, 1);
  EXPECT_EQ(test::make_mujoco("Ant-v4", EnvOptions({{"use_contact_forces", 1.0}}))->observation_space().flat_dim(), 111);
}

TEST(MujocoModel, ActionBoundsAreTheCtrlRanges) {
  auto h = test::make_mujoco("Humanoid-v4");
  for (int i = 0; i < 17; ++i) {
    EXPECT_EQ(h->action_space().low[i], -0.4);
    EXPECT_EQ(h->action_space().high[i], 0.4);
  }
  auto ip = test::make_mujoco("InvertedPendulum-v4");
  EXPECT_EQ(ip->action_space().low[0], -3.0);
  EXPECT_EQ(ip->action_space().high[0], 3.0);
}

TEST(MujocoModel, ExcludeCurrentPositionsPutsThemBack) {
  const std::map<std::string, int> extra = {{"Hopper-v4", 1}, {"Walker2d-v4", 1}, {"HalfCheetah-v4", 1},
                                            {"Ant-v4", 2},    {"Swimmer-v4", 2},  {"Humanoid-v4", 2}};
  for (const auto& [name, k] : extra) {
    auto excl = test::make_mujoco(name, test::no_noise());
    EnvOptions o = test::no_noise();
    o.set("exclude_current_positions_from_observation", 0);
    auto incl = test::make_mujoco(name, o);
    EXPECT_EQ(incl->observation_space().flat_dim(), excl->observation_space().flat_dim() + k) << name;
    const Vec a = incl->reset(3), b = excl->reset(3);
    for (int i = 0; i < k; ++i) EXPECT_EQ(a[i], incl->model()->qpos0[i]) << name;
    EXPECT_EQ(a.tail(b.size()), b) << name;
  }
}

TEST(MujocoModel, ModelXmlIsExactlyWhatWasLoaded) {
  // Loading model_xml() from a file must give the same compiled model (sizes and masses), and the
  // env must not depend on the working directory.
  const auto old_cwd = std::filesystem::current_path();
  const auto tmp = std::filesystem::temp_directory_path() / "rlrepro_mujoco_xml_test";
  std::filesystem::create_directories(tmp);
  std::filesystem::current_path(tmp);
  for (const char* name : test::kAllMujocoEnvs) {
    SCOPED_TRACE(name);
    auto env = test::make_mujoco(name);
    const std::string xml = env->model_xml();
    ASSERT_NE(xml.find("<mujoco"), std::string::npos);
    const auto path = tmp / "model.xml";
    { std::ofstream(path) << xml; }
    char err[1000] = "";
    mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    ASSERT_NE(m, nullptr) << err;
    EXPECT_EQ(m->nbuffer, env->model()->nbuffer);
    EXPECT_EQ(m->ngeom, env->model()->ngeom);
    for (int b = 0; b < m->nbody; ++b) EXPECT_EQ(m->body_mass[b], env->model()->body_mass[b]);
    mj_deleteModel(m);
  }
  std::filesystem::current_path(old_cwd);
  std::filesystem::remove_all(tmp);
}

}  // namespace
}  // namespace rlrepro
