// The command line as CI scripts use it: exit codes, JSON shapes, compiler-style errors.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

struct Output {
  int exit_code;
  std::string out;  // stdout (stderr is merged when asked)
};

Output RunCli(const std::string& args, bool merge_stderr = false) {
  const std::string cmd = std::string(RA_CLI) + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = popen(cmd.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string Specs() { return std::string(RA_SOURCE_DIR) + "/reward/specs/"; }

std::filesystem::path TempDir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("ra_cli_test_" + name + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Cli, SimulatePrintsTheDocumentedJson) {
  const Output o = RunCli("simulate --seed 1 --policy pure-pursuit --json");
  ASSERT_EQ(o.exit_code, 0);
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["steps"], 1000);
  EXPECT_EQ(j["off_track"], false);
  for (const char* key : {"mean_abs_d", "mean_abs_psi", "env"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["env"]["speed"], 10.0);
}

TEST(Cli, SimulateWithARewardReportsItsReturn) {
  const Output o = RunCli("simulate --seed 2 --policy pure-pursuit --max-steps 50 --reward " + Specs() + "paper_r4.rwd --json");
  ASSERT_EQ(o.exit_code, 0);
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["reward"], "paper_r4");
  EXPECT_DOUBLE_EQ(j["return"].get<double>(), 50.0);  // R4 pays 1 per in-lane step
}

TEST(Cli, UsageAndConfigErrorsExitTwoAndNameTheField) {
  EXPECT_EQ(RunCli("simulate").exit_code, 2);  // --seed is required
  EXPECT_EQ(RunCli("simulate --seed 1 --policy teleport").exit_code, 2);
  const Output speed = RunCli("simulate --seed 1 --speed -3", true);
  EXPECT_EQ(speed.exit_code, 2);
  EXPECT_NE(speed.out.find("env.speed"), std::string::npos) << speed.out;
  const auto dir = TempDir("env");
  std::ofstream(dir / "env.json") << R"({"speed": 10, "lane_widht": 2})";
  const Output unknown = RunCli("simulate --seed 1 --env " + (dir / "env.json").string(), true);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.out.find("env.lane_widht"), std::string::npos) << unknown.out;
  std::ofstream(dir / "steps.json") << R"({"max_steps": 0})";
  EXPECT_EQ(RunCli("simulate --seed 1 --env " + (dir / "steps.json").string()).exit_code, 2);
  EXPECT_EQ(RunCli("--help").exit_code, 0);
  EXPECT_EQ(RunCli("rank --help").exit_code, 0);
}

TEST(Cli, CheckPrintsOkOrCompilerStyleErrors) {
  const Output ok = RunCli("check " + Specs() + "paper_r1.rwd " + Specs() + "paper_r5.rwd");
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_NE(ok.out.find("paper_r1.rwd: ok"), std::string::npos) << ok.out;
  const auto dir = TempDir("check");
  const std::string bad = (dir / "bad.rwd").string();
  std::ofstream(bad) << "# comment\nlet a = 1;\nphi + a\n";
  const Output err = RunCli("check " + bad, true);
  EXPECT_EQ(err.exit_code, 1);
  EXPECT_NE(err.out.find(bad + ":3:1: error:"), std::string::npos) << err.out;
}

// Issue 25's "done when": both candidates carry the learnability axis, and the report a
// predicted learner order over exactly the ranked names.
TEST(Cli, RankLearnabilityAddsSecondAxis) {
  const Output o = RunCli("rank " + Specs() + "paper_r1.rwd " + Specs() +
                          "paper_r4.rwd --tracks 4 --iterations 50 --learnability --json");
  ASSERT_EQ(o.exit_code, 0);
  const auto j = nlohmann::json::parse(o.out);
  ASSERT_EQ(j["ranking"].size(), 2u);
  std::vector<std::string> names;
  for (const auto& row : j["ranking"]) {
    ASSERT_TRUE(row.contains("learnability")) << row["name"];
    const auto& l = row["learnability"];
    for (const char* key : {"effective_horizon", "effective_horizon_ci95", "greedy_fraction", "action_gap"}) {
      EXPECT_TRUE(l.contains(key)) << key;
    }
    EXPECT_EQ(l["greedy_fraction"].size(), 3u);  // k = 1, 2, 4
    EXPECT_EQ(l["tracks"], 4);
    names.push_back(row["name"]);
  }
  ASSERT_TRUE(j.contains("predicted_learner_order"));
  std::vector<std::string> predicted = j["predicted_learner_order"];
  std::sort(predicted.begin(), predicted.end());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(predicted, names);

  const Output text = RunCli("rank " + Specs() + "paper_r1.rwd --tracks 1 --iterations 20 --max-steps 40 --learnability");
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("planner: what a perfect-model search reaches"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("learnability: can a learner pick this reward up?"), std::string::npos) << text.out;
  EXPECT_EQ(RunCli("rank " + Specs() + "paper_r1.rwd --tracks 1 --learnability --learnability-rollouts 1").exit_code, 2);
}

TEST(Cli, RankPrintsRankedRowsReferencesAndWritesPictures) {
  const auto dir = TempDir("rank");
  const Output o = RunCli("rank " + Specs() + "paper_r1.rwd " + Specs() + "paper_r4.rwd " + Specs() +
                       "paper_r5.rwd --tracks 2 --iterations 20 --max-steps 60 --json --svg " +
                       (dir / "svg").string() + " --trace " + (dir / "t.csv").string() +
                       " --tree-at 5 " + (dir / "tree.json").string());
  ASSERT_EQ(o.exit_code, 0);
  const auto j = nlohmann::json::parse(o.out);
  ASSERT_EQ(j["ranking"].size(), 3u);
  ASSERT_EQ(j["references"].size(), 2u);
  for (const char* key : {"name", "rank", "mean_steps", "ci95", "median_steps", "success_rate",
                          "mean_abs_d", "mean_abs_psi", "mean_return", "episodes", "sim_steps",
                          "wall_s", "separated_from_next"}) {
    EXPECT_TRUE(j["ranking"][0].contains(key)) << key;
  }
  EXPECT_EQ(j["ranking"][0]["rank"], 1);
  EXPECT_TRUE(j.contains("config"));
  EXPECT_TRUE(std::filesystem::exists(dir / "svg" / "ranking.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir / "svg" / "trajectories.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir / "svg" / "tree.svg"));
  const auto tree = nlohmann::json::parse(std::ifstream(dir / "tree.json"));
  EXPECT_EQ(tree["candidates"].size(), 3u);
  EXPECT_FALSE(tree["candidates"][0]["tree"]["nodes"].empty());
  std::ifstream csv(dir / "t.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "candidate,t,x,y,s,d,psi,delta,action,reward");
}

TEST(Cli, RankRejectsBadSpecsAndBudgets) {
  const auto dir = TempDir("rankbad");
  const std::string bad = (dir / "bad.rwd").string();
  std::ofstream(bad) << "off_track ? 1 :\n";
  const Output err = RunCli("rank " + bad + " --tracks 1", true);
  EXPECT_EQ(err.exit_code, 1);
  EXPECT_NE(err.out.find(bad + ":"), std::string::npos);
  EXPECT_EQ(RunCli("rank " + Specs() + "paper_r1.rwd --tracks 0").exit_code, 2);
  EXPECT_EQ(RunCli("rank " + Specs() + "paper_r1.rwd --iterations 0").exit_code, 2);
  EXPECT_EQ(RunCli("rank " + Specs() + "paper_r1.rwd --c nan").exit_code, 2);
  EXPECT_EQ(RunCli("rank " + Specs() + "paper_r1.rwd --tree-at x y.json").exit_code, 2);
}

TEST(Cli, RankWithANonFiniteRewardNamesItExitsOneAndRanksTheRest) {
  const auto dir = TempDir("ranknan");
  const std::string inf = (dir / "broken.rwd").string();
  std::ofstream(inf) << "0 - 1/0\n";
  const std::string args = "rank " + inf + " " + Specs() + "paper_r4.rwd --tracks 2 --iterations 20 --max-steps 40";
  const Output table = RunCli(args, true);
  EXPECT_EQ(table.exit_code, 1);
  EXPECT_NE(table.out.find("error: broken: reward is -inf on track seed 0 at step 1"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("paper_r4"), std::string::npos);
  const Output json = RunCli(args + " --json");
  EXPECT_EQ(json.exit_code, 1);
  const auto j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j["ranking"].size(), 1u);
  EXPECT_EQ(j["ranking"][0]["name"], "paper_r4");
  ASSERT_EQ(j["failed"].size(), 1u);
  EXPECT_EQ(j["failed"][0]["name"], "broken");
  EXPECT_EQ(j["failed"][0]["error"]["code"], "non_finite_reward");
  EXPECT_EQ(j["failed"][0]["error"]["track_seed"], 0);
}

// With H = 1 there is nothing below the root's children: each child's mean is exactly the
// reward of its transition (the tree file shows it).
TEST(Cli, RankTreeAtWithHorizonOneShowsRootChildMeansEqualToTheirRewards) {
  const auto dir = TempDir("rankdepth1");
  const Output o = RunCli("rank " + Specs() + "paper_r3.rwd --tracks 1 --max-steps 10 --depth 1 --tree-at 3 " +
                          (dir / "tree.json").string());
  ASSERT_EQ(o.exit_code, 0);
  const auto tree = nlohmann::json::parse(std::ifstream(dir / "tree.json"));
  const auto& nodes = tree["candidates"][0]["tree"]["nodes"];
  ASSERT_EQ(nodes.size(), 4u);
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    EXPECT_EQ(nodes[i]["depth"], 1);
    EXPECT_EQ(nodes[i]["mean_value"].get<double>(), nodes[i]["reward"].get<double>()) << i;
  }
}

TEST(Cli, RankLadderPrintsTheLadderObjectNextToTheUsualFields) {
  const Output o = RunCli("rank " + Specs() + "paper_r1.rwd " + Specs() + "paper_r4.rwd --ladder speed=10,30,50 "
                          "--tracks 2 --iterations 10 --max-steps 40 --json");
  ASSERT_EQ(o.exit_code, 0);
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["ranking"].size(), 2u);
  const auto& ladder = j["ladder"];
  EXPECT_EQ(ladder["axis"], "speed");
  EXPECT_EQ(ladder["levels"], (nlohmann::json{10.0, 30.0, 50.0}));
  ASSERT_EQ(ladder["candidates"].size(), 2u);
  ASSERT_EQ(ladder["order"].size(), 2u);
  for (const auto& c : ladder["candidates"]) {
    for (const char* key : {"name", "auc", "auc_ci95", "hardest_passed", "levels"}) EXPECT_TRUE(c.contains(key)) << key;
    EXPECT_EQ(c["levels"].size(), 3u);
  }
  const Output table = RunCli("rank " + Specs() + "paper_r1.rwd --ladder iterations=5,20 --tracks 1 --max-steps 20");
  ASSERT_EQ(table.exit_code, 0);
  EXPECT_NE(table.out.find("ladder over iterations"), std::string::npos);
  const Output bad = RunCli("rank " + Specs() + "paper_r1.rwd --ladder speed=30,10", true);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("ladder.levels"), std::string::npos);
  EXPECT_EQ(RunCli("rank " + Specs() + "paper_r1.rwd --rollout smart").exit_code, 2);
}

TEST(Cli, RankEndsOnATerminalHeavySimStepBudget) {
  const Output o = RunCli("rank " + Specs() + "paper_r3.rwd --tracks 1 --max-steps 5 --budget-steps 100 --json");
  ASSERT_EQ(o.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(o.out)["ranking"][0]["mean_steps"], 5.0);
  // A steps budget has no K to stop before: it plans with the fixed decision budget unless
  // adaptive is named, which is refused (docs/mcts.md, "Per-decision budgets").
  EXPECT_EQ(nlohmann::json::parse(o.out)["planning"]["decision_budget"], "fixed");
  EXPECT_EQ(RunCli("rank " + Specs() + "paper_r3.rwd --budget-steps 100 --decision-budget adaptive").exit_code, 2);
  EXPECT_EQ(RunCli("rank " + Specs() + "paper_r3.rwd --indifference 0.7").exit_code, 2);
}

// A cut-down ranking-agreement run: both DQN variants, two speeds, the documented files and
// self-consistent statistics (the orders are permutations, τ agrees with its pair counts).
// The ladder study on a tiny grid and any spec files: τ per level and on the areas with
// their bootstrap intervals, both ladders' MCTS objects and the compute figures.
TEST(Cli, LadderStudyWritesTauPerLevelWithIntervalsForTheGivenSpecs) {
  const auto dir = TempDir("ladderstudy");
  const std::string own = (dir / "centering.rwd").string();
  std::ofstream(own) << "off_track ? -10 : 1 - abs(d)\n";
  const Output o = RunCli("experiment ranking-agreement --specs " + Specs() + "paper_r1.rwd " + Specs() +
                          "paper_r4.rwd " + own + " --ladder speed=10,30 --budget-ladder iterations=5,10 " +
                          "--dqn-checkpoints 1000,2000 --dqn-steps 2000 --train-seeds 2 --tracks 3 --iterations 8 " +
                          "--max-steps 40 --bootstrap 100 --threads 2 --frame-stack 2 --out-dir " + dir.string());
  ASSERT_EQ(o.exit_code, 0) << o.out;
  std::ifstream in(dir / "results.json");
  ASSERT_TRUE(in.good());
  const auto j = nlohmann::json::parse(in);
  const auto& levels = j["speed_ladder"]["per_level"];
  ASSERT_EQ(levels.size(), 2u);
  auto sorted = [](std::vector<std::string> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  const std::vector<std::string> three = {"centering", "paper_r1", "paper_r4"};
  for (const auto& l : levels) {
    EXPECT_EQ(sorted(l["mcts_order"].get<std::vector<std::string>>()), three);
    EXPECT_EQ(sorted(l["dqn_order"].get<std::vector<std::string>>()), three);
    EXPECT_EQ(l["concordant"].get<int>() + l["discordant"].get<int>(), 3);
    const double tau = l["tau_orders"].get<double>();
    EXPECT_DOUBLE_EQ(tau, (l["concordant"].get<int>() - l["discordant"].get<int>()) / 3.0);
    EXPECT_LE(l["tau_orders_ci95"][0].get<double>(), l["tau_orders_ci95"][1].get<double>());
    EXPECT_GE(l["tau_orders_ci95"][0].get<double>(), -1.0);
    EXPECT_LE(l["tau_orders_ci95"][1].get<double>(), 1.0);
  }
  EXPECT_EQ(levels[1]["speed"], 30.0);
  EXPECT_EQ(j["config"]["dqn_frame_stack"], 2);
  EXPECT_EQ(j["config"]["dqn_variant"], "steering");  // the variant that learns the task, by default
  EXPECT_TRUE(j["speed_ladder"]["areas"].contains("tau_orders"));
  EXPECT_EQ(j["speed_ladder"]["mcts_ladder"]["axis"], "speed");
  EXPECT_EQ(j["budget_ladder"]["mcts_ladder"]["axis"], "iterations");
  EXPECT_EQ(j["budget_ladder"]["mcts_ladder"]["candidates"].size(), 3u);
  EXPECT_GT(j["compute"]["dqn_training_env_steps"].get<std::int64_t>(), 0);
  // 3 rewards × 2 seeds at 2 speeds (2000 steps) and at the 1000-step budget.
  EXPECT_EQ(j["compute"]["dqn_training_env_steps"].get<std::int64_t>(), 3 * 2 * (2000 * 2 + 1000));
  EXPECT_EQ(RunCli("experiment ranking-agreement --ladder iterations=5,10 --out-dir " + dir.string()).exit_code, 2);
  // The plots beside the results, with the DQN means per level; `experiment plot` redraws them.
  EXPECT_EQ(j["speed_ladder"]["dqn"]["candidates"].size(), 3u);
  EXPECT_EQ(j["budget_ladder"]["dqn"]["levels"].size(), 2u);
  for (const char* svg : {"ladder_random.svg", "budget.svg"}) EXPECT_TRUE(std::filesystem::exists(dir / svg)) << svg;
  std::filesystem::remove(dir / "budget.svg");
  EXPECT_EQ(RunCli("experiment plot " + (dir / "results.json").string()).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "budget.svg"));
  EXPECT_EQ(RunCli("experiment plot " + (dir / "results.md").string()).exit_code, 2);
}

// `experiment distance-regret` on the paper rewards, cut down: the files, the three
// distances with their correlations, and a usage error for a directory without specs.
TEST(Cli, ExperimentDistanceRegretWritesCorrelations) {
  const auto dir = TempDir("distance_regret");
  const Output o = RunCli("experiment distance-regret --specs-dir " + Specs() + " --out-dir " + dir.string() +
                          " --tracks 1 --iterations 6 --depth 5 --max-steps 30 --coverage-tracks 1 " +
                          "--transitions 300 --bootstrap 20 --threads 2");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  EXPECT_NE(o.out.find("| raw_starc |"), std::string::npos);
  std::ifstream in(dir / "results.json");
  ASSERT_TRUE(in.good());
  const auto j = nlohmann::json::parse(in);
  EXPECT_GE(j["names"].size(), 5u);
  ASSERT_EQ(j["distances"].size(), 3u);
  for (const auto& d : j["distances"]) {
    EXPECT_LE(d["pearson"]["lo"].get<double>(), d["pearson"]["hi"].get<double>());
    EXPECT_EQ(d["pairs"].get<std::size_t>(), j["names"].size() * (j["names"].size() - 1) / 2);
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "results.md"));
  EXPECT_EQ(RunCli("experiment distance-regret --specs-dir " + dir.string() + "/none --out-dir " + dir.string())
                .exit_code,
            2);
}

TEST(Cli, ExperimentWritesBothOrdersAndKendallTau) {
  const auto dir = TempDir("experiment");
  const Output o = RunCli("experiment ranking-agreement --specs-dir " + Specs() + " --out-dir " +
                          dir.string() + " --tracks 3 --dqn-steps 2000 --train-seeds 2 --iterations 8 " +
                          "--max-steps 60 --speeds 10,14 --threads 2");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  EXPECT_NE(o.out.find("## Speed 14 m/s (agents trained at 10 m/s)"), std::string::npos);
  std::ifstream in(dir / "results.json");
  ASSERT_TRUE(in.good());
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["speeds"].size(), 2u);
  EXPECT_EQ(j["training"].size(), 20u);  // 5 rewards x 2 seeds x 2 variants
  EXPECT_EQ(j["config"]["dqn_variants"]["steering"]["dqn"]["observe_steering"], true);
  for (const auto& sp : j["speeds"]) {
    auto sorted = [](std::vector<std::string> v) {
      std::sort(v.begin(), v.end());
      return v;
    };
    const std::vector<std::string> five = {"paper_r1", "paper_r2", "paper_r3", "paper_r4", "paper_r5"};
    EXPECT_EQ(sorted(sp["mcts"]["order"].get<std::vector<std::string>>()), five);
    ASSERT_EQ(sp["references"].size(), 2u);
    for (const char* variant : {"spec", "steering"}) {
      const auto& d = sp["dqn"][variant];
      EXPECT_EQ(sorted(d["order"].get<std::vector<std::string>>()), five) << variant;
      const auto& t = d["kendall_tau_orders"];
      EXPECT_EQ(t["concordant"].get<int>() + t["discordant"].get<int>(), 10);
      EXPECT_DOUBLE_EQ(t["tau_b"].get<double>(),
                       (t["concordant"].get<int>() - t["discordant"].get<int>()) / 10.0);
      for (const auto& row : d["rows"]) EXPECT_LE(row["mean_steps"].get<double>(), 60.0);
    }
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "results.md"));
  EXPECT_EQ(RunCli("experiment ranking-agreement --specs-dir " + Specs() + " --out-dir " +
                   dir.string() + " --dqn-variants spec,frames").exit_code, 2);
  EXPECT_EQ(RunCli("experiment ranking-agreement --specs-dir " + Specs() + " --out-dir " +
                   dir.string() + " --speeds 10,-3").exit_code, 2);
  std::filesystem::remove_all(dir);
}

// `gate`: exit 0 when the verdict passes, 1 when it fails, 2 for a bad spec or bad rules;
// --junit writes the report either way.
TEST(Cli, GateExitCodesFollowTheVerdictAndWriteJUnit) {
  const auto dir = TempDir("gate");
  auto write = [&dir](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string centering = write("centering.rwd", "off_track ? -10 : 1 - abs(d)\n");
  const std::string survival = write("survival.rwd", "off_track ? 0 : 1\n");
  const std::string tiny = " --tracks 6 --iterations 30 --depth 15 --max-steps 120";
  const std::string report = (dir / "r.xml").string();

  const Output pass = RunCli("gate " + centering + " --baseline " + survival + tiny + " --junit " + report);
  EXPECT_EQ(pass.exit_code, 0) << pass.out;
  EXPECT_NE(pass.out.find("verdict: PASS"), std::string::npos) << pass.out;
  ASSERT_TRUE(std::filesystem::exists(report));

  const Output fail = RunCli("gate " + survival + " --baseline " + centering + tiny + " --junit " + report + " --json");
  EXPECT_EQ(fail.exit_code, 1) << fail.out;
  const auto j = nlohmann::json::parse(fail.out);
  EXPECT_EQ(j["verdict"], "fail");
  ASSERT_EQ(j["reasons"].size(), 1u);
  EXPECT_EQ(j["reasons"][0].get<std::string>().rfind("not_worse:", 0), 0u);
  std::ifstream in(report);
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("<failure type=\"not_worse\""), std::string::npos) << xml;

  const std::string rules = write("rules.json", R"({"not_worse": true, "min_success_rate": 1.5})");
  const Output bad_rules = RunCli("gate " + centering + " --baseline " + survival + tiny + " --rules " + rules, true);
  EXPECT_EQ(bad_rules.exit_code, 2);
  EXPECT_NE(bad_rules.out.find("rules.min_success_rate"), std::string::npos) << bad_rules.out;
  const std::string broken = write("broken.rwd", "off_track ? -1 :\n");
  const Output bad_spec = RunCli("gate " + broken + " --baseline " + survival + tiny, true);
  EXPECT_EQ(bad_spec.exit_code, 2);
  EXPECT_NE(bad_spec.out.find("broken.rwd:"), std::string::npos) << bad_spec.out;
  EXPECT_EQ(RunCli("gate " + centering).exit_code, 2);  // --baseline is required
  std::filesystem::remove_all(dir);
}

// Webhooks are signed or off: an allowlist without a secret is a usage error at start.
TEST(Cli, ServeRefusesAWebhookAllowlistWithoutASecret) {
  const auto dir = TempDir("serve_webhook");
  const std::string cmd = "env -u RA_WEBHOOK_SECRET " + std::string(RA_CLI) + " serve --port 0 --db " +
                          (dir / "s.db").string() + " --webhook-allow 127.0.0.1 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) out += buf.data();
  const int status = pclose(pipe);
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << out;
  EXPECT_NE(out.find("--webhook-secret"), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

}  // namespace

TEST(Cli, CompareCertifiesR4AndR5AndPrintsTheMatrix) {
  const Output o = RunCli("compare " + Specs() + "paper_r4.rwd " + Specs() + "paper_r5.rwd --json --tracks 3");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  const auto j = nlohmann::json::parse(o.out);
  ASSERT_EQ(j["pairs"].size(), 1u);
  EXPECT_EQ(j["pairs"][0]["verdict"], "equivalent");
  EXPECT_EQ(j["pairs"][0]["kind"], "survival");
  EXPECT_NE(j["pairs"][0]["reason"].get<std::string>().find("survival time"), std::string::npos);
  EXPECT_EQ(j["pairs"][0]["distance"]["value"], 0.0);
  EXPECT_EQ(j["rewards"][0]["canonical_key"], j["rewards"][1]["canonical_key"]);
  EXPECT_EQ(j["classes"].size(), 1u);

  // A shaped spec (the analysis' own last line) and a text report.
  const auto dir = TempDir("compare");
  std::ofstream(dir / "shaped.rwd") << "off_track ? -1 : 1 - abs(d)\nshaping 0.9 : -4 * abs(psi)\n";
  std::ofstream(dir / "base.rwd") << "off_track ? -1 : 1 - abs(d)\n";
  const Output t = RunCli("compare " + (dir / "shaped.rwd").string() + " " + (dir / "base.rwd").string() +
                          " --tracks 2 --transitions 500 --bootstrap 20");
  EXPECT_EQ(t.exit_code, 0);
  EXPECT_NE(t.out.find("shaped vs base: not_equivalent"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("Trajectory bank"), std::string::npos) << t.out;
  std::ofstream(dir / "bad.rwd") << "off_track ? -1 : vx *\n";
  EXPECT_EQ(RunCli("compare " + (dir / "bad.rwd").string() + " " + (dir / "base.rwd").string()).exit_code, 1);
  EXPECT_EQ(RunCli("compare " + (dir / "base.rwd").string() + " --tracks 0").exit_code, 2);
  std::filesystem::remove_all(dir);
}

// `serve --config`: every problem in the file stops serve before it opens a store, with
// exit 2 and a message naming the file and the key (docs/operations.md, "Config file").
TEST(Cli, ServeConfigFileErrorsNameTheKeyAndTheFile) {
  const auto dir = TempDir("config");
  const auto run = [&](const std::string& name, const std::string& yaml) {
    const std::string file = (dir / name).string();
    std::ofstream(file) << "db: " << (dir / "never.db").string() << "\n" << yaml;
    return std::pair{file, RunCli("serve --config " + file, true)};
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"unknown.yaml", "head_timeout: 3\n"},
      {"range.yaml", "port: 70000\n"},
      {"shape.yaml", "workers: {a: 1}\n"},
      {"member.yaml", "isolation: fork\n"},
      {"flag.yaml", "fault-injection: [true, false]\n"},
      {"config.yaml", "config: other.yaml\n"},
  };
  for (const auto& [name, yaml] : cases) {
    const auto [file, o] = run(name, yaml);
    EXPECT_EQ(o.exit_code, 2) << name << ": " << o.out;
    EXPECT_NE(o.out.find(file + ": "), std::string::npos) << name << ": " << o.out;
    const std::string key = yaml.substr(0, yaml.find(':'));
    EXPECT_NE(o.out.find("'" + key + "'"), std::string::npos) << name << ": " << o.out;
  }
  const auto [file, syntax] = run("syntax.yaml", "port: [1\n");
  EXPECT_EQ(syntax.exit_code, 2) << syntax.out;
  EXPECT_NE(syntax.out.find(file + ": "), std::string::npos) << syntax.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "never.db"));
  EXPECT_EQ(RunCli("serve --config " + (dir / "missing.yaml").string()).exit_code, 2);
  std::filesystem::remove_all(dir);
}

// backup and restore refuse what is not theirs to touch without starting any server
// (the live-store cases are tests/e2e/backup_restore.sh).
TEST(Cli, BackupAndRestoreRefuseWrongInputs) {
  const auto dir = TempDir("backup");
  const std::string missing = (dir / "missing.db").string();
  const Output none = RunCli("backup --db " + missing + " " + (dir / "out.db").string(), true);
  EXPECT_EQ(none.exit_code, 1) << none.out;
  EXPECT_NE(none.out.find("store_missing"), std::string::npos) << none.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.db"));

  std::ofstream(dir / "junk.db") << "not a database at all, just text that is long enough\n";
  const Output junk = RunCli("restore " + (dir / "junk.db").string() + " --db " + missing, true);
  EXPECT_EQ(junk.exit_code, 2) << junk.out;
  EXPECT_NE(junk.out.find("backup_mismatch"), std::string::npos) << junk.out;
  EXPECT_FALSE(std::filesystem::exists(missing));

  std::ofstream(dir / "dump.pg") << "PGDMP and then what pg_dump would write";
  const Output pg = RunCli("restore " + (dir / "dump.pg").string() + " --db " + missing, true);
  EXPECT_EQ(pg.exit_code, 2) << pg.out;
  EXPECT_NE(pg.out.find("backup_mismatch"), std::string::npos) << pg.out;
  EXPECT_EQ(RunCli("restore " + (dir / "absent.db").string() + " --db " + missing).exit_code, 1);
  EXPECT_EQ(RunCli("backup --db x.db").exit_code, 2);  // OUT is required
  std::filesystem::remove_all(dir);
}

// gc's exit codes: 0 for a pass that ran, 1 for a store that failed, 2 for nothing to do
// or a store that cannot be named (deleting is tests/service/retention_test.cc).
TEST(Cli, GcExitCodes) {
  const auto dir = TempDir("gc");
  const std::string db = (dir / "gc.db").string();
  const Output none = RunCli("gc --db " + db, true);
  EXPECT_EQ(none.exit_code, 2) << none.out;
  EXPECT_NE(none.out.find("--max-age-days"), std::string::npos) << none.out;
  EXPECT_FALSE(std::filesystem::exists(db));  // nothing opened
  EXPECT_EQ(RunCli("gc --db ftp://host/x --max-age-days 1").exit_code, 2);
  EXPECT_EQ(RunCli("gc --db " + db + " --max-age-days -1").exit_code, 2);
  EXPECT_EQ(RunCli("gc --db " + (dir / "no" / "such" / "dir.db").string() + " --max-age-days 1").exit_code, 1);
  const Output ran = RunCli("gc --db " + db + " --max-age-days 30 --max-store-mb 10 --json");
  ASSERT_EQ(ran.exit_code, 0) << ran.out;
  const auto report = nlohmann::json::parse(ran.out, nullptr, false);
  EXPECT_TRUE(report["deleted"].empty()) << ran.out;
  EXPECT_EQ(report["dry_run"], false);
  std::filesystem::remove_all(dir);
}

namespace {

// The rows of docs/service.md's settings table (generated from the settings table and
// checked against it by tests/service/config_fields_test.cc): flag and the two command columns.
struct SettingRow {
  std::string flag;
  bool serve = false, worker = false;
};

std::vector<SettingRow> DocumentedSettings() {
  std::ifstream in(std::string(RA_SOURCE_DIR) + "/docs/service.md");
  std::vector<SettingRow> rows;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line == "<!-- fields:settings -->") inside = true;
    if (line == "<!-- /fields -->") inside = false;
    if (!inside || line.rfind("| `--", 0) != 0) continue;
    const std::size_t end = line.find('`', 3);
    std::vector<std::string> cells;
    for (std::size_t at = line.find('|', end); at != std::string::npos && cells.size() < 2;) {
      const std::size_t next = line.find('|', at + 1);
      cells.push_back(line.substr(at + 1, next - at - 1));
      at = next;
    }
    rows.push_back({line.substr(3, end - 3), cells.at(0) == " yes ", cells.at(1) == " yes "});
  }
  return rows;
}

TEST(Cli, ServeAndWorkerTakeEveryDocumentedSettingAndCheckItsRange) {
  const std::vector<SettingRow> rows = DocumentedSettings();
  ASSERT_GE(rows.size(), 30u);
  const Output serve = RunCli("serve --help"), worker = RunCli("worker --help");
  ASSERT_EQ(serve.exit_code, 0);
  ASSERT_EQ(worker.exit_code, 0);
  for (const SettingRow& row : rows) {
    EXPECT_EQ(serve.out.find(row.flag + " ") != std::string::npos, row.serve) << "serve " << row.flag;
    EXPECT_EQ(worker.out.find(row.flag + " ") != std::string::npos, row.worker) << "worker " << row.flag;
  }
  // One row, both commands, the same check. Each command line also holds a usage error
  // found only after parsing, so a range that was not checked shows as that other error
  // (and never starts a server).
  const Output serve_lease = RunCli("serve --lease 0.1 --workers 0", true);
  EXPECT_EQ(serve_lease.exit_code, 2);
  EXPECT_NE(serve_lease.out.find("--lease"), std::string::npos) << serve_lease.out;
  EXPECT_EQ(serve_lease.out.find("shared store"), std::string::npos) << serve_lease.out;
  for (const char* bad : {"--lease 0.1", "--log-level loud"}) {
    const Output w = RunCli(std::string("worker ") + bad + " --fault-hold-after-claims 1", true);
    EXPECT_EQ(w.exit_code, 2) << bad;
    EXPECT_EQ(w.out.find("fault"), std::string::npos) << bad << ": " << w.out;
  }
}

}  // namespace
