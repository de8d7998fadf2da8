#include "bench/cycle_products.h"

#include <algorithm>
#include <cmath>

namespace cfgail::bench {

std::vector<Product> DdpgActorStep(const NetShape& actor, const NetShape& critic, int64_t rows) {
  std::vector<Product> p;
  AddForward(p, actor, rows, 1), AddForward(p, critic, rows, 1);
  AddInputGrads(p, critic, rows, /*to_input=*/true, 1);
  AddInputGrads(p, actor, rows, false, 1), AddWeightGrads(p, actor, rows, 1);
  return p;
}

std::vector<Product> DdpgCriticStep(const NetShape& actor, const NetShape& critic, int64_t rows) {
  std::vector<Product> p;
  AddForward(p, actor, rows, 1), AddForward(p, critic, rows, 2);
  AddInputGrads(p, critic, rows, false, 1), AddWeightGrads(p, critic, rows, 1);
  return p;
}

std::map<std::string, std::vector<Product>> CycleProducts(const train::TrainConfig& c,
                                                          train::AgentDims d, int horizon) {
  using train::Method;
  const bool gail = c.method != Method::kHer, scm = c.method == Method::kCfGoalGail;
  const int sga = d.obs + d.goal + d.action;
  const int actor_in = !scm                        ? d.obs + d.goal
                       : c.PolicyOnMotivatorOnly() ? c.scm.m_dim
                                                   : d.obs + d.goal + c.scm.m_dim;
  const bool bf16_ddpg = c.ddpg.bf16_matmul, bf16_d = c.discriminator.bf16_matmul,
             bf16_scm = c.scm.bf16_matmul;
  const NetShape actor = MakeNetShape(actor_in, c.ddpg.hidden, d.action, bf16_ddpg);
  const NetShape critic = MakeNetShape(sga, c.ddpg.hidden, 1, bf16_ddpg);
  const NetShape D = MakeNetShape(sga, c.discriminator.hidden, 1, bf16_d);
  const int sgu = d.obs + d.goal + c.scm.u_dim;
  const NetShape u_enc = MakeNetShape(sga, c.scm.hidden, 2 * c.scm.u_dim, bf16_scm);
  const NetShape u_dec = MakeNetShape(c.scm.u_dim, c.scm.hidden, sga, bf16_scm);
  const NetShape m_enc = MakeNetShape(sgu, c.scm.hidden, 2 * c.scm.m_dim, bf16_scm);
  const NetShape m_dec = MakeNetShape(c.scm.m_dim, c.scm.hidden, sgu, bf16_scm);
  const long U = c.updates_per_cycle, Ud = c.discriminator.updates_per_cycle,
             Us = c.scm.updates_per_cycle;
  const int64_t B = c.batch_size, Bd = c.discriminator.batch_size, Bs = c.scm.batch_size;
  std::map<std::string, std::vector<Product>> phases;
  auto times = [](std::vector<Product> p, long n) {
    for (Product& x : p) x.count *= n;
    return p;
  };

  // rollouts: the actor (and for cf-goalgail the motivator's encoder) on one row per env step
  const long steps = static_cast<long>(c.episodes_per_cycle) * horizon;
  const long test_steps = static_cast<long>(c.test_episodes) * horizon;
  AddForward(phases["rollouts"], actor, 1, steps);
  if (scm) AddForward(phases["rollouts"], m_enc, 1, steps);
  AddForward(phases["epoch/test_episodes"], actor, 1, test_steps);
  if (scm) AddForward(phases["epoch/test_episodes"], m_enc, 1, test_steps);
  // the policy update: eq. 9-10 by DDPG, the method's actor inputs and reward
  phases["ddpg/actor"] = times(DdpgActorStep(actor, critic, B), U);
  phases["ddpg/critic"] = times(DdpgCriticStep(actor, critic, B), U);
  if (scm) AddForward(phases["policy/actor_inputs"], m_enc, B, 2 * U);  // m of s and of s'
  if (gail) AddForward(phases["policy/reward"], D, B, U);
  if (!gail) return phases;

  // D's update: eq. 7 / eq. 8 on E expert rows and P policy-side rows, the gradient penalty on
  // max(E, P) interpolates, the backward of both
  const int64_t C = scm ? std::max<int64_t>(1, std::llround(c.scm.cf_per_sample * Bd)) : 0;
  const int64_t E = Bd, P = Bd + C + std::llround(c.discriminator.mismatch_p * Bd);
  AddForward(phases["d/loss"], D, E, Ud), AddForward(phases["d/loss"], D, P, Ud);
  auto& backward = phases["d/backward"];
  for (int64_t rows : {E, P}) {
    AddInputGrads(backward, D, rows, false, Ud), AddWeightGrads(backward, D, rows, Ud);
  }
  if (c.discriminator.grad_penalty > 0) {
    const int64_t n = std::max(E, P);
    AddForward(phases["d/grad_penalty"], D, n, Ud);
    AddInputGrads(phases["d/grad_penalty"], D, n, /*to_input=*/true, Ud);
    AddPenaltyDoubleBackward(backward, D, n, Ud);
  }
  if (!scm) return phases;

  // counterfactuals (eq. 6): e_u of the source rows, e_m with g', the actor on m'
  AddForward(phases["cf/motivators"], u_enc, C, Ud),
      AddForward(phases["cf/motivators"], m_enc, C, Ud);
  AddForward(phases["cf/actions"], actor, C, Ud);
  // the SCM's alternating step (eq. 4 then eq. 5), u drawn from the updated encoder between them
  auto& update = phases["scm/update"];
  for (const auto* vae : {&u_enc, &m_enc}) {
    const NetShape& enc = *vae;
    const NetShape& dec = vae == &u_enc ? u_dec : m_dec;
    AddForward(update, enc, Bs, Us), AddForward(update, dec, Bs, Us);
    AddInputGrads(update, dec, Bs, /*to_input=*/true, Us),
        AddInputGrads(update, enc, Bs, false, Us);
    AddWeightGrads(update, dec, Bs, Us), AddWeightGrads(update, enc, Bs, Us);
  }
  AddForward(update, u_enc, Bs, Us);  // u ~ q^u from the updated encoder, whose mean is mu_u*'s e_u
  return phases;
}

}  // namespace cfgail::bench
