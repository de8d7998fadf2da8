// Tests of the CausalModel: config, determinism of e_u / e_m, the alternating update, mu_u*,
// checkpoints, and counterfactuals (eq. 6) on a synthetic SCM whose true counterfactuals are known.
#include "cfgail/scm/causal_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "cfgail/core/error.h"

namespace cfgail::scm {
namespace {
namespace fs = std::filesystem;

constexpr int kS = 4, kG = 3, kU = 2, kA = 4;

// Ground truth: s ~ N(0, I4), g ~ N(0, I3), u ~ N(0, I2), m = A s + B g + C u, a = W m.
// The paper's u-VAE decodes (s, g, a) from u alone, so its u can only be the true noise when the
// exogenous part of a lies in directions that (s, g) do not move and carries most of a's
// variance: A and B write the first two coordinates of m, C (scale 3) the last two, and W is a
// random rotation that hides this split in a.
struct SyntheticScm {
  torch::Tensor a_mat, b_mat, c_mat, w_mat;  // [4, 4], [4, 3], [4, 2], [4, 4]

  SyntheticScm() {
    a_mat = torch::zeros({4, kS});
    b_mat = torch::zeros({4, kG});
    c_mat = torch::zeros({4, kU});
    a_mat.slice(0, 0, 2).copy_(0.4 * torch::randn({2, kS}));
    b_mat.slice(0, 0, 2).copy_(0.6 * torch::randn({2, kG}));
    c_mat.slice(0, 2, 4).copy_(3.0 * torch::eye(kU));
    w_mat = std::get<0>(torch::linalg::qr(torch::randn({kA, 4})));
  }

  // s [n, 4], g [n, 3], u [n, 2] -> a [n, 4]
  torch::Tensor Action(const torch::Tensor& s, const torch::Tensor& g,
                       const torch::Tensor& u) const {
    const torch::Tensor m = s.matmul(a_mat.t()) + g.matmul(b_mat.t()) + u.matmul(c_mat.t());
    return m.matmul(w_mat.t());
  }
};

struct Samples {
  torch::Tensor s, g, u, a;
};

Samples Draw(const SyntheticScm& scm, int n) {
  Samples d{torch::randn({n, kS}), torch::randn({n, kG}), torch::randn({n, kU}), {}};
  d.a = scm.Action(d.s, d.g, d.u);
  return d;
}

// mean over rows of ||x - y||^2
double Mse(const torch::Tensor& x, const torch::Tensor& y) {
  return (x - y).pow(2).sum(1).mean().item<double>();
}

// least-squares affine readout m -> a; fit on [n, m_dim] x [n, a_dim], applied to [k, m_dim]
class Readout {
 public:
  Readout(const torch::Tensor& m, const torch::Tensor& a)
      : beta_(torch::linalg::pinv(WithBias(m)).matmul(a.to(torch::kFloat64))) {}
  torch::Tensor operator()(const torch::Tensor& m) const {
    return WithBias(m).matmul(beta_).to(torch::kFloat32);
  }

 private:
  static torch::Tensor WithBias(const torch::Tensor& m) {
    return torch::cat({m.to(torch::kFloat64), torch::ones({m.size(0), 1}, torch::kFloat64)}, 1);
  }
  torch::Tensor beta_;
};

class CausalModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::manual_seed(0);
    torch::set_num_threads(1);
  }

  static ScmConfig SmallConfig() {
    ScmConfig config;
    config.u_dim = kU;
    config.m_dim = 12;
    config.hidden = {64, 64};
    return config;
  }

  // trains on minibatches of a fixed training set
  static void Train(CausalModel& model, const Samples& train, int steps, int batch) {
    for (int step = 0; step < steps; ++step) {
      const torch::Tensor idx = torch::randint(train.s.size(0), {batch}, torch::kLong);
      model.Update(train.s.index_select(0, idx), train.g.index_select(0, idx),
                   train.a.index_select(0, idx));
    }
  }
};

TEST_F(CausalModelTest, ConfigRoundTripsThroughJson) {
  ScmConfig config = SmallConfig();
  config.kl_weight = 0.5;
  config.pretrain_iterations = 7;
  EXPECT_EQ(ScmConfig::FromJson(config.ToJson()).ToJson(), config.ToJson());
  // missing keys keep their defaults
  EXPECT_EQ(ScmConfig::FromJson(Json::object()).ToJson(), ScmConfig{}.ToJson());
}

TEST_F(CausalModelTest, ConfigErrorsNameTheKey) {
  const auto message = [](const Json& j) {
    try {
      ScmConfig::FromJson(j);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"z_dim", 3}}).find("'z_dim'"), std::string::npos);
  EXPECT_NE(message({{"u_dim", 0}}).find("u_dim"), std::string::npos);
  EXPECT_NE(message({{"m_dim", -2}}).find("m_dim"), std::string::npos);
  EXPECT_NE(message({{"kl_weight", -1.0}}).find("kl_weight"), std::string::npos);
  EXPECT_NE(message({{"hidden", {64, 0}}}).find("hidden"), std::string::npos);
  EXPECT_NE(message({{"lr", "slow"}}).find("'lr'"), std::string::npos);
  EXPECT_THROW(CausalModel(kS, 0, kA, SmallConfig()), Error);
}

TEST_F(CausalModelTest, EncodersAreDeterministicAndDrawNoRandomness) {
  SyntheticScm truth;
  const Samples d = Draw(truth, 64);
  const Samples probe = Draw(truth, 16);

  // two models from one seed; one of them calls every encoder between its updates
  torch::manual_seed(5);
  CausalModel quiet(kS, kG, kA, SmallConfig());
  torch::manual_seed(5);
  CausalModel busy(kS, kG, kA, SmallConfig());
  torch::manual_seed(6);
  for (int step = 0; step < 3; ++step) quiet.Update(d.s, d.g, d.a);
  torch::manual_seed(6);
  for (int step = 0; step < 3; ++step) {
    const torch::Tensor u = busy.EncodeU(d.s, d.g, d.a);
    EXPECT_TRUE(torch::equal(u, busy.EncodeU(d.s, d.g, d.a)));
    EXPECT_TRUE(torch::equal(busy.EncodeM(d.s, d.g, u), busy.EncodeM(d.s, d.g, u)));
    busy.Motivator(d.s, d.g);
    busy.CounterfactualMotivator(d.s, d.g, d.a, probe.g.slice(0, 0, 1).expand({64, kG}));
    busy.Update(d.s, d.g, d.a);
  }
  const torch::Tensor u = quiet.EncodeU(probe.s, probe.g, probe.a);
  EXPECT_EQ(u.sizes(), (std::vector<int64_t>{16, kU}));
  EXPECT_FALSE(u.requires_grad());
  EXPECT_TRUE(torch::equal(u, busy.EncodeU(probe.s, probe.g, probe.a)));
  EXPECT_TRUE(torch::equal(quiet.EncodeM(probe.s, probe.g, u), busy.EncodeM(probe.s, probe.g, u)));
}

TEST_F(CausalModelTest, CounterfactualWithTheSameGoalIsTheFactualMotivator) {
  SyntheticScm truth;
  const Samples d = Draw(truth, 32);
  CausalModel model(kS, kG, kA, SmallConfig());
  model.Update(d.s, d.g, d.a);
  // eq. 6 with g' = g is m_{s,g} = e_m(s, g, e_u(s, g, a)); a new g' moves it
  const torch::Tensor factual = model.EncodeM(d.s, d.g, model.EncodeU(d.s, d.g, d.a));
  EXPECT_EQ(factual.sizes(), (std::vector<int64_t>{32, 12}));
  EXPECT_TRUE(torch::equal(model.CounterfactualMotivator(d.s, d.g, d.a, d.g), factual));
  EXPECT_FALSE(torch::allclose(model.CounterfactualMotivator(d.s, d.g, d.a, d.g + 1.0), factual));
}

TEST_F(CausalModelTest, WrongShapesAreRejected) {
  CausalModel model(kS, kG, kA, SmallConfig());
  EXPECT_THROW(model.EncodeU(torch::zeros({2, kS}), torch::zeros({2, kG}), torch::zeros({2, 3})),
               c10::Error);
  EXPECT_THROW(model.EncodeM(torch::zeros({2, kS}), torch::zeros({3, kG}), torch::zeros({2, kU})),
               c10::Error);
  EXPECT_THROW(
      model.Update(torch::zeros({2, kS + 1}), torch::zeros({2, kG}), torch::zeros({2, kA})),
      c10::Error);
}

TEST_F(CausalModelTest, AlternatingUpdatesReduceBothLosses) {
  // the synthetic data at 3x scale: on unit-variance data the KL floor leaves eq. 5 little room
  SyntheticScm truth;
  Samples train = Draw(truth, 4096);
  for (torch::Tensor* x : {&train.s, &train.g, &train.a}) *x *= 3.0;
  CausalModel model(kS, kG, kA, SmallConfig());
  // mean of eq. 4 and eq. 5 over the first and the last 20 of 400 steps
  double u_first = 0, m_first = 0, u_last = 0, m_last = 0;
  for (int step = 0; step < 400; ++step) {
    const torch::Tensor idx = torch::randint(train.s.size(0), {128}, torch::kLong);
    const ScmMetrics metrics = model.Update(
        train.s.index_select(0, idx), train.g.index_select(0, idx), train.a.index_select(0, idx));
    const double u_loss = metrics.u_recon + metrics.u_kl, m_loss = metrics.m_recon + metrics.m_kl;
    EXPECT_GE(metrics.u_kl, 0.0);
    EXPECT_GE(metrics.m_kl, 0.0);
    if (step < 20) u_first += u_loss / 20, m_first += m_loss / 20;
    if (step >= 380) u_last += u_loss / 20, m_last += m_loss / 20;
  }
  std::cout << "eq. 4: " << u_first << " -> " << u_last << ", eq. 5: " << m_first << " -> "
            << m_last << "\n";
  EXPECT_LT(u_last, 0.6 * u_first);
  EXPECT_LT(m_last, 0.6 * m_first);
}

TEST_F(CausalModelTest, InferenceNoiseIsTheCountWeightedMeanOfEu) {
  SyntheticScm truth;
  const Samples first = Draw(truth, 10), second = Draw(truth, 30);
  CausalModel model(kS, kG, kA, SmallConfig());
  model.Update(first.s, first.g, first.a);
  EXPECT_TRUE(torch::equal(model.InferenceNoise(), torch::zeros({kU})));

  // two batches of different sizes: the mean over all 40 rows
  model.UpdateInferenceNoise(first.s, first.g, first.a);
  model.UpdateInferenceNoise(second.s, second.g, second.a);
  const torch::Tensor all_u = torch::cat(
      {model.EncodeU(first.s, first.g, first.a), model.EncodeU(second.s, second.g, second.a)});
  EXPECT_TRUE(torch::allclose(model.InferenceNoise(), all_u.mean(0), 1e-5, 1e-6));

  // eq. 9-10: the motivator takes mu_u* on every row
  const torch::Tensor mu = model.InferenceNoise().expand({30, kU});
  EXPECT_TRUE(
      torch::allclose(model.Motivator(second.s, second.g), model.EncodeM(second.s, second.g, mu)));
}

// the update that tracks mu_u* from its own e_u computes what Update then UpdateInferenceNoise do
TEST_F(CausalModelTest, UpdateAndTrackNoiseEqualsUpdateThenInferenceNoise) {
  SyntheticScm truth;
  const Samples d = Draw(truth, 64);
  torch::manual_seed(4);
  CausalModel separate(kS, kG, kA, SmallConfig());
  torch::manual_seed(4);
  CausalModel tracked(kS, kG, kA, SmallConfig());
  for (int step = 0; step < 3; ++step) {
    torch::manual_seed(10 + step);
    const ScmMetrics a = separate.Update(d.s, d.g, d.a);
    separate.UpdateInferenceNoise(d.s, d.g, d.a);
    torch::manual_seed(10 + step);
    const ScmMetrics b = tracked.UpdateAndTrackNoise(d.s, d.g, d.a);
    EXPECT_EQ(a.u_recon, b.u_recon);
    EXPECT_EQ(a.m_kl, b.m_kl);
  }
  EXPECT_TRUE(torch::equal(tracked.InferenceNoise(), separate.InferenceNoise()));
  EXPECT_FALSE(torch::equal(tracked.InferenceNoise(), torch::zeros({kU})));
  EXPECT_TRUE(torch::equal(tracked.Motivator(d.s, d.g), separate.Motivator(d.s, d.g)));
}

// scm.bf16_matmul runs both VAEs' hidden products in bfloat16: close to float32, not equal
TEST_F(CausalModelTest, Bf16IsCloseToFloat32) {
  SyntheticScm truth;
  const Samples d = Draw(truth, 64);
  ScmConfig bf16 = SmallConfig();
  bf16.bf16_matmul = true;
  torch::manual_seed(5);
  CausalModel f32_model(kS, kG, kA, SmallConfig());
  torch::manual_seed(5);
  CausalModel bf16_model(kS, kG, kA, bf16);
  const torch::Tensor a = f32_model.EncodeU(d.s, d.g, d.a), b = bf16_model.EncodeU(d.s, d.g, d.a);
  EXPECT_FALSE(torch::equal(a, b));
  EXPECT_TRUE(torch::allclose(a, b, 0.05, 0.05));
  const ScmMetrics m = bf16_model.Update(d.s, d.g, d.a);
  EXPECT_TRUE(std::isfinite(m.u_recon) && std::isfinite(m.m_recon));
}

TEST_F(CausalModelTest, SaveLoadRoundTrip) {
  const fs::path dir = fs::temp_directory_path() / ("cfgail_scm_test_" + std::to_string(getpid()));
  const std::string path = (dir / "scm.pt").string();
  SyntheticScm truth;
  const Samples d = Draw(truth, 64);
  CausalModel model(kS, kG, kA, SmallConfig());
  for (int step = 0; step < 5; ++step) model.Update(d.s, d.g, d.a);
  model.UpdateInferenceNoise(d.s, d.g, d.a);
  model.Save(path);

  CausalModel loaded(kS, kG, kA, SmallConfig());
  loaded.Load(path);
  EXPECT_TRUE(torch::equal(loaded.InferenceNoise(), model.InferenceNoise()));
  EXPECT_TRUE(torch::equal(loaded.Motivator(d.s, d.g), model.Motivator(d.s, d.g)));
  const torch::Tensor g_prime = torch::randn({64, kG});
  EXPECT_TRUE(torch::equal(loaded.CounterfactualMotivator(d.s, d.g, d.a, g_prime),
                           model.CounterfactualMotivator(d.s, d.g, d.a, g_prime)));

  // optimiser states and the mu_u* count travel too
  torch::manual_seed(9);
  model.Update(d.s, d.g, d.a);
  torch::manual_seed(9);
  loaded.Update(d.s, d.g, d.a);
  EXPECT_TRUE(torch::allclose(loaded.EncodeU(d.s, d.g, d.a), model.EncodeU(d.s, d.g, d.a)));
  model.UpdateInferenceNoise(d.s, d.g, d.a);
  loaded.UpdateInferenceNoise(d.s, d.g, d.a);
  EXPECT_TRUE(torch::allclose(loaded.InferenceNoise(), model.InferenceNoise()));

  // another architecture or a missing file is an Error naming the path
  ScmConfig other = SmallConfig();
  other.u_dim = 3;
  CausalModel other_u(kS, kG, kA, other);
  try {
    other_u.Load(path);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  CausalModel other_a(kS, kG, kA + 1, SmallConfig());
  EXPECT_THROW(other_a.Load(path), Error);
  EXPECT_THROW(loaded.Load((dir / "missing.pt").string()), Error);
  fs::remove_all(dir);
}

// The key test: abduction (e_u), intervention (g -> g') and prediction (e_m) of eq. 6 recover the
// true counterfactual action a' = W (A s + B g' + C u) of held-out tuples. The stand-in for the
// policy is an affine readout m -> a fitted on the factual motivators m_{s,g} of the training set.
// Baselines: no abduction (mu_u* instead of e_u(s, g, a), as the policy sees at run time) and no
// intervention (the factual action a).
TEST_F(CausalModelTest, CounterfactualsRecoverTheTrueCounterfactualAction) {
  SyntheticScm truth;
  const Samples train = Draw(truth, 8192);
  const Samples test = Draw(truth, 2000);
  const torch::Tensor g_prime = torch::randn({2000, kG});
  const torch::Tensor a_prime = truth.Action(test.s, g_prime, test.u);

  // a few thousand alternating updates (Algorithm 1's pretraining)
  const auto start = std::chrono::steady_clock::now();
  CausalModel model(kS, kG, kA, SmallConfig());
  Train(model, train, 3000, 256);
  model.UpdateInferenceNoise(train.s, train.g, train.a);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // the readout, checked on factual held-out tuples
  const Readout readout(model.EncodeM(train.s, train.g, model.EncodeU(train.s, train.g, train.a)),
                        train.a);
  const double factual_mse =
      Mse(readout(model.EncodeM(test.s, test.g, model.EncodeU(test.s, test.g, test.a))), test.a);

  // counterfactual actions against the truth
  const double cf_mse =
      Mse(readout(model.CounterfactualMotivator(test.s, test.g, test.a, g_prime)), a_prime);
  const double no_abduction_mse = Mse(readout(model.Motivator(test.s, g_prime)), a_prime);
  const double no_intervention_mse = Mse(test.a, a_prime);
  const double var_a_prime = Mse(a_prime, a_prime.mean(0, true));
  std::cout << "trained in " << seconds << " s; mean ||.||^2 over 2000 held-out rows: factual "
            << factual_mse << ", counterfactual " << cf_mse << ", no abduction " << no_abduction_mse
            << ", no intervention " << no_intervention_mse << ", var(a') " << var_a_prime << "\n";
  RecordProperty("counterfactual_mse", std::to_string(cf_mse));
  RecordProperty("no_abduction_mse", std::to_string(no_abduction_mse));
  RecordProperty("no_intervention_mse", std::to_string(no_intervention_mse));

  EXPECT_LT(factual_mse, 0.05 * var_a_prime);
  EXPECT_LT(cf_mse, 0.1 * no_abduction_mse);
  EXPECT_LT(cf_mse, 0.25 * no_intervention_mse);
}

}  // namespace
}  // namespace cfgail::scm
