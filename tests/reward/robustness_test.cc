// No input may crash or hang the compiler: 100 000 random and mutated inputs (byte soup,
// token soup, deep nesting, huge numbers, mutations of the paper specs, a 1 MiB input)
// each produce an error value or a reward, and every reward evaluates in double, Dual
// and Interval. With RA_SANITIZED set (ASan/UBSan builds) the count drops to 20 000.
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/rng.h"
#include "reward/audit.h"
#include "reward/limits.h"
#include "tests/reward/test_util.h"

namespace ra::reward {
namespace {

int Budget() { return std::getenv("RA_SANITIZED") != nullptr ? 20000 : 100000; }

std::string ByteSoup(Rng& rng) {
  std::string s(rng.Below(200), '\0');
  for (char& c : s) c = static_cast<char>(rng.Below(256));
  return s;
}

std::string TokenSoup(Rng& rng) {
  static const char* kTokens[] = {
      "param", "let", "in", "=", ";", "[", "]", ",", "(", ")", "?", ":", "||", "&&", "!",
      "==", "!=", "<", "<=", ">", ">=", "+", "-", "*", "/", "^", "d", "psi", "off_track",
      "x", "lambda", "abs", "clamp", "atan2", "min", "0", "1.5", "1e308", "-", "#c\n", "\n",
      "1e-320", "9e99", "truncated", "cos", "pow", "sign", "hypot", "t"};
  constexpr std::size_t kCount = sizeof(kTokens) / sizeof(kTokens[0]);
  std::string s;
  const std::uint32_t n = rng.Below(60);
  for (std::uint32_t i = 0; i < n; ++i) {
    s += kTokens[rng.Below(kCount)];
    s += ' ';
  }
  return s;
}

std::string DeepNesting(Rng& rng) {
  const std::size_t depth = rng.Below(300);
  const char* opens[] = {"(", "-", "!", "abs(", "cos(", "d ? 1 : ", "2 ^ "};
  std::string s;
  const std::string open = opens[rng.Below(7)];
  for (std::size_t i = 0; i < depth; ++i) s += open;
  s += "d";
  if (open.back() == '(') s += std::string(depth, ')');
  return s;
}

std::string HugeNumbers(Rng& rng) {
  static const char* kNums[] = {"1e308", "1.7976931348623157e308", "4.9e-324", "1e-400",
                                "123456789012345678901234567890", "0.000000000000000000001",
                                "1e309", "2.5e-308"};
  std::string s = "param p = ";
  s += kNums[rng.Below(8)];
  s += ";\n";
  for (int i = 0; i < 4; ++i) {
    s += kNums[rng.Below(8)];
    s += " * d ^ ";
    s += kNums[rng.Below(8)];
    s += " + ";
  }
  return s + "p / d";
}

std::string Mutate(std::string s, Rng& rng) {
  const int edits = 1 + static_cast<int>(rng.Below(5));
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = rng.Below(static_cast<std::uint32_t>(s.size()));
    switch (rng.Below(4)) {
      case 0: s[at] = static_cast<char>(rng.Below(128)); break;
      case 1: s.erase(at, 1 + rng.Below(4)); break;
      case 2: s.insert(at, 1, "()+-*/^?:;=![],#\n"[rng.Below(17)]); break;
      default: s.insert(at, s.substr(at, rng.Below(20))); break;
    }
  }
  return s;
}

// Compiles and, when it succeeds, evaluates with every scalar type.
void Exercise(const std::string& src, Rng& rng, int& ok, int& failed) {
  auto r = Compile(src);
  if (!r) {
    ++failed;
    EXPECT_FALSE(r.error().code.empty());
    EXPECT_FALSE(r.error().message.empty());
    return;
  }
  ++ok;
  StepVars s = testing::SampleVars();
  s[Var::kD] = rng.Uniform(-2, 2);
  s[Var::kOffTrack] = static_cast<double>(rng.Below(2));
  (void)r->Evaluate(s);
  (void)r->EvaluateInLane(s.values);
  (void)r->EvaluateAs(SeedDuals<2>(s, {Var::kD, Var::kPsi}));
  (void)r->EvaluateAs(StateBox(AuditBox{}, 0));
  if (rng.Below(16) == 0) (void)Audit(*r);
}

TEST(Robustness, RandomAndMutatedInputsNeverCrash) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> seeds = {
      testing::ReadSpecFile("paper_r1.rwd"), testing::ReadSpecFile("paper_r2.rwd"),
      testing::ReadSpecFile("paper_r3.rwd"), testing::ReadSpecFile("paper_r4.rwd"),
      testing::ReadSpecFile("paper_r5.rwd")};
  Rng rng(20240611);
  int ok = 0, failed = 0;
  const int n = Budget();
  for (int i = 0; i < n; ++i) {
    std::string src;
    switch (i % 5) {
      case 0: src = ByteSoup(rng); break;
      case 1: src = TokenSoup(rng); break;
      case 2: src = DeepNesting(rng); break;
      case 3: src = HugeNumbers(rng); break;
      default: src = Mutate(seeds[rng.Below(5)], rng); break;
    }
    Exercise(src, rng, ok, failed);
  }
  EXPECT_EQ(ok + failed, n);
  EXPECT_GT(ok, n / 50);      // the generators reach the evaluator, not only the lexer
  EXPECT_GT(failed, n / 10);  // and the error paths
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("seconds", std::to_string(seconds));
}

TEST(Robustness, OneMebibyteInputIsRejectedQuickly) {
  Rng rng(5);
  std::string big(1 << 20, 'd');
  int ok = 0, failed = 0;
  Exercise(big, rng, ok, failed);
  EXPECT_EQ(failed, 1);
  std::string plus;
  while (plus.size() < (1u << 20)) plus += "d+";
  auto r = Compile(plus + "d");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, "source_too_large");
}

TEST(Robustness, LargestValidSpecsCompile) {
  // Many lets, each at the node limit, filling the 16 KiB: compiles (or hits a
  // documented limit) without deep recursion.
  std::string src = "let a0 = d;\n";
  int i = 1;
  while (src.size() < kMaxSourceBytes - 200) {
    src += "let a" + std::to_string(i) + " = a" + std::to_string(i - 1) + " + d * 0.5 - psi;\n";
    ++i;
  }
  src += "a" + std::to_string(i - 1);
  auto r = Compile(src);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(std::isfinite(r->Evaluate(testing::SampleVars())));
  // Hundreds of lets all live at the end exceed the register frame: a clear limit error.
  // 530 lets stay live until chunked sums (each under 256 nodes) use them, and the final
  // expression uses every sum, so none is dead; the spec stays under kMaxSourceBytes.
  std::string wide;
  for (int k = 0; k < 530; ++k) wide += "let b" + std::to_string(k) + " = d * " + std::to_string(k + 1) + ";\n";
  std::string sum, total;
  for (int k = 0; k < 530; k += 10) {
    sum += "let s" + std::to_string(k) + " = b" + std::to_string(k);
    for (int j = k + 1; j < k + 10; ++j) sum += " + b" + std::to_string(j);
    sum += ";\n";
    total += (total.empty() ? "s" : " + s") + std::to_string(k);
  }
  ASSERT_LE(wide.size() + sum.size() + total.size(), kMaxSourceBytes);
  auto too_wide = Compile(wide + sum + total);
  ASSERT_FALSE(too_wide);
  EXPECT_EQ(too_wide.error().code, "program_too_large");
  EXPECT_EQ(too_wide.error().kind, ErrorKind::kLimit);
}

}  // namespace
}  // namespace ra::reward
